"""Beyond the paper: repeated physical interaction with operators of different types.

The paper assumes the partner "consistently selects the max_own transformation" and leaves "the
exploration of different partner types" to future work. This experiment crosses the autonomous robot's
strategy (max_own, the paper's situation analysis, and partner_model, which learns the operator's type)
with the operator's type (transformations, random, a switch of type) and the condition (independent,
dependent). Every trial is a repeated interaction of up to ``rounds`` rounds in physics
(`sitrobot.tasks.cleanup_rescue.trial.run_trial`), run, seeded, streamed and resumed by
`sitrobot.experiments.runner` as Figure 8's trials are; `partners_stats` sums and tests them and
`partners_plot` draws partners.png and partners_identification.png.

Strategy partner_model:carry (and partner_model too, with ``carry_belief``) remembers an operator from
one trial to the next: trial k of a cell starts from the posterior that trial k - 1 of the same cell
ended with. The trials then run in waves of one index (trial k of every cell in parallel, after every
trial k - 1 is done), so the results are the same with any number of jobs, and a resumed run reads the
beliefs to carry from results.jsonl. partner_model:told is the ceiling: told the operator's true type.

The headline in Figure 8's shape (single interactions, a max_own operator, seed 2008):

    sitrobot experiment partners --conditions dependent --operators max_own --trials 30 --rounds 1
        --strategies situation partner_model partner_model:carry partner_model:told
"""

from __future__ import annotations

import json
from dataclasses import replace
from pathlib import Path
from typing import Any

from sitrobot.errors import UsageError
from sitrobot.experiments.partners_plot import plot_identification, plot_partners
from sitrobot.experiments.partners_stats import mean_text, paired_text, summarise
from sitrobot.experiments.runner import KEY, plan, run_trials
from sitrobot.experiments.trials import Trial
from sitrobot.files import saved, write_text
from sitrobot.interaction.record import trial_rounds
from sitrobot.interaction.strategies import CARRY, PARTNER_MODELS
from sitrobot.tasks.cleanup_rescue.trial_config import CONDITIONS, TrialConfig, check_rounds

STRATEGIES = ("max_own", "situation", "partner_model")
OPERATORS = ("max_own", "max_joint", "max_other", "min_risk", "random", "switch:max_own,max_other,4")
DEFAULT_SEED = 2008
DEFAULT_TRIALS = 30
DEFAULT_ROUNDS = 6
FILES = ("results.jsonl", "summary.json", "partners.png", "partners_identification.png")


def cell_name(condition: str, strategy: str, operator: str) -> str:
    return f"{condition}-{strategy}-{operator}"


def partners_cells(strategies=STRATEGIES, operators=OPERATORS, conditions=CONDITIONS,
                   rounds: int = DEFAULT_ROUNDS, **config: Any) -> dict[str, TrialConfig]:
    """condition x strategy x operator; ``config`` (victims, hazards, perception, time_limit_s) applies
    to all. Every name is checked (TrialConfig refuses unknown ones) before any trial runs."""
    for key in ("condition", "strategy", "operator", "rounds"):
        if key in config:
            raise UsageError(f"{key} is set by the partners experiment's own options")
    for what, names in (("strategies", strategies), ("operators", operators), ("conditions", conditions)):
        if not names or len(set(names)) != len(names):
            raise UsageError(f"the partners experiment needs distinct {what}, got {list(names)!r}")
    from sitrobot.interaction.operators import is_interactive

    for operator in operators:
        if is_interactive(operator):
            raise UsageError(f"operator {operator!r} needs a person at the terminal; an experiment "
                             "runs its trials unattended")
    check_rounds(rounds, "rounds")
    return {
        cell_name(c, s, o): TrialConfig(condition=c, strategy=s, operator=o, rounds=rounds, **config)
        for c in conditions for o in operators for s in strategies
    }


def timed_trial(config: TrialConfig, seed) -> dict[str, Any]:
    """`run_trial` with the CPU time the trial took in its worker [s] (``cpu_time_s``), so the cost of a
    trial-round is known however many jobs share the machine."""
    import time

    from sitrobot.tasks.cleanup_rescue.trial import run_trial

    start = time.process_time()
    result = run_trial(config, seed)
    result["cpu_time_s"] = time.process_time() - start
    return result


def final_belief(record: dict[str, Any]) -> dict[str, float] | None:
    """The posterior over operator types that a partner_model trial's record ended with (None: the trial
    failed or holds no belief)."""
    if record.get("status") != "ok":
        return None
    beliefs = [r["belief"]["posterior"] for r in trial_rounds(record) if r.get("belief")]
    return beliefs[-1] if beliefs else None


