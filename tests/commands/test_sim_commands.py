"""`sitrobot bench physics` and `sitrobot view` through the CLI's main()."""

from __future__ import annotations

import json

from sitrobot.cli import main


def test_bench_physics_prints_the_issue_figures(capsys):
    assert main(["bench", "physics", "--seconds", "0.5", "--json"]) == 0
    figures = json.loads(capsys.readouterr().out)
    for key in ("n_robots", "steps_per_s", "compile_s", "warnings", "rest_drift_m", "drive_speed_rel_error"):
        assert key in figures
    assert figures["n_robots"] == 2 and figures["n_objects"] == 12
    assert figures["warnings"] == 0 and figures["rest_drift_m"] < 0.002
    assert figures["drive_speed_rel_error"] < 0.05 and figures["steps_per_s"] > 0


def test_bench_physics_refuses_a_non_positive_duration(capsys):
    assert main(["bench", "physics", "--seconds", "0"]) == 2
    assert "--seconds must be > 0, got 0.0" in capsys.readouterr().err


def test_view_says_plainly_that_it_needs_a_display(capsys, monkeypatch):
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    assert main(["view", "--victims", "1", "--hazards", "0"]) == 2
    assert "the viewer needs a display" in capsys.readouterr().err


def test_view_json_lists_the_scene(capsys):
    assert main(["view", "--json", "--victims", "1", "--hazards", "1"]) == 0
    scene = json.loads(capsys.readouterr().out)
    assert scene["robots"] == ["autonomous", "teleoperated"]
    expected = ["hazard_heavy_0", "hazard_light_0", "victim_heavy_0", "victim_light_0"]
    assert sorted(scene["objects"]) == expected
