"""`sitrobot bench physics` and `sitrobot view` through the CLI's main()."""

from __future__ import annotations

import json

import pytest

from sitrobot.cli import main


def test_bench_physics_prints_its_figures(capsys):
    assert main(["bench", "physics", "--seconds", "0.5", "--trials", "3", "--trial-time-limit", "1",
                 "--json"]) == 0
    figures = json.loads(capsys.readouterr().out)
    for key in ("n_robots", "steps_per_s", "compile_s", "warnings", "rest_drift_m", "drive_speed_rel_error"):
        assert key in figures
    assert figures["n_robots"] == 2 and figures["n_objects"] == 12
    assert figures["warnings"] == 0 and figures["rest_drift_m"] < 0.002
    assert figures["drive_speed_rel_error"] < 0.05 and figures["steps_per_s"] > 0
    # the scene without its draw-only geoms, as experiments step it: it rests as still
    assert figures["steps_per_cpu_s_physics_only"] > 0 and figures["rest_drift_m_physics_only"] < 0.002
    assert figures["physics_only_speedup"] == pytest.approx(
        figures["steps_per_cpu_s_physics_only"] / figures["steps_per_cpu_s"])
    # the task's cost over raw stepping, in both conditions (a ratio of CPU times: > 1, finite)
    ratios = [figures[f"task_over_raw_{c}"] for c in ("independent", "dependent")]
    assert figures["task_over_raw"] == max(ratios) and all(1.0 < r < 10.0 for r in ratios)
    # whole trials over raw mj_step of the same trajectories, replayed bit for bit
    assert figures["trials"] == 3 and 1.0 < figures["trial_over_raw"] < 10.0
    assert figures["trial_replay_exact"] and figures["trial_same_result"]
    assert 0.0 <= figures["build_s"] < figures["first_build_s"]
    # raw mj_step's stage split in sampled trial states: shares of a step that add up to one
    shares = [figures[f"stage_{part}_share"] for part in ("collision", "constraint_solve", "rest")]
    assert all(0.0 < share < 1.0 for share in shares) and sum(shares) == pytest.approx(1.0)
    assert figures["stage_broad_phase_share"] + figures["stage_narrow_phase_share"] <= shares[0] + 1e-9
    assert figures["stage_samples"] >= 4 and figures["stage_contacts_median"] >= 4  # 4 wheels on the floor
    assert figures["stage_dofs"] == 102 and 0 < figures["stage_awake_dofs_median"] <= 102


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["bench", "physics", "--seconds", "0"], "--seconds must lie in (0, 3600]"),
        (["bench", "physics", "--seconds", "inf"], "--seconds must lie in (0, 3600]"),  # was a traceback
        (["bench", "physics", "--seed", "-1"], "--seed must be a non-negative integer"),
        (["bench", "physics", "--trials", "2"], "--trials must be at least 3"),
        (["bench", "physics", "--trial-time-limit", "0"], "--trial-time-limit must be a positive number"),
        (["bench", "figure8", "--backends", "3"], "--backends must list some of 1, 2, dask"),
        (["bench", "figure8", "--trials", "0"], "--trials must be >= 1"),
        (["view", "--seed", "-1"], "--seed must be a non-negative integer"),
        (["view", "--victims", "1000"], "--victims 1000 --hazards 3: 2006 objects need"),  # was minutes
        (["trial", "--condition", "independent", "--strategy", "max_own", "--seed", "-1"], "--seed must"),
        (["trial", "--condition", "independent", "--strategy", "max_own", "--time-limit", "0"],
         "--time-limit-s must be a positive number of seconds"),
        (["experiment", "cleanup", "--seed", "-1"], "--seed must be a non-negative integer"),
        (["experiment", "cleanup", "--time-limit", "nan"], "--time-limit-s must be a positive number"),
        (["experiment", "cleanup", "--trials", "10000000000"], "--trials must lie within 1..100000"),
        (["experiment", "cleanup", "--scheduler", "bogus"], "--scheduler 'bogus' is not a scheduler address"),
    ],
)
def test_bad_input_is_refused_in_one_line(argv, message, capsys, tmp_path):
    if argv[0] == "experiment":
        argv = [*argv, "--out", str(tmp_path / "out"), "--no-progress"]
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert message in err and len(err.strip().splitlines()) == 1, err


def test_experiment_refuses_an_out_that_is_a_file(capsys, tmp_path):
    (tmp_path / "file").write_text("x")
    argv = ["experiment", "cleanup", "--out", str(tmp_path / "file"), "--trials", "1", "--no-progress"]
    assert main(argv) == 2
    assert "cannot make the results folder" in capsys.readouterr().err


def test_view_says_plainly_that_it_needs_a_display(capsys, monkeypatch):
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    assert main(["view", "--victims", "1", "--hazards", "0"]) == 2
    assert "the viewer needs a display" in capsys.readouterr().err


def test_view_json_lists_the_scene(capsys):
    assert main(["view", "--json", "--victims", "1", "--hazards", "1"]) == 0
    scene = json.loads(capsys.readouterr().out)
    assert scene["robots"] == ["robot", "operator"]
    expected = ["hazard_heavy_0", "hazard_light_0", "victim_heavy_0", "victim_light_0"]
    assert sorted(scene["objects"]) == expected
