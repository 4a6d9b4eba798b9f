"""Hypothesis properties of the analysis (the paper's section 5)."""

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from sitrobot.situation import OutcomeMatrix, analyze, analyze_batch, decompose

SETTINGS = settings(max_examples=60, deadline=None)
cells = st.integers(-50, 50).map(float)  # integers keep every sum exact, so equalities are exact


@st.composite
def matrices(draw, shape=None):
    n, m = shape or (draw(st.integers(2, 4)), draw(st.integers(2, 4)))
    robot = draw(arrays(np.float64, (n, m), elements=cells))
    human = draw(arrays(np.float64, (n, m), elements=cells))
    return OutcomeMatrix(robot, human)


def location(m, convention="kelley"):
    return analyze(m, convention)[1].to_dict()


def close(a, b, tol=1e-9):
    assert a.keys() == b.keys()
    for key in a:
        if a[key] is None or b[key] is None:
            assert a[key] is None and b[key] is None, key
        else:
            assert abs(a[key] - b[key]) <= tol * max(1.0, abs(a[key])), (key, a[key], b[key])


@SETTINGS
@given(matrices())
def test_reconstruction_is_exact(m):
    for part, raw in zip(decompose(m.robot, m.human), (m.robot, m.human), strict=True):
        np.testing.assert_allclose(part.reconstruct(), raw, rtol=0, atol=1e-12)


@SETTINGS
@given(matrices(), st.sampled_from(["kelley", "paper"]))
def test_ranges(m, convention):
    loc = location(m, convention)
    for key in ("alpha_robot", "alpha_human"):
        assert loc[key] is None or -1e-12 <= loc[key] <= 1 + 1e-12
    for key in ("beta", "delta", "gamma_star"):
        assert loc[key] is None or -1 - 1e-12 <= loc[key] <= 1 + 1e-12


@SETTINGS
@given(matrices(), st.integers(-100, 100), st.booleans())
def test_shift_of_one_person_changes_no_location_value_but_gamma(m, shift, robot_side):
    shifted = OutcomeMatrix(m.robot + shift * robot_side, m.human + shift * (not robot_side))
    a, b = location(m), location(shifted)
    a.pop("gamma"), b.pop("gamma")
    close(a, b)


@SETTINGS
@given(matrices(), st.sampled_from([0.5, 2.0, 3.0, 7.25]))
def test_scaling(m, factor):
    a = location(m)
    robot_scaled = location(OutcomeMatrix(m.robot * factor, m.human))
    close({"alpha_robot": a["alpha_robot"]}, {"alpha_robot": robot_scaled["alpha_robot"]})
    human_scaled = location(OutcomeMatrix(m.robot, m.human * factor))
    close({"alpha_human": a["alpha_human"]}, {"alpha_human": human_scaled["alpha_human"]})
    close(a, location(OutcomeMatrix(m.robot * factor, m.human * factor)))


@SETTINGS
@given(matrices())
def test_swapping_roles_swaps_alphas_and_flips_delta(m):
    a, b = location(m), location(m.swapped())
    close({"alpha_robot": a["alpha_robot"], "alpha_human": a["alpha_human"],
           "delta": None if a["delta"] is None else -a["delta"], "beta": a["beta"],
           "gamma_star": a["gamma_star"]},
          {"alpha_robot": b["alpha_human"], "alpha_human": b["alpha_robot"], "delta": b["delta"],
           "beta": b["beta"], "gamma_star": b["gamma_star"]})


@SETTINGS
@given(matrices(), st.randoms(use_true_random=False))
def test_permuting_actions_changes_no_location_value(m, random):
    rows, cols = list(range(m.shape[0])), list(range(m.shape[1]))
    random.shuffle(rows)
    random.shuffle(cols)
    permuted = OutcomeMatrix(m.robot[np.ix_(rows, cols)], m.human[np.ix_(rows, cols)])
    close(location(m), location(permuted))


@SETTINGS
@given(matrices(shape=(2, 2)))
def test_n_by_m_path_equals_closed_form_on_2x2(m):
    # the batched n x m path on a 2x2 matrix (a 2x3 with a duplicated column would change it, so compare
    # the general moments path directly: analyze_batch routes 2x2 to the closed forms)
    from sitrobot.situation import location_arrays, moments_general

    general = location_arrays(moments_general(m.robot[None], m.human[None]))
    closed = analyze(m)[1]
    for key, value in closed.to_dict().items():
        g = float(getattr(general, key)[0])
        assert (value is None and np.isnan(g)) or abs(g - value) <= 1e-12 * max(1.0, abs(value)), key


@settings(max_examples=12, deadline=None)
@given(st.integers(0, 2**32 - 1), st.sampled_from([(2, 2), (3, 2), (2, 4)]),
       st.sampled_from(["kelley", "paper"]))
def test_batched_equals_single(seed, shape, convention):
    rng = np.random.default_rng(seed)
    robot = rng.integers(0, 5, size=(30, *shape)).astype(float)  # small range: many 0/0 cases
    human = rng.integers(0, 5, size=(30, *shape)).astype(float)
    robot[0] = 3.0  # a constant robot
    human[1] = -robot[1]  # zero-sum: gamma undefined
    backends = ("numba", "numpy") if shape == (2, 2) else ("auto",)
    for backend in backends:
        batch = analyze_batch(robot, human, convention, backend=backend)
        for k in range(len(robot)):
            m = OutcomeMatrix(robot[k], human[k])
            close(location(m, convention), batch.location_of(k).to_dict(), tol=1e-12)
            from sitrobot.situation import DEFAULT_MAPPING

            assert batch.area_of(k) == DEFAULT_MAPPING.area(analyze(m, convention)[1])
