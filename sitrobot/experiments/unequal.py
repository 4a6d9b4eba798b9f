"""Beyond the paper: unequal robots in physics (issue 30, docs/symmetry.md "Unequal robots in physics").

The platform layout (`TrialConfig.layout = "platform"`): heavy victims and hazards lie on the floor (two
robots carry one together), light ones stand on a raised shelf; the operator's robot is the long-armed
variant (`long_arm`), the only one whose arm takes a handle up there, so only it can deliver anything
alone. Each robot's matrix is built from what each can take (`sitrobot.situation.unequal`), so the
balance of control (delta, eq. 4) comes from the world: who reaches what, and what is where.

Two parts, run by the runner (seeded, parallel or on Dask, streamed into results.jsonl, resumable):

* the experiment: the robot's strategy (max_own, the paper's f, f_delta, partner_model) x the
  operator's type (max_own and another), ``trials`` single interactions each, trial k of every cell on
  the same scene (paired). f_delta is `sitrobot experiment symmetry`'s, fitted against a max_own partner
  from its default table (seed 2008), the paper's assumption about the partner. partner_model carries
  its belief about the operator from trial to trial of its cell (strategy partner_model:carry; the
  trials then run in waves of one index, `sitrobot.experiments.partners`);
* learning trials (``learn_trials``): both robots scripted through permuted blocks of the four action
  pairs (`experiment learn`'s design) and made to try what they go for (``reach_check`` off), so that a
  `CapabilityPosterior` learns from what arrived which doer delivers which class and weight;
  `unequal_design` compares its matrices with the built ones (area and sign of delta).

`unequal_stats` sums and tests; `unequal_plot` draws unequal.png.
"""

from __future__ import annotations

import functools
import json
from dataclasses import replace
from pathlib import Path
from typing import Any

from sitrobot.errors import UsageError
from sitrobot.experiments.partners import _carrying_belief
from sitrobot.experiments.runner import KEY, check_scheduler, plan
from sitrobot.files import saved, write_text
from sitrobot.interaction.strategies import CARRY, MAPPING_STRATEGY
from sitrobot.tasks.cleanup_rescue.trial_config import TrialConfig

STRATEGIES = ("max_own", "situation", MAPPING_STRATEGY, CARRY)
OPERATORS = ("max_own", "max_joint")
ROBOTS = ("wheeled_manipulator", "long_arm")  # (autonomous robot, operator's robot)
CONDITION = "dependent"  # heavy props on the floor: the platform layout's condition
DEFAULT_TRIALS = 30
DEFAULT_LEARN_TRIALS = 40
DEFAULT_SEED = 2008
DEFAULT_LEARN_SEED = 2026
LEARN = "learn"  # the learning trials' condition name
FILES = ("results.jsonl", "summary.json", "unequal.png")


@functools.cache
def fitted_f_delta(seed: int = 2008) -> Any:
    """f_delta against a max_own partner, from `sitrobot experiment symmetry`'s default table (a
    `DeltaMapping`; its held-out test is not run here)."""
    from sitrobot.experiments.symmetry import symmetry

    return symmetry(trials=2, matrices=1, seed=seed)[1]["max_own"]


def cell_name(operator: str, strategy: str) -> str:
    return f"{operator}-{strategy}"


def unequal_cells(strategies=STRATEGIES, operators=OPERATORS, robots=ROBOTS, f_delta: Any = None,
                  **config: Any) -> dict[str, TrialConfig]:
    """operator x strategy on the platform layout; ``config`` (perception, time_limit_s...) for all."""
    for key in ("condition", "strategy", "operator", "layout", "robots", "mapping", "rounds"):
        if key in config:
            raise UsageError(f"{key} is set by the unequal experiment's own options")
    for what, names in (("strategies", strategies), ("operators", operators)):
        if not names or len(set(names)) != len(names):
            raise UsageError(f"the unequal experiment needs distinct {what}, got {list(names)!r}")
    from sitrobot.interaction.operators import is_interactive

    for operator in operators:
        if is_interactive(operator):
            raise UsageError(f"operator {operator!r} needs a person; an experiment runs unattended")
    mapping = None
    if MAPPING_STRATEGY in strategies:
        mapping = (f_delta if f_delta is not None else fitted_f_delta()).to_dict()
    return {cell_name(o, s): TrialConfig(condition=CONDITION, layout="platform", robots=tuple(robots),
                                         strategy=s, operator=o,
                                         mapping=mapping if s == MAPPING_STRATEGY else None, **config)
            for o in operators for s in strategies}


LONE = ("pick_light", "pick_light")  # both robots sent alone for light props (sitrobot.behaviours.registry)


