"""The spec loader refuses bad specs with one clear message and resolves includes in order."""

from pathlib import Path

import pytest

from sitrobot.cli import main
from sitrobot.errors import UsageError
from sitrobot.specs import load_spec

REPO = Path(__file__).resolve().parents[1]


def write(path: Path, text: str) -> Path:
    path.write_text(text)
    return path


def test_every_committed_spec_loads():
    for spec in sorted((REPO / "tasks").glob("*.toml")):
        assert load_spec(spec), spec


def test_includes_run_first_and_in_order(tmp_path):
    write(tmp_path / "a.toml", '[[job]]\nkind = "figure1_sweep"\nout = "A"\n')
    write(tmp_path / "b.toml", '[[job]]\nkind = "figure1_sweep"\nout = "B"\n')
    top = write(
        tmp_path / "top.toml", 'include = ["a.toml", "b.toml"]\n[[job]]\nkind = "figure1_sweep"\nout = "C"\n'
    )
    assert [job.out.name for job in load_spec(top)] == ["A", "B", "C"]


@pytest.mark.parametrize(
    "text, message",
    [
        ('[[job]]\nkind = "nope"\n', "unknown kind 'nope'; known kinds: "),
        ("[[job]]\nout = 'x'\n", "missing 'kind'"),
        ('colour = "red"\n', "unknown top-level key(s) ['colour']"),
        ('[[job]]\nkind = "figure1_sweep"\nwhen = 1\n', "unknown key(s) ['when']"),
        ("description = 'empty'\n", "declares no job"),
        ("this is = = not toml", "not valid TOML"),
    ],
)
def test_bad_specs_are_refused_with_a_named_reason(tmp_path, text, message):
    with pytest.raises(UsageError, match=None) as error:
        load_spec(write(tmp_path / "bad.toml", text))
    assert message in str(error.value)


def test_include_cycle_is_refused(tmp_path):
    write(tmp_path / "a.toml", 'include = ["b.toml"]\n')
    write(tmp_path / "b.toml", 'include = ["a.toml"]\n')
    with pytest.raises(UsageError, match="include cycle"):
        load_spec(tmp_path / "a.toml")


def test_cli_reports_a_missing_spec_in_one_line(capsys):
    assert main(["run", "no/such/spec.toml"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "spec file not found: no/such/spec.toml" in err


def test_a_bad_parameter_value_names_the_job_and_its_spec(tmp_path, capsys):
    spec = write(tmp_path / "bad.toml", f'[[job]]\nkind = "cleanup"\nout = "{tmp_path / "o"}"\n'
                 "params = { trials = 0 }\n")
    assert main(["run", str(spec)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1
    assert f"{spec}: job 1 (cleanup): trials must lie within 1..100000, got 0" in err


@pytest.mark.parametrize(
    "text, message",
    [
        ('[job]\nkind = "table3"\n', "[job] is a single table; write each job as [[job]] (double brackets)"),
        ('include = "a.toml"\n', "include must be a list of spec files, e.g. include = [\"table3.toml\"]; "
                                 "got 'a.toml'"),
        ('[[job]]\nkind = "table3"\nparams = "per_area=1"\n', "job 1 (table3): params must be a table"),
        ('[[job]]\nkind = "table3"\nout = 3\n', "job 1 (table3): out must be a folder name (a string)"),
        ("job = [1, 2]\n", "job 1: a job must be a [[job]] table, got a number"),
        ("description = 3\n[[job]]\nkind = 'table3'\n", "description must be a string, got a number"),
        ('[[job]]\nkind = "tabel3"\n', "unknown kind 'tabel3' (did you mean 'table3'?)"),
        ('[[job]]\nkind = "table3"\n[job.params]\nconvention = "Kelley"\n',
         "job 1 (table3): unknown convention 'Kelley'; known: kelley, paper"),
        ('[[job]]\nkind = "cleanup"\n[job.params]\ntime_limit = 5\n',
         "job 1 (cleanup): unknown parameter(s) ['time_limit'] (did you mean 'time_limit_s'?); known: "),
        ('[[job]]\nkind = "cleanup"\n[job.params]\nperception = "eyes"\n',
         "job 1 (cleanup): unknown perception 'eyes'; known: state, camera"),
        ('[[job]]\nkind = "plugin_soccer"\n[job.params]\nteam_size = 0\n',
         "job 1 (plugin_soccer): team_size must be an integer >= 1, got 0"),
        ('[[job]]\nkind = "figure1_sweep"\nout = "same"\n[[job]]\nkind = "table3"\nout = "same"\n',
         "job 2 (table3): out 'same' is also the folder of"),
    ],
)
def test_every_part_of_a_spec_is_checked_naming_the_file_and_the_job(tmp_path, text, message):
    path = write(tmp_path / "bad.toml", text)
    with pytest.raises(UsageError) as error:
        load_spec(path)
    assert str(error.value).startswith(f"{path}: ") and message in str(error.value), str(error.value)


def test_a_bad_last_job_stops_the_spec_before_the_first_job_runs(tmp_path, capsys):
    first, last = tmp_path / "first", tmp_path / "last"
    spec = write(tmp_path / "two.toml", f'[[job]]\nkind = "figure1_sweep"\nout = "{first}"\n'
                 f'[[job]]\nkind = "table3"\nout = "{last}"\n[job.params]\nper_area = "many"\n')
    assert main(["run", str(spec)]) == 2
    out, err = capsys.readouterr()
    assert out == "" and err.count("\n") == 1
    assert f"{spec}: job 2 (table3): per_area must be an integer >= 2, got 'many'" in err
    assert not first.exists() and not last.exists()


def test_a_job_refused_when_it_runs_leaves_no_empty_folder(tmp_path, capsys):
    pytest.importorskip("distributed")
    out = tmp_path / "deep" / "cleanup"
    spec = write(tmp_path / "dask.toml", f'[[job]]\nkind = "cleanup"\nout = "{out}"\n[job.params]\n'
                 'scheduler = "tcp://127.0.0.1:9"\nscheduler_timeout_s = 1\n')
    assert main(["run", str(spec)]) == 2
    err = capsys.readouterr().err
    assert f"{spec}: job 1 (cleanup): cannot reach the Dask scheduler at tcp://127.0.0.1:9" in err
    assert not (tmp_path / "deep").exists()


def test_spec_and_command_line_use_one_name_per_setting():
    from sitrobot.cli import build_parser
    from sitrobot.experiments.cleanup import JOB_PARAMS
    from sitrobot.specs import option_name

    parser = build_parser()
    cleanup = parser._subparsers._group_actions[0].choices["experiment"]
    options = {o for a in cleanup._subparsers._group_actions[0].choices["cleanup"]._actions
               for o in a.option_strings}
    assert {option_name(key) for key in JOB_PARAMS} <= options  # --time-limit-s, --scheduler-timeout-s...
    assert option_name("time_limit_s") == "--time-limit-s" and option_name("per_area") == "--per-area"
