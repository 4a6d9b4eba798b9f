"""Table 3 experiment: statistics, derived f, reproduction of the published means, determinism."""

import json
import math

import numpy as np
import pytest

from sitrobot.experiments.table3 import PUBLISHED, draw_per_area, run_job, table3, write
from sitrobot.situation import AREA_NAMES, TRANSFORMATION_NAMES, analyze_batch
from sitrobot.specs import RunOptions


def test_areas_hold_their_matrices_and_cis_shrink_with_n():
    kept = draw_per_area(np.random.default_rng(1), 50, "kelley")
    for code, area in enumerate(AREA_NAMES):
        robot, human = kept[area]
        assert len(robot) == 50 and np.all(analyze_batch(robot, human).areas == code)
        assert robot.min() >= 0 and robot.max() <= 23 and np.all(robot == np.round(robot))
    small, large = table3(100, seed=3), table3(1600, seed=3)
    for area in AREA_NAMES:
        for name in TRANSFORMATION_NAMES:
            assert large["areas"][area][name]["n"] == 1600
            assert large["areas"][area][name]["ci95"] < small["areas"][area][name]["ci95"]


def test_derived_f_is_the_argmax_of_the_table():
    results = table3(300, seed=11)
    for area, stats in results["areas"].items():
        best = max(stats[t]["mean"] for t in TRANSFORMATION_NAMES)
        assert stats[results["mapping"][area]]["mean"] == best


def test_paper_convention_reproduces_every_published_mean():
    # 4000 per area: our standard error ~0.11; the paper's (1000 per area) is its CI half-width / 1.96
    # (~0.22). A cell passes within 3 combined standard errors (Bonferroni over 27 cells at ~5%).
    results = table3(4000, seed=2008, convention="paper")
    for area in AREA_NAMES:
        for name in TRANSFORMATION_NAMES:
            ours = results["areas"][area][name]
            mean, ci = PUBLISHED[area][name]
            se = math.hypot(ours["ci95"] / 1.96, ci / 1.96)
            assert abs(ours["mean"] - mean) < 3 * se, (area, name, ours["mean"], mean)
    assert results["mapping"] == {"l_l": "max_own", "l_hh": "max_joint", "l_hl": "min_risk"}


def test_same_seed_gives_byte_identical_results(tmp_path):
    run_job({"per_area": 100, "seed": 5}, tmp_path, RunOptions())
    again = write(table3(100, seed=5), tmp_path / "again")
    assert (tmp_path / "results.json").read_bytes() == (tmp_path / "again/results.json").read_bytes()
    assert again == ["results.json", "table3.md", "table3.png"]
    data = json.loads((tmp_path / "results.json").read_text())
    assert set(data) >= {"areas", "mapping", "convention", "seed"}
    assert set(data["areas"]["l_hh"]["min_risk"]) == {"mean", "ci95", "n"}
    assert (tmp_path / "table3.png").stat().st_size > 10_000
    assert "| max_own |" in (tmp_path / "table3.md").read_text()


def test_bad_parameters_are_refused(tmp_path):
    with pytest.raises(ValueError, match="unknown parameter"):
        run_job({"per_zone": 5}, tmp_path, RunOptions())
    with pytest.raises(ValueError, match="per_area must be an integer >= 2"):
        table3(1)
    with pytest.raises(ValueError, match="unknown convention"):
        table3(10, convention="other")
