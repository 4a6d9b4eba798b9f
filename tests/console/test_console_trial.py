"""Trials with a person at the console, the person played by a WebSocket client (no browser needed)."""

from __future__ import annotations

import io
import json
import socket
import threading

import numpy as np
import pytest

from sitrobot.cli import main
from sitrobot.console.client import ConsoleClient
from sitrobot.console.session import Console
from sitrobot.experiments.runner import read_results
from sitrobot.tasks.cleanup_rescue.trial import run_trial
from sitrobot.tasks.cleanup_rescue.trial_config import TrialConfig

SCENE = {"victims": (1, 1), "hazards": (1, 1)}


def free_port() -> int:
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        return int(probe.getsockname()[1])


def test_the_person_decides_and_every_input_is_recorded():
    config = TrialConfig(condition="independent", strategy="max_own", operator="web", time_limit_s=0.5,
                         **SCENE)
    with Console(port=0, timeout_s=20, speed=0, announce=io.StringIO()) as console:
        client = ConsoleClient(console.url).start()
        assert client.wait_for(lambda c: c.role == "control")
        operator = console.operator("web", "test")
        answer = threading.Thread(target=lambda: (
            client.wait_for(lambda c: c.state.get("phase") == "decide"),
            client.send({"type": "camera", "camera": "follow"}),
            client.send("{bad"),
            client.send({"type": "decide", "action": "cleanup"})))
        answer.start()
        result = run_trial(config, np.random.SeedSequence(3), operator=operator)
        answer.join()
        assert client.wait_for(lambda c: c.frames >= 2)
        matrix = client.state.get("matrix")
        client.close()
    assert result["operator_action"] == "cleanup" and result["status"] == "ok"
    kinds = [entry["type"] for entry in result["operator_inputs"]]
    assert kinds == ["connect", "camera", "decide"]  # the malformed message was ignored, not recorded
    decide = result["operator_inputs"][-1]
    assert decide["phase"] == "decide" and decide["t_sim"] == 0.0 and 0.0 <= decide["latency_s"] < 20
    assert result["operator_console"]["decided_by"] == "person"
    # the page showed the person their own outcomes (the matrix's human side)
    assert matrix["human"] == result["matrices"]["figure1"]["human"]


def test_closing_the_tab_keeps_the_trial_going_to_the_timeout():
    config = TrialConfig(condition="dependent", strategy="situation", operator="web", time_limit_s=0.5,
                         **SCENE)
    with Console(port=0, timeout_s=1.5, speed=0, announce=io.StringIO()) as console:
        client = ConsoleClient(console.url).start()
        assert client.wait_for(lambda c: c.role == "control")
        operator = console.operator("web", "test")
        closer = threading.Thread(target=lambda: (
            client.wait_for(lambda c: c.state.get("phase") == "decide"), client.close()))
        closer.start()
        result = run_trial(config, np.random.SeedSequence(3), operator=operator)
        closer.join()
    kinds = [entry["type"] for entry in result["operator_inputs"]]
    assert kinds == ["connect", "disconnect", "timeout"]
    timeout = result["operator_inputs"][-1]
    assert timeout["phase"] == "decide" and timeout["then"] == "max_own" and timeout["latency_s"] >= 1.5
    assert result["operator_console"]["decided_by"] == "timeout" and result["status"] == "ok"
    # max_own on the operator's own outcomes (dependent, V = H = 1: rescue gives V = 1 > H / 2)
    assert result["operator_action"] == "rescue"


def test_trial_with_nobody_at_the_console_records_the_timeout(capsys):
    argv = ["trial", "--operator", "web", "--operator-timeout", "1", "--victims", "1", "--hazards", "1",
            "--seed", "3", "--json", "--port", "0", "--speed", "0", "--time-limit", "0.5"]
    assert main(argv) == 0
    captured = capsys.readouterr()
    result = json.loads(captured.out)
    assert "sitrobot console: open http://127.0.0.1:" in captured.err
    assert [e["type"] for e in result["operator_inputs"]] == ["timeout"]
    console = result["operator_console"]
    assert (console["mode"], console["decided_by"], console["timeout_s"]) == ("web", "timeout", 1.0)


