"""The symmetry experiment: the stratified sampler, the table, f_delta, the held-out test and the CLI."""

import json

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from sitrobot.cli import main
from sitrobot.errors import UsageError
from sitrobot.experiments.symmetry import symmetry
from sitrobot.experiments.symmetry_sample import draw_stratified
from sitrobot.experiments.symmetry_table import PARTNER_TYPES, fit_mappings, pair_outcomes, table
from sitrobot.experiments.table3 import robot_outcomes
from sitrobot.situation import (
    DEFAULT_MAPPING,
    TRANSFORMATION_NAMES,
    DeltaMapping,
    analyze_batch,
    decide_batch,
)
from sitrobot.situation.delta_mapping import equal_bins
from sitrobot.specs import RunOptions, load_spec


def cells_of(bins):
    return DeltaMapping(DEFAULT_MAPPING, equal_bins(bins))


@settings(max_examples=12, deadline=None)
@given(st.integers(1, 6), st.integers(2, 30), st.integers(0, 2**32 - 1), st.sampled_from(["kelley", "paper"]))
def test_every_kept_matrix_lies_in_its_area_and_delta_bin(bins, per_cell, seed, convention):
    cells = cells_of(bins)
    strata = draw_stratified(np.random.default_rng(seed), per_cell, cells, convention)
    assert strata.robot.shape == (3 * bins, per_cell, 2, 2) == strata.human.shape
    assert strata.natural.sum() == strata.drawn and (strata.natural >= per_cell).all()
    for c, name in enumerate(cells.area_names):
        analysis = analyze_batch(strata.robot[c], strata.human[c], convention)
        area, k = cells.split(name)
        lo, hi = cells.bin_range(k)
        delta = analysis.location.delta
        assert all(analysis.area_of(i) == area for i in range(per_cell))
        assert np.all((delta >= lo) & ((delta < hi) | ((hi == 1.0) & (delta <= 1.0)))), (name, delta)
    # the same seed gives the same sample
    again = draw_stratified(np.random.default_rng(seed), per_cell, cells, convention)
    np.testing.assert_array_equal(again.robot, strata.robot)


def test_a_cell_random_matrices_almost_never_reach_is_refused_naming_it():
    cells = DeltaMapping(DEFAULT_MAPPING, (-0.999, 0.999))  # |delta| >= 0.999 is vanishingly rare
    with pytest.raises(UsageError) as error:
        draw_stratified(np.random.default_rng(0), 5, cells, "kelley", limit=1)
    message = str(error.value)
    assert "after 65,536 random matrices some cells still hold fewer than the 5 asked" in message
    assert "l_hh delta [-1.00, -1.00)" in message and "ask fewer per cell or fewer bins" in message


@settings(max_examples=8, deadline=None)
@given(st.integers(1, 4), st.integers(0, 2**32 - 1), st.sampled_from(["kelley", "paper"]))
def test_the_table_agrees_with_table3_and_f_delta_applies_its_argmax(bins, seed, convention):
    cells = cells_of(bins)
    strata = draw_stratified(np.random.default_rng(seed), 40, cells, convention)
    tab = table(strata, convention)
    # against a max_own partner, the outcomes are Table 3's own
    c = int(seed % len(cells.area_names))
    r, h = strata.robot[c], strata.human[c]
    ours = pair_outcomes(r, h, convention)[PARTNER_TYPES.index("max_own")]
    theirs = robot_outcomes(r, h, convention)
    for t, name in enumerate(TRANSFORMATION_NAMES):
        np.testing.assert_array_equal(ours[t], theirs[name])
        assert tab["means"][0, t, c] == pytest.approx(theirs[name].mean())
    f_delta, f_area = fit_mappings(cells, tab["best"], tab["area_best"])
    for p, partner in enumerate(PARTNER_TYPES):
        for c, fine in enumerate(cells.area_names):
            best = TRANSFORMATION_NAMES[int(np.argmax(tab["means"][p, :, c]))]
            assert f_delta[partner].transformation(fine) == best
            assert f_area[partner].transformation(cells.split(fine)[0]) == TRANSFORMATION_NAMES[
                int(tab["area_best"][p, c])]
        # and decides so: on the cell's own matrices it acts as that transformation does
        c = p % len(cells.area_names)
        chosen = TRANSFORMATION_NAMES[int(tab["best"][p, c])]
        np.testing.assert_array_equal(
            decide_batch(strata.robot[c], strata.human[c], convention, mapping=f_delta[partner]).actions,
            decide_batch(strata.robot[c], strata.human[c], convention, transformation=chosen).actions)
    # where a cell's best is the area's best, its gain is exactly 0
    same = tab["best"] == tab["area_best"]
    assert same.any() and np.all(tab["gain"][same][:, 0] == 0)
    assert np.all(tab["gain"][~same][:, 0] >= 0)  # the cell's best is best in the cell, in-sample


