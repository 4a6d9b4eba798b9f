"""The paper's Figure 8: the cleanup-and-rescue experiment of section 4.1, as physical trials.

Four conditions (independent and dependent situations, each with situation analysis and with the max_own
control strategy for the autonomous robot), the teleoperated robot's operator max_own as in the paper (or a
person at the operator's console, sitrobot.console), ``trials`` interactions per condition. Each trial is
one physical interaction (`sitrobot.tasks.cleanup_rescue.trial.run_trial`); the runner
(`sitrobot.experiments.runner`) seeds, parallelises, streams and resumes them. This module defines the
conditions, sums the results per condition (summary.json) and draws figure8.png.
"""

from __future__ import annotations

import json
from collections.abc import Callable, Iterable
from pathlib import Path
from typing import Any

from sitrobot.errors import UsageError
from sitrobot.experiments.runner import KEY, SCHEDULER_TIMEOUT_S, plan, run_trials
from sitrobot.files import saved, write_text
from sitrobot.tasks.cleanup_rescue.domain import ACTIONS
from sitrobot.tasks.cleanup_rescue.trial_config import TrialConfig

# (situation, strategy) in the order of the paper's Figure 8: independent first, test before control
FIGURE8_CONDITIONS = (
    ("independent", "situation"),
    ("independent", "max_own"),
    ("dependent", "situation"),
    ("dependent", "max_own"),
)
DEFAULT_SEED = 2008
DEFAULT_TRIALS = 30


def condition_name(condition: str, strategy: str) -> str:
    return f"{condition}-{strategy}"


def figure8_conditions(operator: str = "max_own", **config: Any) -> dict[str, TrialConfig]:
    """The four conditions; ``config`` (victims, hazards, perception, time_limit_s...) applies to all.
    operator: the teleoperated robot's operator (the paper's max_own; "web" / "web-drive": a person)."""
    for key in ("condition", "strategy"):
        if key in config:
            raise UsageError(f"{key} is fixed by the Figure 8 experiment's conditions")
    return {
        condition_name(c, s): TrialConfig(condition=c, strategy=s, operator=operator, **config)
        for c, s in FIGURE8_CONDITIONS
    }


def run_experiment(
    out: Path,
    *,
    trials: int = DEFAULT_TRIALS,
    seed: int = DEFAULT_SEED,
    jobs: int = 1,
    scheduler: str | None = None,
    scheduler_timeout_s: float = SCHEDULER_TIMEOUT_S,
    progress: bool | None = None,
    videos: int = 0,
    video_settings: dict[str, Any] | None = None,
    console: Any = None,
    **config: Any,
) -> dict[str, Any]:
    """Run (or resume) the experiment into ``out``; write summary.json and figure8.png; return the summary.

    scheduler, scheduler_timeout_s, progress: see `sitrobot.experiments.runner.run_trials`.
    videos: record the first ``videos`` trials of each condition as
    ``out/{condition}-{strategy}-trial-{k}.mp4`` (sitrobot.render.trial_videos), with VideoRecorder
    keywords ``video_settings``. A video that could not be written leaves its trial's record with a
    "video_error"; those of the trials run now are listed in the summary's "video_errors".
    console: the started `sitrobot.console.session.Console` when ``operator`` is "web" or "web-drive"
        (one person: the trials run one at a time in this process).
    """
    from sitrobot.tasks.cleanup_rescue.trial import run_trial

    conditions = figure8_conditions(**config)
    trials_planned = plan(conditions, trials, seed)
    trial_fn: Callable[..., dict[str, Any]] = run_trial
    if console is not None:
        from sitrobot.console.session import ConsoleTrial
        from sitrobot.experiments.runner import pending

        if jobs != 1 or scheduler is not None:
            raise UsageError("a person runs the trials one at a time: the console needs --jobs 1 and no "
                             "--scheduler")
        left = len(pending(trials_planned, out))
        trial_fn = ConsoleTrial(console, total=len(trials_planned), first=len(trials_planned) - left + 1)
    running_now: set[tuple[str, int]] = set()
    if videos:
        from sitrobot.experiments.runner import pending
        from sitrobot.render.trial_videos import RecordingTrial

        trial_fn = RecordingTrial(trial_fn, str(out), videos, dict(video_settings or {}))
        running_now = {trial.key for trial in pending(trials_planned, out)}

    manifest = {
        "experiment": "cleanup",
        "seed": seed,
        "conditions": {name: cfg.to_dict() for name, cfg in conditions.items()},
    }
    if config.get("situation") == "learned":
        # every trial decides from the same posterior file; a run resumes only with the same one (its
        # trials must not depend on when they ran, nor on --jobs, so nothing is learned during a run)
        from sitrobot.tasks.cleanup_rescue.learned_choice import file_sha256, load_posterior

        load_posterior(config["posterior"])  # a bad file: one line now, not an error in every trial
        manifest["posterior_sha256"] = file_sha256(config["posterior"])
    records = run_trials(
        trial_fn, trials_planned, out, manifest=manifest, jobs=jobs,
        scheduler=scheduler, scheduler_timeout_s=scheduler_timeout_s, progress=progress,
        description="cleanup trials",
    )
    summary: dict[str, Any] = {"seed": seed, "trials_per_condition": trials,
                               "conditions": summarise(records, conditions)}
    note = (f"all {len(records)} trials are kept in {out / 'results.jsonl'}; "
            "run again to write the summary and figure")
    write_text(out / "summary.json", json.dumps(summary, indent=2) + "\n", note)
    with saved(out / "figure8.png", note) as path:
        plot_figure8(summary["conditions"], path)
    summary["files"] = {name: str(out / name) for name in ("results.jsonl", "summary.json", "figure8.png")}
    video_errors = [r["video_error"] for r in records
                    if "video_error" in r and (r[KEY], r["trial"]) in running_now]
    if video_errors:  # the videos asked for now (a resumed run's earlier ones are in results.jsonl)
        summary["video_errors"] = video_errors
    return summary


