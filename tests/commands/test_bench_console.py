"""`sitrobot bench console` runs the stream end to end and reports its figures (no timing asserted)."""

from __future__ import annotations

import json

from sitrobot.cli import main


def test_bench_console_reports_frames_received_over_the_websocket(capsys):
    assert main(["bench", "console", "--seconds", "0.5", "--json"]) == 0
    figures = json.loads(capsys.readouterr().out)
    assert (figures["width"], figures["height"]) == (640, 480)
    for run in ("paced", "capacity"):
        row = figures[run]
        assert row["frames_received"] >= 2 and row["frames_published"] >= row["frames_received"] - 1
        assert row["decided_by"] == "person" and row["sim_s"] >= 0.5 and row["frame_kB"] > 5
    assert figures["frames_per_s"] == figures["paced"]["frames_per_s"] > 0


def test_bench_console_refuses_bad_options(capsys):
    assert main(["bench", "console", "--seconds", "0"]) == 2
    assert "--seconds must lie in [0.5, 600]" in capsys.readouterr().err
