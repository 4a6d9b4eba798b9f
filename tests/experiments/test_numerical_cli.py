"""`sitrobot experiment table3|space|mapping` on the command line, and results.json reproducibility."""

import json

from sitrobot.cli import main


def test_experiment_verbs_write_their_files_and_print_json(capsys, tmp_path):
    assert main(["experiment", "table3", "--per-area", "60", "--out", str(tmp_path / "t"), "--json"]) == 0
    printed = json.loads(capsys.readouterr().out)
    assert printed == json.loads((tmp_path / "t/results.json").read_text())
    assert printed["mapping"].keys() == {"l_l", "l_hh", "l_hl"}
    for run in ("a", "b"):
        assert main(["experiment", "space", "--trials", "5", "--matrices", "100", "--seed", "3",
                     "--out", str(tmp_path / run)]) == 0
    assert "max_possible" in capsys.readouterr().out
    assert (tmp_path / "a/results.json").read_bytes() == (tmp_path / "b/results.json").read_bytes()
    assert (tmp_path / "a/figure9.png").stat().st_size > 10_000
    assert main(["experiment", "mapping", "--train", "3000", "--trials", "4", "--matrices", "100",
                 "--depths", "1,2", "--min-leaf", "50", "--partner-trials", "3", "--interactions", "5",
                 "--show-depth", "2", "--out", str(tmp_path / "m")]) == 0
    assert "learned f at depth 2" in capsys.readouterr().out
    assert (tmp_path / "m/mapping.png").is_file() and (tmp_path / "m/mapping.txt").is_file()


def test_bad_arguments_exit_2_with_one_line(capsys, tmp_path):
    for argv, message in (
        (["experiment", "table3", "--per-area", "0"], "error: --per-area must be an integer >= 2"),
        (["experiment", "space", "--trials", "1"], "error: --trials must be an integer >= 2"),
        (["experiment", "mapping", "--depths", "1,x"], "--depths must be integers"),
        (["experiment", "table3", "--seed", "-1", "--out", str(tmp_path)], "--seed must be a non-negative"),
        # sizes that would exhaust memory are bad input too, refused before anything is drawn
        (["experiment", "table3", "--per-area", "10000000"],
         "4 x --per-area (the matrices drawn per round) = 40,000,000 matrices, more than the 5,000,000"),
        (["experiment", "space", "--trials", "10000"], "--trials x --matrices = 10,000,000 matrices"),
        (["experiment", "mapping", "--partner-trials", "20000"],
         "9 partner types x --partner-trials x --interactions = 9,000,000 matrices"),
    ):
        assert main(argv) == 2
        err = capsys.readouterr().err
        assert err.count("\n") == 1 and message in err, err


def test_bad_output_folders_and_quick_job_params_exit_2_with_one_line(capsys, tmp_path):
    a_file = tmp_path / "taken"
    a_file.write_text("")
    spec = tmp_path / "bad.toml"
    cases = [
        (["experiment", "table3", "--per-area", "5", "--out", str(a_file)], f"output folder {a_file} exists"),
        (["experiment", "space", "--trials", "2", "--matrices", "5", "--out", str(a_file)],
         "is not a folder"),
        (["experiment", "mapping", "--depths", "1", "--show-depth", "2"],
         "--show-depth must be an integer 0..1 (the deepest of --depths)"),
    ]
    for argv, message in cases:
        assert main(argv) == 2
        err = capsys.readouterr().err
        assert err.count("\n") == 1 and message in err, err
    # --quick caps sizes: the user's values are checked before the cap, and a spec's `out` must be a folder
    for body, message in (
        ('kind = "table3"\n[job.params]\nper_area = "x"', "per_area must be an integer >= 2, got 'x'"),
        ('kind = "interdependence_space"\n[job.params]\ntrials = [1]', "trials must be an integer >= 2"),
        ('kind = "mapping"\n[job.params]\ndepths = 3', "depths must be a non-empty list"),
        (f'kind = "table3"\nout = "{a_file}"', "cannot make output folder"),
    ):
        spec.write_text(f'[[job]]\nout = "{tmp_path / "out"}"\n{body}\n' if "out =" not in body
                        else f"[[job]]\n{body}\n")
        assert main(["run", str(spec), "--quick", "--json"]) == 2
        err = capsys.readouterr().err
        assert err.count("\n") == 1 and message in err, err


def test_mapping_prints_the_learned_f_at_show_depth_even_if_not_evaluated(capsys, tmp_path):
    assert main(["experiment", "mapping", "--train", "3000", "--trials", "3", "--matrices", "50",
                 "--depths", "1,3", "--min-leaf", "50", "--partner-trials", "2", "--interactions", "2",
                 "--show-depth", "2", "--out", str(tmp_path / "m"), "--json"]) == 0
    learned = json.loads(capsys.readouterr().out)["finer_f"]["learned_f"]
    assert learned["depth"] == 2 and 2 <= len(learned["leaves"]) <= 4
