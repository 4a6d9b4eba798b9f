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