def summarise(records: Iterable[dict[str, Any]], conditions: dict[str, TrialConfig]) -> dict[str, Any]:
    """Per condition: victims rescued, hazards cleaned, net outcome of each robot and of both, failures."""
    summary: dict[str, Any] = {}
    for name in conditions:
        rows = [r for r in records if r[KEY] == name]
        ok = [r for r in rows if r.get("status") == "ok"]
        robot = sum(float(r["outcome"]["robot"]) for r in ok)
        operator = sum(float(r["outcome"]["operator"]) for r in ok)
        robot_failures = sum(1 for r in ok if r["failures"].get("robot"))
        operator_failures = sum(1 for r in ok if r["failures"].get("operator"))
        summary[name] = {
            "trials": len(rows),
            "completed": len(ok),
            "victims_rescued": sum(int(r["delivered"]["victims"]) for r in ok),
            "hazards_cleaned": sum(int(r["delivered"]["hazards"]) for r in ok),
            "net_outcome_robot": robot,
            "net_outcome_operator": operator,
            "net_outcome": robot + operator,
            "robot_actions": {a: sum(1 for r in ok if r["robot_action"] == a) for a in ACTIONS},
            "operator_actions": {a: sum(1 for r in ok if r["operator_action"] == a) for a in ACTIONS},
            # trials the simulation could not finish (an exception, an unstable simulation)
            "failed_trials": len(rows) - len(ok),
            "failure_reasons": sorted({str(r.get("reason")) for r in rows if r.get("status") != "ok"}),
            # trials in which a robot's behaviour reported a failure (a lone robot and a heavy object is one)
            "robot_behaviour_failures": robot_failures,
            "operator_behaviour_failures": operator_failures,
            "sim_time_s": sum(float(r["sim_time_s"]) for r in ok),
            "wall_time_s": sum(float(r.get("wall_time_s", 0.0)) for r in rows),
        }
    return summary


