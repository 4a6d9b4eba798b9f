"""The command line's error contract: sitrobot's own errors are one line and exit 2; anything else is a
bug, shown with its traceback; SIGTERM stops a run cleanly; files that cannot be written are named."""

from __future__ import annotations

import errno
import json
import os
import signal
import subprocess
import sys
import time

import pytest

from sitrobot.cli import main

TINY = ["--trials", "1", "--time-limit-s", "0.2", "--victims", "1", "--hazards", "1"]  # 4 short trials


def test_a_bug_shows_its_traceback_and_asks_to_report_it(capsys, monkeypatch):
    import sitrobot.commands.analyze as analyze

    def broken(decision, full=False):
        return {}["no such key"]  # a KeyError in sitrobot's own code, not in the user's input

    monkeypatch.setattr(analyze, "render_text", broken)
    assert main(["analyze", "--robot", "[[1,2],[3,4]]", "--human", "[[4,3],[2,1]]"]) == 1
    err = capsys.readouterr().err
    assert "Traceback (most recent call last)" in err and "KeyError" in err
    last = err.strip().splitlines()[-1]
    assert last.startswith("sitrobot analyze: internal error: this is a bug in sitrobot ")
    assert "please report it" in last


def test_bad_input_is_still_one_line_exit_2(capsys):
    assert main(["analyze", "--robot", "[[1,2],[3,4]]", "--human", "[[1,2]]"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "robot outcomes are 2x2 but human outcomes are 1x2" in err


@pytest.mark.parametrize(("argv", "message"), [
    (["--robot", "[" * 3000 + "]" * 3000, "--human", "[[1]]"],
     "--robot is nested 3000 levels deep; a matrix (a list of rows of numbers) is nested 2"),
    (["--robot", "[[[1]]]", "--human", "[[1]]"], "--robot is nested 3 levels deep"),
    (["--robot", json.dumps([[0] * 501]), "--human", json.dumps([[0] * 501])],
     "robot outcomes are 1x501: at most 500 actions per person"),
])
def test_analyze_refuses_deep_and_large_input(capsys, argv, message):
    assert main(["analyze", *argv]) == 2
    out, err = capsys.readouterr()
    assert out == "" and err.count("\n") == 1 and message in err, err


def test_analyze_refuses_a_deep_or_large_file(capsys, tmp_path):
    deep = tmp_path / "deep.json"
    deep.write_text("[" * 3000 + "]" * 3000)
    assert main(["analyze", "--file", str(deep)]) == 2
    assert "is nested 3000 levels deep" in capsys.readouterr().err
    large = tmp_path / "large.json"
    with large.open("w") as handle:  # sparse: the size is refused before anything is read
        handle.truncate(33 * 2**20)
    assert main(["analyze", "--file", str(large)]) == 2
    assert f"matrix file {large} is 33 MB: at most 32 MB" in capsys.readouterr().err


def test_analyze_summarises_a_large_matrix_unless_asked(capsys):
    cells = json.dumps([[(i * 7 + j) % 24 for j in range(30)] for i in range(30)])
    assert main(["analyze", "--robot", cells, "--human", cells]) == 0
    out = capsys.readouterr().out
    assert "30 robot actions x 30 human actions" in out and "--full prints it" in out
    assert len(out.splitlines()) == 7 and "effective matrix: 30x30" in out
    assert main(["analyze", "--robot", cells, "--human", cells, "--full"]) == 0
    assert len(capsys.readouterr().out.splitlines()) == 2 + 30 + 5


def test_analyze_and_trial_write_location_values_alike(capsys):
    assert main(["analyze", "--robot", "[[3,0],[0,2]]", "--human", "[[1.5,0],[0,4]]"]) == 0
    line = next(x for x in capsys.readouterr().out.splitlines() if x.startswith("location"))
    assert line == ("location: alpha_robot=+0.9630 alpha_human=+0.8538 beta=+0.6452 gamma=+0.7392 "
                    "gamma_star=+0.5842 delta=-0.0753")
    assert main(["trial", "--condition", "independent", "--strategy", "max_own", "--time-limit-s", "0.2",
                 "--victims", "1", "--hazards", "1"]) == 0
    out = capsys.readouterr().out
    assert "1 victim, 1 hazard (perceived by state)" in out  # one of each: singular
    assert "delivered: 0 victims, 0 hazards" in out
    location = next(x for x in out.splitlines() if x.startswith("location"))
    assert " alpha_robot=+" in location and " alpha_human=" in location and " gamma_star=" in location


def test_an_unwritable_figure_is_named_and_a_second_run_writes_it(capsys, tmp_path, monkeypatch):
    from matplotlib.figure import Figure

    out = tmp_path / "run"

    def full_disk(self, *args, **kwargs):
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))

    monkeypatch.setattr(Figure, "savefig", full_disk)
    assert main(["experiment", "cleanup", *TINY, "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1, err
    assert (f"cannot write {out / 'figure8.png'}: {os.strerror(errno.ENOSPC)} (all 4 trials are kept in "
            f"{out / 'results.jsonl'}; run again to write the summary and figure)") in err
    assert sorted(p.name for p in out.iterdir()) == ["manifest.json", "results.jsonl", "summary.json"]
    lines = (out / "results.jsonl").read_bytes()
    monkeypatch.undo()
    assert main(["experiment", "cleanup", *TINY, "--out", str(out)]) == 0
    assert (out / "figure8.png").stat().st_size > 10_000
    assert (out / "results.jsonl").read_bytes() == lines  # no trial ran again


def test_a_read_only_results_folder_is_one_line(capsys, tmpfs):
    out = tmpfs.mount("ro", read_only=True)
    assert main(["experiment", "cleanup", *TINY, "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and f"cannot write {out / 'manifest.json'}: " in err, err


def test_an_unreachable_scheduler_is_one_line_and_leaves_no_folder(capsys, tmp_path):
    pytest.importorskip("distributed")
    out = tmp_path / "never"
    assert main(["experiment", "cleanup", "--scheduler", "tcp://127.0.0.1:9", "--scheduler-timeout-s", "1",
                 "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "cannot reach the Dask scheduler at tcp://127.0.0.1:9 within 1 s" in err
    assert not out.exists()


def test_the_scheduler_timeout_default_is_the_runners():
    from sitrobot.cli import build_parser
    from sitrobot.experiments.runner import SCHEDULER_TIMEOUT_S

    args = build_parser().parse_args(["experiment", "cleanup"])
    assert args.scheduler_timeout_s == SCHEDULER_TIMEOUT_S
    old = build_parser().parse_args(["experiment", "cleanup", "--time-limit", "5",
                                     "--scheduler-timeout", "2"])
    assert (old.time_limit_s, old.scheduler_timeout_s) == (5.0, 2.0)  # the old spellings still work


def _loky_workers(pid: int) -> list[int]:
    psutil = pytest.importorskip("psutil")  # comes with distributed

    children = psutil.Process(pid).children(recursive=True)
    return [c.pid for c in children if "loky" in " ".join(c.cmdline()) and "resource_tracker"
            not in " ".join(c.cmdline())]


def _gone(pid: int) -> bool:
    psutil = pytest.importorskip("psutil")  # comes with distributed

    try:
        return psutil.Process(pid).status() == psutil.STATUS_ZOMBIE
    except psutil.NoSuchProcess:
        return True


def test_sigterm_stops_the_run_and_its_workers_cleanly(tmp_path):
    pytest.importorskip("psutil")  # comes with distributed
    if len(os.sched_getaffinity(0)) < 2:
        pytest.skip("needs 2 CPUs for 2 workers")
    out = tmp_path / "run"
    # 10 trials per condition: more than the run gets through before the signal (a trial takes ~1-2 s)
    command = [sys.executable, "-m", "sitrobot", "experiment", "cleanup", "--trials", "10", "--jobs", "2",
               "--time-limit-s", "60", "--out", str(out)]
    run = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, cwd=tmp_path)
    workers: list[int] = []
    try:
        deadline = time.monotonic() + 120
        while len(workers) < 2 and time.monotonic() < deadline and run.poll() is None:
            workers = _loky_workers(run.pid)
            time.sleep(0.2)
        assert len(workers) == 2, "the workers did not start"
        time.sleep(2.0)  # into their first trials
        run.send_signal(signal.SIGTERM)
        _, err = run.communicate(timeout=60)
        assert run.returncode == 143, err.decode()
        text = err.decode()
        assert text.strip().splitlines()[-1] == "sitrobot experiment: terminated"
        assert "leaked" not in text and "Traceback" not in text and "resource_tracker" not in text, text
        deadline = time.monotonic() + 5
        while not all(_gone(pid) for pid in workers):
            assert time.monotonic() < deadline, "the workers outlived the run"
            time.sleep(0.1)
        # the trials that finished before the signal are kept whole; nothing is half-written
        text = (out / "results.jsonl").read_text()
        assert text == "" or text.endswith("\n")
        records = [json.loads(line) for line in text.splitlines()]
        assert len(records) < 40 and all("trial" in record and "status" in record for record in records)
    finally:
        run.kill()
        for pid in workers:
            if not _gone(pid):
                os.kill(pid, signal.SIGKILL)


def test_progress_bars_only_on_a_terminal_or_when_asked(tmp_path):
    spec = tmp_path / "tiny.toml"
    spec.write_text('[[job]]\nkind = "cleanup"\nout = "spec-run"\n[job.params]\ntrials = 1\n'
                    "time_limit_s = 0.2\nvictims = 1\nhazards = 1\n")
    quiet = subprocess.run([sys.executable, "-m", "sitrobot", "run", str(spec)], capture_output=True,
                           text=True, cwd=tmp_path)  # stderr is a pipe here, not a terminal
    assert quiet.returncode == 0 and quiet.stderr == "", quiet.stderr
    assert (tmp_path / "spec-run" / "results.jsonl").is_file()  # a relative out: the working directory's
    loud = subprocess.run([sys.executable, "-m", "sitrobot", "experiment", "cleanup", *TINY, "--progress",
                           "--out", str(tmp_path / "b")], capture_output=True, text=True)
    assert loud.returncode == 0 and "cleanup trials" in loud.stderr
