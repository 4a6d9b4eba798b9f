"""`sitrobot study SPEC --participant ID`: one participant through a study's conditions at the console.

A study spec is a TOML file (tasks/studies/*.toml)::

    description = "what the study asks"
    [study]
    name = "operator-console"        # recorded in every participant's manifest
    operator = "web"                 # web (the person decides) | web-drive (decides and drives)
    trials_each = 2                  # trials per condition, per participant
    order = "latin_square"           # latin_square | fixed | random (sitrobot.console.order)
    seed = 2008                      # the scenes: trial k of every condition, for every participant
    out = "results/study"            # one folder per participant below it
    victims = [1, 6]                 # optional: as TrialConfig (victims, hazards, perception,
    time_limit_s = 120               #   time_limit_s), for every condition
    operator_timeout_s = 60          # optional: seconds the console waits for each answer
    speed = 1.0                      # optional: simulated seconds per wall second
    [[condition]]
    name = "independent-situation"   # a folder-safe name
    condition = "independent"        # and any TrialConfig field but the operator
    strategy = "situation"

The participant meets the conditions in blocks (all trials of one condition, then the next) in the order
the scheme gives their index (`--index`, or the number in their ID: P07 is 7). Results go to
``OUT/ID/results.jsonl`` one line per finished trial, with a manifest of the participant's order; running
the same command again resumes after the last finished trial (whether the browser or the process died).
The page shows a welcome before the first trial and a page between trials.
"""

from __future__ import annotations

import json
import re
import tomllib
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from sitrobot.console.order import SCHEMES, condition_order
from sitrobot.errors import UsageError
from sitrobot.experiments.runner import Trial, pending, run_trials
from sitrobot.experiments.trials import check_seed, check_time_limit
from sitrobot.tasks.cleanup_rescue.trial_config import TrialConfig

STUDY_KEYS = {"name", "operator", "trials_each", "order", "seed", "out", "victims", "hazards", "perception",
              "time_limit_s", "operator_timeout_s", "speed"}
SHARED_CONFIG = ("victims", "hazards", "perception", "time_limit_s")  # [study] keys every condition gets
CONDITION_KEYS = {"name", "condition", "strategy", *SHARED_CONFIG}
OPERATORS = ("web", "web-drive")
_NAME = re.compile(r"[A-Za-z0-9][A-Za-z0-9_.-]{0,63}")


@dataclass(frozen=True)
class StudySpec:
    """A parsed study spec (see the module docstring); `conditions` in the spec's order."""

    name: str
    operator: str
    trials_each: int
    order: str
    seed: int
    out: Path
    conditions: dict[str, TrialConfig]
    operator_timeout_s: float | None
    speed: float | None
    source: Path


def check_participant(participant: Any) -> str:
    """The participant's ID if it can name their results folder; UsageError otherwise."""
    return _folder_name(participant, "--participant")


def _folder_name(value: Any, what: str) -> str:
    if not isinstance(value, str) or not _NAME.fullmatch(value):
        raise UsageError(f"{what} must be 1-64 letters, digits, '.', '_' or '-' (a folder name), "
                         f"got {value!r}")
    return value


def load_study(path: str | Path) -> StudySpec:
    """The study spec at `path`; UsageError naming the file and what is wrong with it."""
    path = Path(path)
    if not path.is_file():
        raise UsageError(f"study spec not found: {path}")
    try:
        data = tomllib.loads(path.read_text())
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as error:
        raise UsageError(f"{path}: not valid TOML: {error}") from None
    unknown = set(data) - {"description", "study", "condition"}
    if unknown:
        raise UsageError(f"{path}: unknown top-level key(s) {sorted(unknown)}; known: description, study, "
                         "condition")
    study = data.get("study")
    if not isinstance(study, dict):
        raise UsageError(f"{path}: needs a [study] table")
    unknown = set(study) - STUDY_KEYS
    if unknown:
        raise UsageError(f"{path}: [study]: unknown key(s) {sorted(unknown)}; "
                         f"known: {', '.join(sorted(STUDY_KEYS))}")
    where = f"{path}: [study]"
    operator = study.get("operator", "web")
    if operator not in OPERATORS:
        raise UsageError(f"{where}: operator must be one of {', '.join(OPERATORS)}, got {operator!r}")
    trials_each = study.get("trials_each", 1)
    if isinstance(trials_each, bool) or not isinstance(trials_each, int) or not 1 <= trials_each <= 1000:
        raise UsageError(f"{where}: trials_each must be a whole number in 1..1000, got {trials_each!r}")
    order = study.get("order", "latin_square")
    if order not in SCHEMES:
        raise UsageError(f"{where}: unknown order {order!r}; known: {', '.join(SCHEMES)}")
    seed = check_seed(study.get("seed", 0), f"{where}: seed")
    out = study.get("out", "results/study")
    if not isinstance(out, str) or not out:
        raise UsageError(f"{where}: out must be a folder path, got {out!r}")
    timeout = study.get("operator_timeout_s")
    if timeout is not None:
        check_time_limit(timeout, f"{where}: operator_timeout_s")
    speed = study.get("speed")
    if speed is not None and (isinstance(speed, bool) or not isinstance(speed, int | float)
                              or not 0 <= speed < float("inf")):
        raise UsageError(f"{where}: speed must be a number >= 0, got {speed!r}")
    shared = {key: study[key] for key in SHARED_CONFIG if key in study}
    entries = data.get("condition")
    if not isinstance(entries, list) or not entries:
        raise UsageError(f"{path}: needs at least one [[condition]]")
    conditions: dict[str, TrialConfig] = {}
    for number, entry in enumerate(entries, start=1):
        where = f"{path}: condition {number}"
        unknown = set(entry) - CONDITION_KEYS
        if unknown:
            raise UsageError(f"{where}: unknown key(s) {sorted(unknown)}; "
                             f"known: {', '.join(sorted(CONDITION_KEYS))}")
        name = _folder_name(entry.get("name"), f"{where}: name")
        if name in conditions:
            raise UsageError(f"{where}: the name {name!r} is used twice")
        settings = {**shared, **{k: v for k, v in entry.items() if k != "name"}, "operator": operator}
        for key in ("victims", "hazards"):
            if isinstance(settings.get(key), list):
                settings[key] = tuple(settings[key])
        try:
            conditions[name] = TrialConfig(**settings)
        except (UsageError, TypeError) as error:
            raise UsageError(f"{where} ({name}): {error}") from None
    return StudySpec(study.get("name", path.stem), operator, trials_each, order, seed, Path(out), conditions,
                     None if timeout is None else float(timeout), None if speed is None else float(speed),
                     path)


