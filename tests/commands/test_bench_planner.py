"""`sitrobot bench planner`: refused input; both searches on the recorded Figure 8 queries, with the
documented keys; and (slow) the queries recorded from the trial itself."""

import json
from pathlib import Path

import pytest

from sitrobot.cli import main

QUERIES = Path(__file__).parents[1] / "data" / "lattice_queries.json"


def test_bad_input_is_a_one_line_error(capsys, tmp_path):
    assert main(["bench", "planner", "--repeats", "0"]) == 2
    assert capsys.readouterr().err.strip() == "sitrobot bench: error: --repeats must be at least 1, got 0"
    assert main(["bench", "planner", "--queries", str(tmp_path / "none.json")]) == 2
    assert "cannot read lattice queries from" in capsys.readouterr().err
    (tmp_path / "bad.json").write_text('{"rects": []}')
    assert main(["bench", "planner", "--queries", str(tmp_path / "bad.json")]) == 2
    assert "holds no list of lattice queries" in capsys.readouterr().err
    (tmp_path / "short.json").write_text('[{"rects": []}]')
    assert main(["bench", "planner", "--queries", str(tmp_path / "short.json")]) == 2
    assert "lattice query 0 has no 'planner'" in capsys.readouterr().err
    query = json.loads(QUERIES.read_text())[0]
    (tmp_path / "odd.json").write_text(json.dumps([{**query, "start": "here"}]))
    assert main(["bench", "planner", "--queries", str(tmp_path / "odd.json")]) == 2
    assert "a lattice query cannot be planned" in capsys.readouterr().err
    assert main(["bench", "planner", "--queries", str(QUERIES), "--save", str(tmp_path / "q.json")]) == 2
    assert "--save" in capsys.readouterr().err


def test_recorded_queries_plan_the_same_paths_with_both_searches(capsys):
    assert main(["bench", "planner", "--queries", str(QUERIES), "--repeats", "1", "--json"]) == 0
    figures = json.loads(capsys.readouterr().out)
    assert figures["queries"] == 19 and figures["paths_found"] == 19
    assert figures["same_paths"] is True
    assert figures["reference_ms_per_plan"] > 0 and figures["compiled_ms_per_plan"] > 0
    assert figures["speedup"] == pytest.approx(figures["reference_cpu_s"] / figures["compiled_cpu_s"])


@pytest.mark.slow
def test_the_costliest_figure8_trial_is_recorded_and_replayed(capsys, tmp_path):
    saved = tmp_path / "queries.json"
    assert main(["bench", "planner", "--repeats", "1", "--save", str(saved), "--json"]) == 0
    figures = json.loads(capsys.readouterr().out)
    assert figures["trial_sim_s"] > 100 and figures["queries"] >= 5 and figures["same_paths"] is True
    assert len(json.loads(saved.read_text())) == figures["queries"]
