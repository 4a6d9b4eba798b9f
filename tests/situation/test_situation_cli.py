"""`sitrobot analyze`, `sitrobot bench analysis` and the figure1_sweep job."""

import json
import subprocess
import sys

import pytest

from sitrobot.cli import main


def run_cli(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_analyze_json(capsys):
    code, out, err = run_cli(capsys, "analyze", "--robot", "[[2,0],[0,2]]", "--human", "[[1,0],[0,4]]",
                             "--robot-actions", "cleanup,rescue", "--human-actions", "cleanup,rescue",
                             "--json")
    assert code == 0 and err == ""
    data = json.loads(out)
    assert data["location"] == "l_hh" and data["transformation"] == "max_joint"
    assert data["robot_action"] == "rescue" and data["alpha_robot"] == 1.0
    assert data["components"]["jc_r"] == 2.0


def test_analyze_file_and_text(capsys, tmp_path):
    path = tmp_path / "m.json"
    path.write_text(json.dumps({"robot": [[2, 2], [2, 2]], "human": [[1, 0], [0, 1]]}))
    code, out, _ = run_cli(capsys, "analyze", "--file", str(path), "--convention", "paper")
    assert code == 0
    assert "alpha_robot=undefined" in out and "area: l_l" in out and "robot action: 0" in out
    code, out, _ = run_cli(capsys, "analyze", "--file", str(path), "--json")
    assert json.loads(out)["alpha_robot"] is None


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["--robot", "[[1,2],[3]]", "--human", "[[1,2],[3,4]]"], "robot outcomes are ragged"),
        (["--robot", "[[1,2],[3,4]]", "--human", "[[1,2],[3,NaN]]"],
         r"human outcome \[1\]\[1\] is not finite"),
        (["--robot", "[[1,2],[3,4]", "--human", "[[1,2],[3,4]]"], "--robot is not valid JSON"),
        (["--robot", "[[1,2],[3,4]]"], "give both --robot and --human"),
        (["--robot", "[[1,2],[3,4]]", "--human", "[[1,2],[3,4]]", "--robot-actions", "a,a"], "duplicated: a"),
        (["--file", "/nonexistent/m.json"], "matrix file not found"),
    ],
)
def test_analyze_bad_input_exit_2_one_line(capsys, argv, message):
    code, out, err = run_cli(capsys, "analyze", *argv)
    assert code == 2 and out == ""
    assert err.count("\n") == 1 and err.startswith("sitrobot analyze: error: ")
    assert __import__("re").search(message, err)


def test_analyze_file_that_is_no_json_text(capsys, tmp_path):
    binary = tmp_path / "m.json"
    binary.write_bytes(b"\xff\xfe\x00")
    for path, message in ((binary, "is not UTF-8 text"), (tmp_path, "is not a file")):
        code, out, err = run_cli(capsys, "analyze", "--file", str(path))
        assert code == 2 and out == "" and err.count("\n") == 1
        assert f"matrix file {path} {message}" in err


def test_bench_json(capsys):
    code, out, _ = run_cli(capsys, "bench", "analysis", "--matrices", "20000", "--repeat", "1", "--json")
    data = json.loads(out)
    assert code == 0 and data["batch_2x2_per_s"] > 0 and data["scalar_per_s"] > 0
    for argv, message in ((["--matrices", "10"], "--matrices must be between 1,000 and 20,000,000, got 10"),
                          (["--matrices", "10000000000"], "got 10,000,000,000"),
                          (["--repeat", "0"], "--repeat must be at least 1"),
                          (["--seed", "-1"], "--seed must be a non-negative integer, got -1")):
        code, out, err = run_cli(capsys, "bench", "analysis", *argv)
        assert code == 2 and out == "" and err.count("\n") == 1 and message in err