def test_an_experiment_at_the_console_shows_a_page_between_trials_and_resumes(tmp_path, capsys):
    port = free_port()
    out = tmp_path / "run"
    argv = ["experiment", "cleanup", "--operator", "web", "--trials", "1", "--port", str(port),
            "--speed", "0", "--time-limit", "0.3", "--victims", "1", "--hazards", "1", "--out", str(out),
            "--no-progress", "--operator-timeout", "20", "--json"]
    done = {}
    runner = threading.Thread(target=lambda: done.setdefault("status", main(argv)))
    runner.start()
    for _ in range(100):  # the server starts when the command has parsed its options
        client = ConsoleClient(f"http://127.0.0.1:{port}/", answer={"decide": "rescue", "next": True}).start()
        if client.wait_for(lambda c: c.role is not None, 0.2):
            break
    runner.join(120)
    client.close()
    assert done["status"] == 0
    records = read_results(out / "results.jsonl")
    assert len(records) == 4 and {r["operator_action"] for r in records} == {"rescue"}
    for record in records:
        assert record["operator_console"]["decided_by"] == "person"
    # from the second trial on, the page between trials came first and the person started the trial
    starts = [[e for e in r["operator_inputs"] if e["type"] == "next"] for r in records]
    assert sorted(len(s) for s in starts) == [0, 1, 1, 1]
    capsys.readouterr()
    assert main(argv) == 0  # resumed: nothing left to do, nobody is asked anything
    assert len(read_results(out / "results.jsonl")) == 4


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["trial", "--operator", "web", "--operator-timeout", "0"], "--operator-timeout must be a positive"),
        (["trial", "--operator", "web", "--port", "70000"], "--port must be a whole number in 0..65535"),
        (["trial", "--operator", "web", "--speed", "-1"], "--speed must be a number >= 0"),
        (["trial", "--operator", "webb"], "unknown operator 'webb'; known: max_own, min_own,"),
        (["experiment", "cleanup", "--operator", "web", "--jobs", "2"], "--operator web needs --jobs 1"),
    ],
)
def test_bad_console_options_are_refused_in_one_line(argv, message, capsys, tmp_path):
    if argv[0] == "experiment":
        argv = [*argv, "--out", str(tmp_path / "out"), "--no-progress"]
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert message in err and len(err.strip().splitlines()) == 1, err


def drive_config(**overrides) -> TrialConfig:
    settings = {"condition": "independent", "strategy": "situation", "operator": "web-drive",
                "time_limit_s": 20.0, **SCENE, **overrides}
    return TrialConfig(**settings)


def test_web_drive_the_person_drives_the_teleoperated_robot_and_finishes():
    # paced at real time: unpaced, the trial's 8 simulated seconds can pass before the person's messages
    # arrive on a loaded machine; paced, the person has about 5 wall seconds after t = 3 s to finish
    with Console(port=0, timeout_s=20, speed=1, announce=io.StringIO()) as console:
        client = ConsoleClient(console.url, answer={"decide": "rescue"}).start()
        assert client.wait_for(lambda c: c.role == "control")
        operator = console.operator("web-drive", "test")

        def person():
            assert client.wait_for(lambda c: c.state.get("phase") == "drive", 30)
            client.send({"type": "drive", "linear": 1, "angular": 0})
            assert client.wait_for(lambda c: float(c.state["hud"]["t"].split()[0]) > 3.0, 30)
            client.send({"type": "drive", "linear": 0, "angular": 0})
            client.send({"type": "grasp"})  # nothing in front of it: refused, and recorded
            client.send({"type": "finish"})

        thread = threading.Thread(target=person)
        thread.start()
        result = run_trial(drive_config(time_limit_s=8.0), np.random.SeedSequence(3), operator=operator)
        thread.join()
        client.close()
    teleop = result["operator_console"]["teleop"]
    assert teleop["distance_m"] > 0.5
    assert [s["skill"] for s in teleop["skills"]] == ["grasp", "finish"]
    assert "no handle within reach" in teleop["skills"][0]["result"]
    drives = [e for e in result["operator_inputs"] if e["type"] == "drive"]
    assert [(d["linear"], d["angular"]) for d in drives] == [(1.0, 0.0), (0.0, 0.0)]
    assert all(d["phase"] == "drive" and d["t_sim"] > 0 and d["latency_s"] > 0 for d in drives)
    assert result["behaviours"]["operator"]["driven_by"] == "person"
    assert result["outcome"]["operator"] == 0.0  # nothing was carried anywhere


def test_web_drive_with_nobody_at_the_keys_stops_after_the_timeout():
    # real time, so that the wall-clock timeout comes well before the trial's simulated time limit
    with Console(port=0, timeout_s=3.0, speed=1, announce=io.StringIO()) as console:
        client = ConsoleClient(console.url, answer={"decide": "cleanup"}).start()
        assert client.wait_for(lambda c: c.role == "control")
        result = run_trial(drive_config(time_limit_s=6.0), np.random.SeedSequence(3),
                           operator=console.operator("web-drive", "test"))
        client.close()
    timeouts = [e for e in result["operator_inputs"] if e["type"] == "timeout"]
    assert [t["phase"] for t in timeouts] == ["drive"] and timeouts[0]["then"] == "finish"
    assert result["operator_console"]["teleop"]["skills"][-1]["skill"] == "finish"
    transitions = result["behaviours"]["operator"]["transitions"]
    assert transitions[-1]["to"] == "done" and transitions[-1]["t"] < 6.0 and result["status"] == "ok"