def plot_figure8(summary: dict[str, Any], path: Path) -> None:
    """Bars of victims rescued with hazards cleaned stacked above, net outcome as a line (Figure 8)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    names = list(summary)
    x = range(len(names))
    victims = [summary[n]["victims_rescued"] for n in names]
    hazards = [summary[n]["hazards_cleaned"] for n in names]
    net = [summary[n]["net_outcome"] for n in names]
    figure, axis = plt.subplots(figsize=(7, 4.5), dpi=100)
    axis.bar(x, victims, color="#d95f02", label="victims rescued")
    axis.bar(x, hazards, bottom=victims, color="#1b9e77", label="hazards cleaned")
    axis.set_ylabel("objects retrieved")
    axis.set_xticks(list(x), [n.replace("-", "\n") for n in names])
    axis.set_ylim(0, max([v + h for v, h in zip(victims, hazards, strict=True)] + [1]) * 1.25)
    line_axis = axis.twinx()
    line_axis.plot(list(x), net, color="black", marker="o", label="net outcome")
    line_axis.set_ylabel("net outcome (both robots)")
    line_axis.set_ylim(0, max(net + [1.0]) * 1.25)
    handles = axis.get_legend_handles_labels()
    line_handles = line_axis.get_legend_handles_labels()
    axis.legend(handles[0] + line_handles[0], handles[1] + line_handles[1], loc="upper right", fontsize=8)
    trials = max(summary[n]["trials"] for n in names)
    axis.set_title(f"Cleanup and rescue (Figure 8): {trials} trials per condition")
    figure.tight_layout()
    figure.savefig(path)
    plt.close(figure)


def format_summary(summary: dict[str, Any]) -> str:
    """A table for people."""
    lines = [
        f"{'condition':<24}{'victims':>8}{'hazards':>8}{'net robot':>10}{'net oper.':>10}{'net':>8}"
        f"{'failed':>8}{'robot fail':>11}",
    ]
    for name, row in summary["conditions"].items():
        lines.append(
            f"{name:<24}{row['victims_rescued']:>8}{row['hazards_cleaned']:>8}"
            f"{row['net_outcome_robot']:>10.0f}{row['net_outcome_operator']:>10.0f}{row['net_outcome']:>8.0f}"
            f"{row['failed_trials']:>8}{row['robot_behaviour_failures']:>11}"
        )
    failed = sum(row["failed_trials"] for row in summary["conditions"].values())
    if failed:  # said once more in words: a table's column is easily overlooked
        reasons = sorted({r for row in summary["conditions"].values() for r in row["failure_reasons"]})
        lines.append(f"{failed} trial{'s' if failed != 1 else ''} could not be completed (status error in "
                     f"results.jsonl): {'; '.join(reasons)}")
    for name in summary.get("files", {}).values():
        lines.append(f"wrote {name}")
    return "\n".join(lines)


JOB_PARAMS = {"trials", "seed", "victims", "hazards", "perception", "time_limit_s", "scheduler",
              "scheduler_timeout_s", "situation", "posterior", "decision_rule", "samples", "robots",
              "behaviours"}


def check_job(params: dict[str, Any]) -> dict[str, Any]:
    """The spec job's parameters, checked (UsageError naming a bad one): the run_experiment keywords."""
    from sitrobot.experiments.runner import check_scheduler, check_scheduler_timeout
    from sitrobot.experiments.trials import check_seed, check_trial_count
    from sitrobot.specs import check_params

    check_params("cleanup", params, JOB_PARAMS)
    config = dict(params)
    checked = {
        "trials": check_trial_count(config.pop("trials", DEFAULT_TRIALS), "trials"),
        "seed": check_seed(config.pop("seed", DEFAULT_SEED), "seed"),
        "scheduler": check_scheduler(config.pop("scheduler", None)),
        "scheduler_timeout_s": check_scheduler_timeout(
            config.pop("scheduler_timeout_s", SCHEDULER_TIMEOUT_S), "scheduler_timeout_s"),
    }
    figure8_conditions(**config)  # victims, hazards, perception, time_limit_s: as TrialConfig checks them
    return {**checked, **config}


def run_job(params: dict[str, Any], out: Path, options: Any) -> dict[str, Any]:
    """The spec job kind "cleanup" (tasks/cleanup_rescue.toml)."""
    keywords = check_job(params)
    if options.quick:
        keywords["trials"] = min(keywords["trials"], 2)
    summary = run_experiment(out, jobs=options.jobs, progress=options.progress, **keywords)
    return {**summary, "text": format_summary(summary)}