def test_figure1_sweep_job(tmp_path):
    from sitrobot.experiments.figure1_sweep import run_job
    from sitrobot.specs import RunOptions

    summary = run_job({"victims": [1, 3], "hazards": [2, 4]}, tmp_path, RunOptions())
    cases = json.loads((tmp_path / "figure1.json").read_text())["cases"]
    assert len(cases) == 2 * 3 * 3 and "dependent" in summary["text"]
    assert all(c["location"] == "l_l" for c in cases if c["condition"] == "independent")
    # dependent, V = 2, H = 2: robot [[2, 0], [0, 1]], BC = PC = 0.5, JC = 1.5, alpha_R = 2.5 / 2.75
    case = next(c for c in cases if (c["condition"], c["victims"], c["hazards"]) == ("dependent", 2, 2))
    assert case["location"] == "l_hh" and abs(case["alpha_robot"] - 2.5 / 2.75) < 1e-12
    assert summary["totals"]["dependent"]["situation_robot_outcome"] >= \
        summary["totals"]["dependent"]["control_robot_outcome"]
    with pytest.raises(ValueError, match="unknown parameter"):
        run_job({"victim": [1, 2]}, tmp_path, RunOptions())
    with pytest.raises(ValueError, match="victims must be \\[first, last\\]"):
        run_job({"victims": [3, 1]}, tmp_path, RunOptions())


def test_figure1_sweep_tie_rule(tmp_path):
    from sitrobot.experiments.figure1_sweep import run_job
    from sitrobot.specs import RunOptions

    def robot_actions(tie):
        run_job({"victims": [1, 6], "hazards": [1, 6], "tie": tie}, tmp_path, RunOptions())
        data = json.loads((tmp_path / "figure1.json").read_text())
        assert data["tie"] == tie
        return {(c["condition"], c["victims"], c["hazards"]): c["robot_action"] for c in data["cases"]}

    first, partner = robot_actions("first"), robot_actions("partner")
    # only the dependent V = H cells tie (max_joint [[1.5 H, 0], [0, 1.5 V]]): partner joins the rescue
    changed = sorted(key for key in first if first[key] != partner[key])
    assert changed == [("dependent", k, k) for k in range(1, 7)]
    assert all(first[key] == "cleanup" and partner[key] == "rescue" for key in changed)
    with pytest.raises(ValueError, match="unknown tie rule 'last'; known: first, partner"):
        run_job({"tie": "last"}, tmp_path, RunOptions())


def test_import_loads_no_mujoco_scipy_or_numba():
    code = ("import sys, sitrobot.situation as s; s.decide(s.figure1('dependent', 2, 3)); "
            "print(sorted(m for m in ('mujoco', 'dm_control', 'scipy', 'numba') if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "[]"


def test_analyze_refuses_outcomes_too_large_without_warnings(capsys):
    code, out, err = run_cli(capsys, "analyze", "--robot", "[[1e308,1e308],[1e308,1e308]]",
                             "--human", "[[1,2],[3,4]]", "--json")
    assert code == 2 and out == "" and err.count("\n") == 1
    assert "robot outcome [0][0] is too large to analyse" in err


def test_the_compiled_kernel_follows_an_edited_formulas_file(tmp_path):
    """numba checks a cached kernel against kernel.py only; an edit of formulas.py must still count."""
    import shutil
    from pathlib import Path

    package = Path(__file__).resolve().parents[2] / "sitrobot"
    copy = tmp_path / "sitrobot"
    (copy / "situation").mkdir(parents=True)
    shutil.copy(package / "__init__.py", copy)
    shutil.copy(package / "errors.py", copy)
    for source in (package / "situation").glob("*.py"):
        shutil.copy(source, copy / "situation")
    code = ("import numpy as np; from sitrobot.situation import analyze_batch; "
            "r = np.array([[[4., 2], [1, 3]]]); h = np.array([[[1., 5], [2, 0]]]); "
            "print(float(analyze_batch(r, h, backend='numba').location.beta[0]))")

    def beta() -> float:
        out = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, capture_output=True, text=True,
                             check=True).stdout
        return float(out)

    assert beta() == pytest.approx(-8 / 19)  # compiles and caches the kernel
    formulas = copy / "situation" / "formulas.py"
    text = formulas.read_text()
    assert text.count("beta = 2.0 *") == 1
    formulas.write_text(text.replace("beta = 2.0 *", "beta = 1.0 *"))
    assert beta() == pytest.approx(-4 / 19)  # not the cached kernel's old formula