def test_a_small_run_is_reproducible_and_bounded_by_the_best_response():
    summary, f_delta = symmetry(per_cell=60, bins=4, trials=4, matrices=150, seed=9)
    assert len(summary["cells"]) == 12 and summary["delta_edges"] == [-0.5, 0.0, 0.5]
    assert {c["label"] for c in summary["cells"]} >= {"l_hh delta [-1.00, -0.50)", "l_l delta [+0.50, +1.00]"}
    for partner, r in summary["test"]["partners"].items():
        trials = r["per_trial"]
        for name in ("paper_f", "f_delta", "f_area_partner", "f_delta_partner"):
            assert all(b >= a for a, b in zip(trials[name], trials["max_possible"], strict=True)), partner
        diff = np.array(trials["f_delta"]) - np.array(trials["paper_f"])
        assert r["comparisons"]["f_delta - paper_f"]["mean"] == pytest.approx(diff.mean())
    assert f_delta["max_own"].to_dict() == summary["f_delta"]["max_own"]
    changed = {(c["cell"], c["partner"]) for c in summary["best_changed_by_delta"]}
    assert changed == {(c["cell"], p) for c in summary["cells"] for p, r in c["partners"].items()
                       if r["best"] != r["area_best"]}
    again, _ = symmetry(per_cell=60, bins=4, trials=4, matrices=150, seed=9)
    assert json.dumps(again, allow_nan=False) == json.dumps(summary, allow_nan=False)


def test_cli_writes_its_files_and_prints_the_summary_as_json(capsys, tmp_path):
    out = tmp_path / "s"
    assert main(["experiment", "symmetry", "--per-cell", "40", "--bins", "2", "--trials", "3", "--matrices",
                 "100", "--seed", "4", "--convention", "paper", "--out", str(out), "--json"]) == 0
    printed = json.loads(capsys.readouterr().out)
    assert printed == json.loads((out / "summary.json").read_text())
    assert printed["convention"] == "paper" and printed["bins"] == 2 and printed["per_cell"] == 40
    assert len(printed["cells"]) == 6 and set(printed["test"]["partners"]) == set(PARTNER_TYPES)
    cell = printed["cells"][0]
    assert set(cell["partners"]["max_own"]["transformations"]) == set(TRANSFORMATION_NAMES)
    assert set(printed["f_delta"]) == set(PARTNER_TYPES)
    assert DeltaMapping.from_dict(json.loads((out / "f_delta.json").read_text())["max_own"]).bins == 2
    assert (out / "symmetry.png").stat().st_size > 10_000 and (out / "symmetry_test.png").is_file()
    assert len((out / "table.csv").read_text().splitlines()) == 1 + 6 * 9 * 9
    assert main(["experiment", "symmetry", "--per-cell", "40", "--bins", "2", "--trials", "3",
                 "--matrices", "100", "--out", str(tmp_path / "t")]) == 0
    text = capsys.readouterr().out
    assert "Held-out test (Figure 9 protocol, 3 trials x 100 matrices" in text and "f_delta - paper_f" in text


def test_bad_arguments_exit_2_with_one_line(capsys, tmp_path):
    a_file = tmp_path / "taken"
    a_file.write_text("")
    for argv, message in (
        (["--bins", "0"], "--bins must be an integer >= 1, got 0"),
        (["--bins", "43"], "--bins must be an integer 1..42, got 43"),
        (["--per-cell", "1"], "--per-cell must be an integer >= 2, got 1"),
        (["--trials", "1"], "--trials must be an integer >= 2"),
        (["--seed", "-3"], "--seed must be a non-negative integer"),
        (["--per-cell", "200000"],
         "3 areas x --bins x --per-cell = 4,800,000 matrices, more than the 3,000,000"),
        (["--per-cell", "5", "--out", str(a_file)], f"output folder {a_file} exists and is not a folder"),
    ):
        assert main(["experiment", "symmetry", *argv]) == 2, argv
        err = capsys.readouterr().err
        assert err.count("\n") == 1 and message in err, err
    for argv, message in ((["--per-cell", "x"], "argument --per-cell: invalid int value: 'x'"),
                          (["--convention", "nope"], "argument --convention: invalid choice: 'nope'")):
        with pytest.raises(SystemExit) as exited:  # argparse's own refusals, one line too
            main(["experiment", "symmetry", *argv])
        err = capsys.readouterr().err
        assert exited.value.code == 2 and err.count("\n") == 1 and message in err, err


def test_the_spec_runs_quick_and_refuses_bad_params(tmp_path, capsys):
    from pathlib import Path

    from sitrobot.experiments.symmetry import check_job, run_job

    jobs = load_spec(Path(__file__).resolve().parents[2] / "tasks" / "symmetry.toml")
    assert [job.kind for job in jobs] == ["symmetry"] and jobs[0].params["per_cell"] == 5000
    with pytest.raises(UsageError, match="unknown parameter.*'per_cell' for 'per_cel'"):
        check_job({"per_cel": 3, "bin": 2})
    with pytest.raises(UsageError, match="bins must be an integer >= 1"):
        check_job({"bins": 0})
    summary = run_job({"per_cell": 50, "bins": 2, "trials": 3, "matrices": 50}, tmp_path,
                      RunOptions(quick=True))
    assert summary["files"][0] == "summary.json" and "Held-out test" in summary["text"]