def learning_trials(n: int, seed: int, robots=ROBOTS, **config: Any) -> tuple[list, dict[str, Any]]:
    """The learning trials and their manifest entry: the four action pairs in permuted blocks
    (`experiment learn`'s design), reach check off; blocks 0, 2, ... under the paper's rule (a joint carry
    of a heavy prop when both chose one action, else each the nearest of its class, mostly heavy on the
    floor), blocks 1, 3, ... with each robot sent for the nearest light prop of its class (on the shelf),
    so that both robots try both weights."""
    from sitrobot.experiments.learn import exploration_pairs

    base = TrialConfig(condition=CONDITION, layout="platform", robots=tuple(robots), reach_check=False,
                       **config)
    if n == 0:
        return [], {}
    pairs = exploration_pairs(seed, CONDITION, n)
    trials = [replace(t, config=replace(base, strategy=pairs[t.index][0], operator=pairs[t.index][1],
                                        behaviours=LONE if (t.index // 4) % 2 else base.behaviours))
              for t in plan({LEARN: base}, n, seed)]
    return trials, {**base.to_dict(), "strategy": "scripted", "operator": "scripted", "seed": seed,
                    "design": "pairs in permuted blocks of 4; odd blocks: behaviours pick_light"}


def run_experiment(out: Path, *, trials: int = DEFAULT_TRIALS, learn_trials: int = DEFAULT_LEARN_TRIALS,
                   seed: int = DEFAULT_SEED, learn_seed: int = DEFAULT_LEARN_SEED, jobs: int = 1,
                   scheduler: str | None = None, progress: bool | None = None, strategies=STRATEGIES,
                   operators=OPERATORS, robots=ROBOTS, **config: Any) -> dict[str, Any]:
    """Run (or resume) both parts into ``out``; write summary.json and unequal.png; return the summary."""
    from sitrobot.experiments.trials import check_trial_count
    from sitrobot.experiments.unequal_design import design, learned_agreement
    from sitrobot.experiments.unequal_plot import plot_unequal
    from sitrobot.experiments.unequal_stats import summarise

    check_trial_count(trials, "trials")
    if isinstance(learn_trials, bool) or not isinstance(learn_trials, int) or not 0 <= learn_trials <= 1000:
        raise UsageError(f"learn_trials must be a whole number within 0..1000, got {learn_trials!r}")
    cells = unequal_cells(strategies, operators, robots, **config)
    learning, learn_manifest = learning_trials(learn_trials, learn_seed, robots, **config)
    conditions: dict[str, Any] = {name: cfg.to_dict() for name, cfg in cells.items()}
    if learning:
        conditions[LEARN] = learn_manifest
    manifest = {"experiment": "unequal", "seed": seed, "conditions": conditions}
    run: dict[str, Any] = dict(manifest=manifest, jobs=jobs, scheduler=scheduler, progress=progress)
    records = _carrying_belief(plan(cells, trials, seed) + learning, out, False, **run)
    learned = [r for r in records if r[KEY] == LEARN]
    played = [r for r in records if r[KEY] != LEARN]
    summary: dict[str, Any] = {
        "seed": seed, "trials_per_cell": trials, "strategies": list(strategies), "operators": list(operators),
        "robots": {"robot": robots[0], "operator": robots[1]},
        **summarise(played, cells),
        "design": design(cells, trials, seed, played),
        "learning": learned_agreement(learned, robots, learn_trials, learn_seed),
    }
    note = (f"all {len(records)} trials are kept in {out / 'results.jsonl'}; "
            "run again to write the summary and figure")
    write_text(out / "summary.json", json.dumps(summary, indent=1) + "\n", note)
    with saved(out / "unequal.png", note) as path:
        plot_unequal(summary, path)
    summary["files"] = {name: str(out / name) for name in FILES}
    return summary


JOB_PARAMS = {"trials", "learn_trials", "seed", "learn_seed", "strategies", "operators", "robots",
              "perception", "time_limit_s", "scheduler"}


def check_job(params: dict[str, Any]) -> dict[str, Any]:
    """The spec job's parameters, checked (UsageError naming a bad one): the run_experiment keywords."""
    from sitrobot.experiments.trials import check_trial_count
    from sitrobot.specs import check_params
    from sitrobot.tasks.cleanup_rescue.trial_config import check_seed

    check_params("unequal", params, JOB_PARAMS)
    config = dict(params)
    checked: dict[str, Any] = {
        "trials": check_trial_count(config.pop("trials", DEFAULT_TRIALS), "trials"),
        "learn_trials": config.pop("learn_trials", DEFAULT_LEARN_TRIALS),
        "seed": check_seed(config.pop("seed", DEFAULT_SEED), "seed"),
        "learn_seed": check_seed(config.pop("learn_seed", DEFAULT_LEARN_SEED), "learn_seed"),
        "scheduler": config.pop("scheduler", None),
    }
    learn = checked["learn_trials"]
    if isinstance(learn, bool) or not isinstance(learn, int) or not 0 <= learn <= 1000:
        raise UsageError(f"learn_trials must be a whole number within 0..1000, got {learn!r}")
    check_scheduler(checked["scheduler"])
    from sitrobot.experiments.trials import name_lists

    names = name_lists(config, ("strategies", "operators", "robots"))
    rest = {k: v for k, v in config.items() if k not in names}
    unequal_cells(**names, f_delta=_placeholder_mapping(), **rest)  # every name, as TrialConfig checks
    return {**checked, **config}


def _placeholder_mapping() -> Any:
    """A DeltaMapping to check a job's names with before the real f_delta is fitted (it only stands in)."""
    from sitrobot.situation import DeltaMapping

    return DeltaMapping()


def run_job(params: dict[str, Any], out: Path, options: Any) -> dict[str, Any]:
    """The spec job kind "unequal" (tasks/unequal.toml)."""
    from sitrobot.experiments.unequal_stats import format_summary

    keywords = check_job(params)
    if options.quick:  # a smoke test: one trial per cell, four learning trials
        keywords["trials"], keywords["learn_trials"] = 1, min(keywords["learn_trials"], 4)
    summary = run_experiment(out, jobs=options.jobs, progress=options.progress, **keywords)
    return {**summary, "text": format_summary(summary)}


__all__ = ["OPERATORS", "ROBOTS", "STRATEGIES", "cell_name", "fitted_f_delta", "learning_trials",
           "run_experiment", "unequal_cells"]