def participant_index(participant: str, index: int | None) -> int:
    """The participant's index (1, 2, ...): `index`, else the number in their ID (P07 -> 7)."""
    if index is not None:
        if isinstance(index, bool) or not isinstance(index, int) or index < 1:
            raise UsageError(f"--index must be a whole number >= 1, got {index!r}")
        return index
    numbers = re.findall(r"\d+", participant)
    if len(numbers) != 1 or int(numbers[0]) < 1:
        raise UsageError(f"cannot tell participant {participant!r}'s index for the counterbalancing: give "
                         "--index N (1, 2, ...) or an ID with one number in it, like P07")
    return int(numbers[0])


def participant_plan(spec: StudySpec, index: int) -> tuple[list[str], list[Trial]]:
    """(the conditions in this participant's order, their trials in the order they are run).

    Trial k of every condition gets the seed `SeedSequence(spec.seed).spawn(trials_each)[k]` (as the
    experiment runner seeds): every participant meets the same scenes, in the order of their block."""
    names = list(spec.conditions)
    order = [names[i] for i in condition_order(spec.order, len(names), index, spec.seed)]
    children = np.random.SeedSequence(spec.seed).spawn(spec.trials_each)
    trials = [
        Trial(name, k, spec.conditions[name],
              np.random.SeedSequence(children[k].entropy, spawn_key=children[k].spawn_key))
        for name in order for k in range(spec.trials_each)
    ]
    return order, trials


def participant_manifest(spec: StudySpec, participant: str, index: int, order: list[str]) -> dict[str, Any]:
    return {"study": spec.name, "participant": participant, "index": index, "order_scheme": spec.order,
            "order": order, "seed": spec.seed, "trials_each": spec.trials_each, "operator": spec.operator,
            "conditions": {name: config.to_dict() for name, config in spec.conditions.items()}}


def run_study(spec: StudySpec, participant: str, index: int, console: Any, out: Path | None = None,
              progress: bool = True) -> dict[str, Any]:
    """Run (or resume) the participant's trials at `console` (None: only when none is left to run);
    write summary.json; return the summary."""
    from sitrobot.console.session import ConsoleTrial
    from sitrobot.experiments.cleanup import summarise

    participant = check_participant(participant)
    folder = (out if out is not None else spec.out) / participant
    order, trials = participant_plan(spec, index)
    todo = pending(trials, folder)
    trial_fn: Any = None
    if todo:
        if console is None:
            raise UsageError("the participant's trials need the console")
        first = len(trials) - len(todo) + 1
        intro = f"Welcome{' back' if first > 1 else ''}, participant {participant}"
        trial_fn = ConsoleTrial(console, total=len(trials), first=first, intro=intro,
                                label=lambda config, seed: "")
    manifest = participant_manifest(spec, participant, index, order)
    records = run_trials(trial_fn, trials, folder, manifest=manifest, jobs=1, progress=progress,
                         description=f"participant {participant}")
    summary = {"study": spec.name, "participant": participant, "index": index, "order": order,
               "trials": len(trials), "completed": sum(1 for r in records if r.get("status") == "ok"),
               "conditions": summarise(records, {name: spec.conditions[name] for name in order})}
    (folder / "summary.json").write_text(json.dumps(summary, indent=2) + "\n")
    files = ("results.jsonl", "manifest.json", "summary.json")
    summary["files"] = {name: str(folder / name) for name in files}
    return summary


def format_summary(summary: dict[str, Any]) -> str:
    lines = [f"study {summary['study']}, participant {summary['participant']} (index {summary['index']}): "
             f"{summary['completed']} of {summary['trials']} trials; order {', '.join(summary['order'])}",
             f"{'condition':<28}{'trials':>7}{'operator cleanup/rescue':>26}{'net oper.':>10}{'net':>8}"]
    for name, row in summary["conditions"].items():
        actions = row["operator_actions"]
        lines.append(f"{name:<28}{row['completed']:>7}{actions['cleanup']:>18}/{actions['rescue']:<7}"
                     f"{row['net_outcome_operator']:>10.0f}{row['net_outcome']:>8.0f}")
    lines += [f"wrote {path}" for path in summary.get("files", {}).values()]
    return "\n".join(lines)
