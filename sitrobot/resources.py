"""The files sitrobot ships, found as package data: its MJCF models and its bundled specs.

    model_path(folder, file)  models/<folder>/<file>, e.g. model_path("arena", "arena.xml")
    models_dir()              the folder of the models (one folder per model, each with a README)
    specs_dir()               the folder of the bundled specs (tasks/*.toml, tasks/studies/*.toml)
    spec_names(kind)          the bundled experiment specs (kind "run") or study specs (kind "study")
    find_spec(name, kind)     a spec given as a path, or as a bundled spec's name ("paper")

The repository keeps `models/` and `tasks/` at its top level as the one copy (the design card's layout);
`sitrobot/_data/models` and `sitrobot/_data/tasks` are symbolic links to them, which the build follows,
so a wheel or an sdist holds the files themselves. Every lookup goes through importlib.resources from the
`sitrobot` package, so a checkout, an editable install and an installed wheel find the files the same
way, whatever the working directory. MuJoCo and tomllib read files by path; where the package is not a
folder on disk (imported from a zip), the data is copied once into a temporary folder for that.
"""

from __future__ import annotations

import atexit
import difflib
import functools
import os
import shutil
import tempfile
from importlib import resources
from importlib.resources.abc import Traversable
from pathlib import Path

from sitrobot.errors import SitrobotError, UsageError

# kind of spec -> its folder under tasks/
SPEC_FOLDERS = {"run": ".", "study": "studies"}


@functools.cache
def _data_root() -> Path:
    """sitrobot/_data as a folder on disk (extracted first if the package is not one)."""
    root = resources.files("sitrobot").joinpath("_data")
    if isinstance(root, Path):  # a checkout, an editable or an ordinary install
        return root
    return _extracted(root)


def _extracted(root: Traversable) -> Path:
    folder = Path(tempfile.mkdtemp(prefix="sitrobot-data-"))
    atexit.register(_remove, folder, os.getpid())
    _copy_tree(root, folder)
    return folder


def _remove(folder: Path, owner: int) -> None:
    if os.getpid() == owner:  # not a forked child that inherited the handler while the parent still reads
        shutil.rmtree(folder, ignore_errors=True)


def _copy_tree(source: Traversable, target: Path) -> None:
    for entry in source.iterdir():
        if entry.is_dir():
            (target / entry.name).mkdir()
            _copy_tree(entry, target / entry.name)
        else:
            (target / entry.name).write_bytes(entry.read_bytes())


def _data_folder(name: str) -> Path:
    folder = _data_root() / name
    if not folder.is_dir():
        # e.g. a checkout made where git does not create symbolic links (core.symlinks false)
        raise SitrobotError(f"sitrobot's package data is missing: {folder} is not a folder (in a checkout "
                            f"it is a symbolic link to the repository's {name}/ folder)")
    return folder


def models_dir() -> Path:
    """The folder of the MJCF models: one sub-folder per model (see its README.md)."""
    return _data_folder("models")


def specs_dir() -> Path:
    """The folder of the bundled specs: experiment specs at its top, study specs in studies/."""
    return _data_folder("tasks")


def model_path(folder: str, file: str) -> Path:
    """The path of models/<folder>/<file>; SitrobotError if the package holds no such file."""
    path = models_dir() / folder / file
    if not path.is_file():
        raise SitrobotError(f"MJCF model not found: {path} (the models of this sitrobot: "
                            f"{', '.join(sorted(p.name for p in models_dir().iterdir() if p.is_dir()))})")
    return path


def spec_names(kind: str = "run") -> list[str]:
    """The bundled specs of `kind` ("run": `sitrobot run`'s, "study": `sitrobot study`'s), by name."""
    return sorted(path.stem for path in (specs_dir() / SPEC_FOLDERS[kind]).glob("*.toml"))


def find_spec(spec: str | Path, kind: str = "run") -> Path:
    """The spec file `spec` names: a path if one exists there, else the bundled spec of that name.

    A name is a bundled spec's file name without ``.toml`` ("paper" for tasks/paper.toml); an existing
    file wins over a bundled spec of the same name. UsageError, naming the bundled specs, if neither is.
    """
    path = Path(spec)
    names, name = spec_names(kind), path.stem
    if not path.exists() and path.name != str(spec) and path.suffix == ".toml" and name in names:
        # e.g. tasks/paper.toml typed outside the checkout
        raise UsageError(f"spec file not found: {spec} (the bundled spec of that name runs as "
                         f"`sitrobot {kind} {name}`)")
    if path.exists() or path.name != str(spec) or path.suffix not in ("", ".toml"):
        return path  # a path (its errors are the spec loader's: not a file, not TOML...)
    if name in names:
        return specs_dir() / SPEC_FOLDERS[kind] / f"{name}.toml"
    close = difflib.get_close_matches(name, names, n=1)
    hint = f" (did you mean {close[0]!r}?)" if close else ""
    raise UsageError(f"spec not found: {spec} is neither a file nor a bundled spec{hint}; "
                     f"bundled: {', '.join(names)}")
