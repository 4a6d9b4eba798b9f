"""sitrobot finds its models and specs as package data; bundled specs run by name; --version is the
installed distribution's."""

from __future__ import annotations

import json
import re
from importlib import metadata
from pathlib import Path

import pytest

from sitrobot import resources
from sitrobot.cli import main
from sitrobot.errors import UsageError

REPO = Path(__file__).resolve().parents[1]


def _files(folder: Path) -> set[str]:
    return {str(path.relative_to(folder)) for path in folder.rglob("*") if path.is_file()}


def test_the_package_data_is_the_repositorys_models_and_tasks_folders():
    # one copy: the package's folders are the top-level ones (links in a checkout), file for file
    assert resources.models_dir().resolve() == (REPO / "models").resolve()
    assert resources.specs_dir().resolve() == (REPO / "tasks").resolve()
    assert _files(resources.models_dir()) == _files(REPO / "models")
    arena = resources.model_path("arena", "arena.xml")
    assert arena.read_bytes() == (REPO / "models/arena/arena.xml").read_bytes()


def test_a_missing_model_is_one_error_naming_the_models():
    with pytest.raises(Exception, match=r"MJCF model not found: .*nope\.xml \(the models of this sitrobot: "
                                        r"arena, hazard, victim, wheeled_manipulator"):
        resources.model_path("arena", "nope.xml")


def test_bundled_spec_names_are_the_stems_of_tasks():
    assert resources.spec_names() == sorted(p.stem for p in (REPO / "tasks").glob("*.toml"))
    assert resources.spec_names("study") == sorted(p.stem for p in (REPO / "tasks/studies").glob("*.toml"))
    assert "paper" in resources.spec_names() and "operator_console" in resources.spec_names("study")


def test_a_name_finds_the_bundled_spec_and_an_existing_file_wins(tmp_path, monkeypatch):
    assert resources.find_spec("paper") == resources.specs_dir() / "paper.toml"
    assert resources.find_spec("paper.toml") == resources.specs_dir() / "paper.toml"
    study = resources.specs_dir() / "studies" / "operator_console.toml"
    assert resources.find_spec("operator_console", "study") == study
    monkeypatch.chdir(tmp_path)
    (tmp_path / "paper").write_text("")
    assert resources.find_spec("paper") == Path("paper")  # a file of that name, here
    assert resources.find_spec("sub/mine.toml") == Path("sub/mine.toml")  # a path: the loader's to judge


def test_an_unknown_name_is_refused_with_the_nearest_and_all_bundled_specs(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    with pytest.raises(UsageError, match=r"spec not found: papr is neither a file nor a bundled spec "
                                         r"\(did you mean 'paper'\?\); bundled: cleanup_rescue, .*table3"):
        resources.find_spec("papr")


def test_run_by_name_writes_into_the_working_folder(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    assert main(["run", "figure1", "--json"]) == 0
    summary = json.loads(capsys.readouterr().out)
    assert summary["kind"] == "figure1_sweep" and summary["out"] == "results/figure1"
    assert (tmp_path / "results" / "figure1").is_dir()


def test_run_list_names_and_describes_every_bundled_spec(capsys):
    assert main(["run", "--list"]) == 0
    out = capsys.readouterr().out
    assert [line.split()[0] for line in out.splitlines()] == resources.spec_names()
    assert re.search(r"^paper +All of the paper's experiments$", out, re.M), out
    assert main(["run", "--list", "--json"]) == 0
    listed = json.loads(capsys.readouterr().out)
    assert [spec["name"] for spec in listed] == resources.spec_names()
    assert all(Path(spec["path"]).is_file() for spec in listed)


@pytest.mark.parametrize(("argv", "message"), [
    (["run"], "give a spec file or a bundled spec's name (`sitrobot run --list` lists them)"),
    (["run", "--list", "paper"], "--list takes no spec (got 'paper')"),
    (["run", "nosuchspec"], "spec not found: nosuchspec is neither a file nor a bundled spec"),
    (["run", "tasks/paper.toml"], "spec file not found: tasks/paper.toml (the bundled spec of that name runs "
                                  "as `sitrobot run paper`)"),
    (["study", "tasks/studies/operator_console.toml", "--participant", "P01"],
     "(the bundled spec of that name runs as `sitrobot study operator_console`)"),
    (["study", "nosuchstudy", "--participant", "P01"], "bundled: operator_console"),
])
def test_bad_run_arguments_are_one_line(argv, message, capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and message in err, err


def test_version_is_the_installed_distributions(capsys):
    import sitrobot

    with pytest.raises(SystemExit) as exited:
        main(["--version"])
    assert exited.value.code == 0
    assert capsys.readouterr().out.strip() == f"sitrobot {metadata.version('sitrobot')}"
    assert sitrobot.__version__ == metadata.version("sitrobot")


def test_package_data_in_a_zip_is_copied_out_whole(tmp_path):
    """A zip import has no folder on disk for MuJoCo to read: the data is extracted once, file for file."""
    import zipfile

    archive = tmp_path / "data.zip"
    with zipfile.ZipFile(archive, "w") as packed:
        for path in (REPO / "models").rglob("*"):
            if path.is_file():
                packed.write(path, f"_data/models/{path.relative_to(REPO / 'models')}")
    folder = resources._extracted(zipfile.Path(archive, "_data/"))
    assert folder.is_dir() and not folder.is_relative_to(tmp_path)
    assert _files(folder / "models") == _files(REPO / "models")
    assert (folder / "models/arena/arena.xml").read_bytes() == (REPO / "models/arena/arena.xml").read_bytes()
