"""`sitrobot study`: specs, the participant's counterbalanced plan, a run at the console and its resume."""

from __future__ import annotations

import json
import socket
import threading
from pathlib import Path

import pytest

from sitrobot.cli import main
from sitrobot.console.client import ConsoleClient
from sitrobot.console.study import load_study, participant_index, participant_plan
from sitrobot.errors import UsageError
from sitrobot.experiments.runner import read_results

REPO = Path(__file__).parents[2]

SMALL = """
[study]
name = "small"
operator = "web"
trials_each = 1
order = "latin_square"
seed = 7
out = "{out}"
victims = [1, 1]
hazards = [1, 1]
time_limit_s = 0.3
speed = 0
[[condition]]
name = "ind"
condition = "independent"
strategy = "situation"
[[condition]]
name = "dep"
condition = "dependent"
strategy = "max_own"
"""


def write_spec(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "study.toml"
    path.write_text(text.format(out=tmp_path / "results"))
    return path


def test_the_shipped_study_spec_loads():
    spec = load_study(REPO / "tasks" / "studies" / "operator_console.toml")
    assert list(spec.conditions) == ["independent-situation", "independent-max_own", "dependent-situation",
                                     "dependent-max_own"]
    assert {c.operator for c in spec.conditions.values()} == {"web"} and spec.trials_each == 2
    assert spec.conditions["dependent-situation"].victims == (1, 6) and spec.operator_timeout_s == 60.0


@pytest.mark.parametrize(
    ("edit", "message"),
    [
        (("[study]", "[study]\ncolour = 1"), "[study]: unknown key(s) ['colour']"),
        (('order = "latin_square"', 'order = "alphabetical"'), "unknown order 'alphabetical'"),
        (('name = "dep"', 'name = "ind"'), "the name 'ind' is used twice"),
        (('strategy = "max_own"', 'strategy = "telepathy"'),
         "condition 2 (dep): unknown strategy 'telepathy'"),
        (('name = "dep"', 'name = "../dep"'), "name must be 1-64 letters"),
        (('operator = "web"', 'operator = "max_own"'), "operator must be one of web, web-drive"),
        (("trials_each = 1", "trials_each = 0"), "trials_each must be a whole number in 1..1000"),
    ],
)
def test_bad_study_specs_are_refused_naming_what_is_wrong(tmp_path, edit, message):
    path = write_spec(tmp_path, SMALL.replace(*edit, 1))
    with pytest.raises(UsageError) as caught:
        load_study(path)
    assert message in str(caught.value) and str(path) in str(caught.value)


def test_the_participant_index_comes_from_the_id_or_from_index():
    assert participant_index("P07", None) == 7 and participant_index("alice", 3) == 3
    with pytest.raises(UsageError, match="give --index N"):
        participant_index("alice", None)
    with pytest.raises(UsageError, match="--index must be a whole number >= 1"):
        participant_index("P1", 0)


def test_participants_meet_the_conditions_in_counterbalanced_blocks_on_the_same_scenes():
    spec = load_study(REPO / "tasks" / "studies" / "operator_console.toml")
    orders = [participant_plan(spec, index)[0] for index in (1, 2, 3, 4)]
    for position in range(4):  # each condition once in each position over four participants
        assert sorted(order[position] for order in orders) == sorted(spec.conditions)
    order, trials = participant_plan(spec, 2)
    assert [(t.condition, t.index) for t in trials] == [(name, k) for name in order for k in (0, 1)]
    _, others = participant_plan(spec, 3)
    seeds = {(t.condition, t.index): t.seed.spawn_key for t in trials}
    assert all(seeds[(t.condition, t.index)] == t.seed.spawn_key for t in others)  # the same scenes
    assert trials[0].seed.spawn_key == trials[2].seed.spawn_key  # trial 0 of two conditions: one scene


def free_port() -> int:
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        return int(probe.getsockname()[1])


def run_participant(argv: list[str], port: int) -> tuple[int, ConsoleClient]:
    done: dict[str, int] = {}
    runner = threading.Thread(target=lambda: done.setdefault("status", main(argv)))
    runner.start()
    client = None
    for _ in range(200):
        client = ConsoleClient(f"http://127.0.0.1:{port}/", answer={"decide": "rescue", "next": True}).start()
        if client.wait_for(lambda c: c.role is not None, 0.2):
            break
    runner.join(120)
    client.close()
    return done["status"], client


def test_a_participant_runs_through_the_study_and_resumes_after_a_crash(tmp_path, capsys):
    spec = write_spec(tmp_path, SMALL)
    port = free_port()
    argv = ["study", str(spec), "--participant", "P02", "--port", str(port), "--operator-timeout", "20",
            "--no-progress", "--json"]
    status, client = run_participant(argv, port)
    assert status == 0
    folder = tmp_path / "results" / "P02"
    manifest = json.loads((folder / "manifest.json").read_text())
    assert manifest["participant"] == "P02" and manifest["index"] == 2
    assert manifest["order"] == ["dep", "ind"]  # row 1 of the 2-condition square
    records = read_results(folder / "results.jsonl")
    assert [r["condition_name"] for r in records] == ["dep", "ind"]
    assert all(r["operator_action"] == "rescue" and r["operator_console"]["decided_by"] == "person"
               for r in records)
    assert [e["type"] for e in records[0]["operator_inputs"]][:2] == ["connect", "next"]  # the welcome page
    assert any(e["type"] == "next" for e in records[1]["operator_inputs"])  # the page between trials
    # The server sends each browser only the newest state, so the brief "Trial over" overlay between
    # two trials may be superseded by the next page before a loaded machine delivers it.
    assert [t for t in client.titles if t != "Trial over"] == [
        "Welcome, participant P02", "Next: trial 2 of 2", "The study is over: thank you"]
    summary = json.loads(capsys.readouterr().out)
    assert summary["completed"] == 2 and list(summary["conditions"]) == ["dep", "ind"]
    # the process dies during the second trial: its line never made it to the file
    lines = (folder / "results.jsonl").read_text().splitlines(keepends=True)
    (folder / "results.jsonl").write_text(lines[0] + lines[1][:20])
    status, client = run_participant(argv, port)
    assert status == 0
    again = read_results(folder / "results.jsonl")
    assert [r["condition_name"] for r in again] == ["dep", "ind"] and again[0] == records[0]
    assert client.titles == ["Welcome back, participant P02", "The study is over: thank you"]
    assert [e["type"] for e in again[1]["operator_inputs"]][:2] == ["connect", "next"]
    capsys.readouterr()
    assert main(argv) == 0  # nothing left: no console is started, the summary is printed
    assert json.loads(capsys.readouterr().out)["completed"] == 2


def test_a_participant_id_that_is_no_folder_name_is_refused(tmp_path, capsys):
    assert main(["study", str(write_spec(tmp_path, SMALL)), "--participant", "../x", "--index", "1"]) == 2
    assert "--participant must be 1-64 letters" in capsys.readouterr().err