def carries(config: TrialConfig, carry_belief: bool = False) -> bool:
    """Whether a cell of `config` carries partner_model's belief from trial to trial."""
    return config.strategy == CARRY or (carry_belief and config.strategy == "partner_model")


def _carrying_belief(trials: list[Trial], out: Path, carry_belief: bool, **run: Any) -> list[dict[str, Any]]:
    """Run `trials` in waves of one index, each trial of a carrying cell starting from the belief its
    cell's previous trial ended with (a failed trial passes on the belief it was given)."""
    records: list[dict[str, Any]] = []
    carried: dict[str, dict[str, float] | None] = {}
    for k in sorted({t.index for t in trials}):
        wave = [t if not carries(t.config, carry_belief) or carried.get(t.condition) is None
                else replace(t, config=replace(t.config, partner_prior=carried[t.condition]))
                for t in trials if t.index == k]
        done = run_trials(timed_trial, wave, out, description=f"partner trials, index {k + 1}", **run)
        for record in done:
            carried[record[KEY]] = final_belief(record) or carried.get(record[KEY])
        records += done
    return records


def run_experiment(out: Path, *, trials: int = DEFAULT_TRIALS, rounds: int = DEFAULT_ROUNDS,
                   seed: int = DEFAULT_SEED, jobs: int = 1, scheduler: str | None = None,
                   progress: bool | None = None, strategies=STRATEGIES, operators=OPERATORS,
                   conditions=CONDITIONS, carry_belief: bool = False, **config: Any) -> dict[str, Any]:
    """Run (or resume) the experiment into ``out``; write summary.json and the figures; return the summary.
    carry_belief: partner_model carries its posterior over the operator's type from trial to trial of a
    cell (see the module)."""
    if not isinstance(carry_belief, bool):
        raise UsageError(f"carry_belief must be true or false, got {carry_belief!r}")
    cells = partners_cells(strategies, operators, conditions, rounds, **config)
    manifest = {"experiment": "partners", "seed": seed,
                "conditions": {name: cfg.to_dict() for name, cfg in cells.items()}}
    if carry_belief:  # a folder of independent trials cannot be resumed with carried beliefs, nor back
        manifest["carry_belief"] = True
    run: dict[str, Any] = dict(manifest=manifest, jobs=jobs, scheduler=scheduler, progress=progress)
    if any(carries(config, carry_belief) for config in cells.values()):
        records = _carrying_belief(plan(cells, trials, seed), out, carry_belief, **run)
    else:
        records = run_trials(timed_trial, plan(cells, trials, seed), out, description="partner trials", **run)
    summary = {"seed": seed, "trials_per_cell": trials, "rounds": rounds, "carry_belief": carry_belief,
               "strategies": list(strategies), "operators": list(operators), "conditions": list(conditions),
               **summarise(records, cells, rounds)}
    note = (f"all {len(records)} trials are kept in {out / 'results.jsonl'}; "
            "run again to write the summary and figures")
    write_text(out / "summary.json", json.dumps(summary, indent=2) + "\n", note)
    with saved(out / "partners.png", note) as path:
        plot_partners(summary, path)
    with saved(out / "partners_identification.png", note) as path:
        plot_identification(summary, path)
    summary["files"] = {name: str(out / name) for name in FILES}
    return summary


def _cell(summary: dict[str, Any], condition: str, strategy: str, operator: str) -> dict[str, Any]:
    return summary["cells"][cell_name(condition, strategy, operator)]


