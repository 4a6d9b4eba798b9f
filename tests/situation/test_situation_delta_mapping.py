"""DeltaMapping: the paper's areas cut by symmetry (delta), wherever a Mapping is accepted."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from sitrobot.situation import (
    DEFAULT_MAPPING,
    DeltaMapping,
    Location,
    LocationArrays,
    Mapping,
    OutcomeMatrix,
    analyze_batch,
    decide,
    decide_batch,
)
from sitrobot.situation.delta_mapping import delta_bins, equal_bins

SETTINGS = settings(max_examples=40, deadline=None)
unit = st.floats(-1.0, 1.0, allow_nan=False)


@st.composite
def edges(draw):
    values = draw(st.lists(st.floats(-0.99, 0.99, allow_nan=False), min_size=0, max_size=6, unique=True))
    return tuple(sorted(values))


@SETTINGS
@given(edges(), st.floats(0.0, 1.0), unit, unit)
def test_a_location_lands_in_its_base_area_and_the_delta_bin_holding_it(cuts, alpha, beta, delta):
    m = DeltaMapping(DEFAULT_MAPPING, cuts)
    here = Location(alpha_robot=alpha, alpha_human=0.5, beta=beta, gamma=None, gamma_star=0.0, delta=delta)
    base, k = m.split(m.area(here))
    assert base == DEFAULT_MAPPING.area(here)
    lo, hi = m.bin_range(k)
    assert lo <= delta and (delta < hi or (hi == 1.0 and delta == 1.0))
    # the batch path codes it as area * bins + bin
    arrays = LocationArrays(*(np.array([np.nan if v is None else v]) for v in here.as_tuple()))
    assert m.area_names[int(m.areas(arrays)[0])] == m.area(here)


@SETTINGS
@given(edges(), st.integers(0, 2**32 - 1))
def test_batch_and_single_paths_agree_and_unnamed_bins_keep_the_base_f(cuts, seed):
    rng = np.random.default_rng(seed)
    m0 = DeltaMapping(DEFAULT_MAPPING, cuts)
    named = rng.choice(m0.area_names, size=min(3, len(m0.area_names)), replace=False)
    m = DeltaMapping(DEFAULT_MAPPING, cuts, {a: "max_other" for a in named})
    robot = rng.integers(0, 24, size=(300, 2, 2)).astype(float)
    human = rng.integers(0, 24, size=(300, 2, 2)).astype(float)
    kernel = analyze_batch(robot, human, mapping=m, backend="numba")
    numpy = analyze_batch(robot, human, mapping=m, backend="numpy")
    np.testing.assert_array_equal(kernel.areas, numpy.areas)
    base = analyze_batch(robot, human).areas
    np.testing.assert_array_equal(kernel.areas // m.bins, base)
    np.testing.assert_array_equal(kernel.areas % m.bins, delta_bins(kernel.location.delta, m.delta_edges))
    actions = decide_batch(robot, human, mapping=m).actions
    for k in range(0, 300, 7):
        single = decide(OutcomeMatrix(robot[k], human[k]), mapping=m)
        assert single.area == kernel.area_of(k) and single.action_index == actions[k]
        base_area = m.split(single.area)[0]
        expected = "max_other" if single.area in named else DEFAULT_MAPPING.transformation(base_area)
        assert single.transformation == expected


def test_without_overrides_it_decides_as_the_paper_f_and_round_trips_through_a_dict():
    rng = np.random.default_rng(3)
    robot, human = rng.integers(0, 24, size=(2, 2000, 2, 2)).astype(float)
    plain = DeltaMapping(DEFAULT_MAPPING, equal_bins(8))
    np.testing.assert_array_equal(decide_batch(robot, human, mapping=plain).actions,
                                  decide_batch(robot, human).actions)
    m = DeltaMapping(Mapping(alpha_threshold=0.6), (-0.5, 0.0, 0.5), {"l_hh:d0": "max_own"})
    again = DeltaMapping.from_dict(m.to_dict())
    assert again == m and again.transformation("l_hh:d0") == "max_own"
    assert again.transformation("l_hh:d3") == "max_joint" and again.base.alpha_threshold == 0.6
    assert equal_bins(4) == (-0.5, 0.0, 0.5) and equal_bins(1) == ()
    # an undefined delta (a constant situation, l_l) counts as 0
    const = decide(OutcomeMatrix([[1, 1], [1, 1]], [[1, 1], [1, 1]]), mapping=m)
    assert const.location.delta is None and const.area == "l_l:d2"


@pytest.mark.parametrize("kwargs, message", [
    ({"delta_edges": (0.5, 0.0)}, "must increase strictly"),
    ({"delta_edges": (-1.0,)}, "strictly inside (-1, 1)"),
    ({"delta_edges": "ab"}, "sequence of numbers"),
    ({"delta_edges": tuple(np.linspace(-0.9, 0.9, 45))}, "more than 42"),
    ({"f": {"l_hh:d9": "max_own"}}, "unknown area(s) l_hh:d9; areas: l_l:d0"),
    ({"f": {"l_hh:d0": "nope"}}, "unknown transformation 'nope'"),
    ({"base": "paper"}, "base must be a sitrobot.situation.Mapping"),
])
def test_bad_mappings_are_refused_naming_what_is_wrong(kwargs, message):
    with pytest.raises(ValueError) as error:
        DeltaMapping(**kwargs)
    assert message in str(error.value)
    with pytest.raises(ValueError, match="unknown area 'l_hh'"):
        DeltaMapping().transformation("l_hh")
    with pytest.raises(ValueError, match="bins must be an integer 1..42"):
        equal_bins(0)
    for bad in ({"base": 3}, {"delta_edges": 0.5}, []):
        with pytest.raises(ValueError, match="not a DeltaMapping dict|delta_edges must be"):
            DeltaMapping.from_dict(bad)
