"""The Figure 8 benchmark's harness: a whole experiment in a child process, its time and throughput."""

from __future__ import annotations

from sitrobot.bench.figure8 import run_benchmark


def test_one_backend_reports_wall_cpu_and_simulated_time():
    figures = run_benchmark(1, ["1"], ["--time-limit", "1", "--victims", "1", "--hazards", "1"])
    assert figures["failed_trials_1"] == 0 and figures["same_results"]
    assert abs(figures["sim_s_1"] - 4 * 1.0) < 0.2  # four conditions, one trial each, cut at 1 s
    assert 0 < figures["cpu_s_1"] and 0 < figures["wall_s_1"]
    assert figures["throughput_1"] == figures["sim_s_1"] / figures["wall_s_1"]
    assert figures["cpu_per_sim_s_1"] == figures["cpu_s_1"] / figures["sim_s_1"]
