"""docs/plugin.md documents the observation's codes as the code encodes them; gamma_star is observed."""

import re
from pathlib import Path

import numpy as np
import pytest

from sitrobot.plugin import (
    LOCATION_KEYS,
    SituationController,
    area_name,
    decision_arrays,
    decision_specs,
    transformation_name,
)
from sitrobot.situation import DEFAULT_MAPPING, Mapping, OutcomeMatrix, known_transformations

DOC = Path(__file__).resolve().parents[2] / "docs" / "plugin.md"


def section(title: str) -> str:
    text = DOC.read_text()
    assert f"\n## {title}\n" in text, f"docs/plugin.md lacks the section {title!r}"
    return text.split(f"\n## {title}\n", 1)[1].split("\n## ", 1)[0]


def table(text: str, first_header: str) -> dict[int, str]:
    """code -> name of the markdown table whose first column header is `first_header`."""
    block = text.split(f"| {first_header} |", 1)[1].split("\n\n", 1)[0]
    return {int(code): name for code, name in re.findall(r"^\| (\d+) \| `(\w+)` \|", block, re.M)}


def test_the_documented_codes_are_the_encoded_ones():
    codes = section("Codes")
    assert table(codes, "index") == dict(enumerate(LOCATION_KEYS))
    assert table(codes, "code").items() >= dict(enumerate(DEFAULT_MAPPING.area_names)).items()
    transformations = table(codes.split("`situation_transformation`", 1)[1], "code")
    builtin = known_transformations()[:10]  # tests may register more after these
    assert transformations == dict(enumerate(builtin))
    for code, name in transformations.items():
        assert transformation_name(code) == name
    for code, name in enumerate(DEFAULT_MAPPING.area_names):
        assert area_name(code) == name
    assert area_name(-1) is None and transformation_name(np.int64(-1)) is None
    with pytest.raises(ValueError, match="area code 3 is not one of -1 \\(no decision yet\\) and 0..2"):
        area_name(3)
    mine = Mapping(area_names=("a", "b", "c"), f={"a": "max_own", "b": "max_own", "c": "max_own"})
    assert area_name(2, mine) == "c"
    # the observation keys of every layout are named in the docs
    layouts = section("Multi-agent layouts")
    assert "situation_<k>_location" in layouts and 'observation[k]["situation_area"]' in layouts
    for key in decision_specs():
        assert f"`{key}`" in section("Observation entries")


def test_the_observed_location_is_bounded_gamma_star_not_eq_3s_gamma():
    # cells that nearly cancel: Sum(sit) = 0.2, so eq. 3's gamma is 1678
    matrix = OutcomeMatrix([[1, -1], [-1, 1]], [[1, -1], [-1, 1.2]])
    record = SituationController(lambda s: matrix, [lambda s: 0, lambda s: 0]).decision(0.0, None)
    assert record.location.gamma == pytest.approx(1678)
    location = decision_arrays(record)["situation_location"]
    assert location.shape == (5,) == decision_specs()["situation_location"].shape
    assert location[LOCATION_KEYS.index("gamma_star")] == pytest.approx(record.location.gamma_star)
    assert np.all(np.abs(location) <= 1) and LOCATION_KEYS[3] == "gamma_star"
    assert "gamma" not in LOCATION_KEYS