def format_summary(summary: dict[str, Any]) -> str:
    """Tables for people: per cell the means with 95% half-widths, then the paired comparisons."""
    lines = [f"partners: {summary['trials_per_cell']} trials per cell, up to {summary['rounds']} rounds; "
             "means per trial ± 95% half-width"]
    header = f"{'condition':<12}{'operator':<28}{'strategy':<21}{'victims':>10}{'hazards':>10}" \
             f"{'net robot':>11}{'net oper.':>11}{'net':>11}{'coord.':>8}{'failed':>7}"
    lines.append(header)
    for condition in summary["conditions"]:
        for operator in summary["operators"]:
            for strategy in summary["strategies"]:
                row = _cell(summary, condition, strategy, operator)
                coordination = "-" if row["coordination"] is None else f"{row['coordination']:.2f}"
                lines.append(
                    f"{condition:<12}{operator:<28}{strategy:<21}{mean_text(row['victims']):>10}"
                    f"{mean_text(row['hazards']):>10}{mean_text(row['net_robot']):>11}{mean_text(row['net_operator']):>11}"
                    f"{mean_text(row['net']):>11}{coordination:>8}{row['failed_trials']:>7}"
                )
    if summary["paired"]:
        lines.append("minus situation, paired by trial: mean ± 95% (paired t p, Wilcoxon p)")
        for key, comparison in summary["paired"].items():
            label = f"{comparison['strategy']} {key.removesuffix('-' + comparison['strategy'])}"
            lines.append(f"  {label:<52}{comparison['pairs']:>3} pairs: " + paired_text(comparison))
    for condition in summary["conditions"]:
        for operator in summary["operators"]:
            for strategy in (s for s in summary["strategies"] if s in PARTNER_MODELS):
                cell = summary["cells"].get(cell_name(condition, strategy, operator), {})
                ident = cell.get("identification")
                if not ident:
                    continue
                known = ident["rounds_to_know"]
                p = ", ".join("-" if v is None else f"{v:.2f}" for v in ident["p_actual_action"])
                median, share = ident.get("predicted_from_median"), ident.get("predicted_from_share")
                predicts = "never" if median is None else f"round {median:g} (median; {share:.0%} of trials)"
                lines.append(f"  {condition} {operator} {strategy}: predicted from {predicts}, known from "
                             f"round {known or 'never'}; P(actual action) by round {p}; followed its "
                             f"prediction in {ident['followed']:.0%} of the rounds")
    for name, cell in summary["cells"].items():
        curve = cell.get("learning_curve")
        if curve and summary["trials_per_cell"] > 1:
            counts = [str(int(v)) if v is not None else "." for v in curve["victims"]]
            victims = ("" if all(len(c) == 1 for c in counts) else " ").join(counts)
            text = f"  {name}: victims by trial {victims}"
            strategy = name.split("-")[1]  # condition-strategy-operator; neither of the first two has "-"
            carried = strategy == CARRY or (summary.get("carry_belief") and strategy == "partner_model")
            if carried and any(f is not None for f in curve["followed_first_round"]):
                text += (f"; first round's prediction right from trial {curve['predicted_from_trial'] or '-'}"
                         f" on, followed from trial {curve['followed_from_trial'] or '-'} on")
            lines.append(text)
    cost = summary.get("cost", {})
    if cost.get("cpu_s_per_trial_round") is not None:
        lines.append(f"{cost['trial_rounds']} trial-rounds, {cost['cpu_time_s']:.0f} s of CPU: "
                     f"{cost['cpu_s_per_trial_round']:.1f} s per trial-round")
    for name in summary.get("files", {}).values():
        lines.append(f"wrote {name}")
    return "\n".join(lines)


JOB_PARAMS = {"trials", "rounds", "seed", "strategies", "operators", "conditions", "victims", "hazards",
              "perception", "time_limit_s", "scheduler", "carry_belief"}


def check_job(params: dict[str, Any]) -> dict[str, Any]:
    """The spec job's parameters, checked (UsageError naming a bad one): the run_experiment keywords."""
    from sitrobot.experiments.runner import check_scheduler
    from sitrobot.experiments.trials import check_seed, check_trial_count
    from sitrobot.specs import check_params

    check_params("partners", params, JOB_PARAMS)
    config = dict(params)
    checked: dict[str, Any] = {
        "trials": check_trial_count(config.pop("trials", DEFAULT_TRIALS), "trials"),
        "rounds": check_rounds(config.pop("rounds", DEFAULT_ROUNDS), "rounds"),
        "seed": check_seed(config.pop("seed", DEFAULT_SEED), "seed"),
        "scheduler": check_scheduler(config.pop("scheduler", None)),
        "carry_belief": config.pop("carry_belief", False),
    }
    if not isinstance(checked["carry_belief"], bool):
        raise UsageError(f"carry_belief must be true or false, got {checked['carry_belief']!r}")
    from sitrobot.experiments.trials import name_lists

    names = name_lists(config, ("strategies", "operators", "conditions"))
    rest = {k: v for k, v in config.items() if k not in names}
    partners_cells(**names, rounds=checked["rounds"], **rest)  # every name and value, as TrialConfig checks
    return {**checked, **config}


def run_job(params: dict[str, Any], out: Path, options: Any) -> dict[str, Any]:
    """The spec job kind "partners" (tasks/partners.toml)."""
    keywords = check_job(params)
    if options.quick:  # a smoke test: one trial of two rounds per cell, the first two operator types
        keywords["trials"], keywords["rounds"] = 1, min(keywords["rounds"], 2)
        keywords["operators"] = tuple(keywords.get("operators", OPERATORS))[:2]
    summary = run_experiment(out, jobs=options.jobs, progress=options.progress, **keywords)
    return {**summary, "text": format_summary(summary)}
