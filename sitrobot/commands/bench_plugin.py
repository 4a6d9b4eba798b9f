"""`sitrobot bench plugin`: what plugging situation analysis into a dm_control task costs.

On dm_control's 2-vs-2 BoxHead soccer (the plugin_soccer example), control steps per second of
    manual   four players hand-wired: every `period` each calls decide() on its SoccerSituation matrix
             and runs the chosen behaviour (no plugin code),
    plugin   the same players through SituationController + SituationWrapper (decision caching, action
             checks against the spec, decision entries in every observation),
    env      the bare environment replaying the manual run's actions (the physics' own cost).
All three therefore simulate the same trajectory (`same_trajectory` checks the plugin's final state
against the manual one). They are interleaved `--repeats` times and the median is reported, so machine
load affects them alike; `plugin_overhead` = manual / plugin - 1 is the plug-in's own cost,
`analysis_and_behaviours_overhead` = env / manual - 1 that of the matrices, decide() and behaviours.
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import time
from typing import Any


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--steps", type=int, default=400, metavar="N", help="control steps per run (400)")
    parser.add_argument("--period", type=float, default=0.25, metavar="S",
                        help="simulated seconds between a player's decisions (0.25; 0: every step)")
    parser.add_argument("--repeats", type=int, default=3, metavar="K", help="interleaved repeats (3)")
    parser.add_argument("--json", action="store_true", help="print the figures as JSON")


def _env(seed: int):
    from dm_control.locomotion import soccer

    return soccer.load(team_size=2, time_limit=1e9, random_state=seed, terminate_on_goal=False)


def _run_env(steps: int, period: float, seed: int, actions: list) -> tuple[float, Any]:
    env = _env(seed)
    env.reset()
    start = time.perf_counter()
    for action in actions:
        env.step(action)
    return time.perf_counter() - start, env.physics.data.qpos.copy()


def _run_manual(steps: int, period: float, seed: int) -> tuple[float, Any, list]:
    from sitrobot.plugin.soccer import BEHAVIOURS, SoccerSituation
    from sitrobot.situation import decide

    env = _env(seed)
    timestep = env.reset()
    situations = [SoccerSituation() for _ in range(4)]
    chosen: list[str | None] = [None] * 4
    due = [0.0] * 4
    log = []
    start = time.perf_counter()
    for _ in range(steps):
        now = env.physics.time()
        actions = []
        for k in range(4):
            label = chosen[k]
            if label is None or now >= due[k] - 1e-9:
                label = chosen[k] = decide(situations[k](timestep.observation[k]), tie="partner").action_label
                due[k] = now + period
            actions.append(BEHAVIOURS[label](timestep.observation[k]))
        log.append(actions)
        timestep = env.step(actions)
    return time.perf_counter() - start, env.physics.data.qpos.copy(), log


def _run_plugin(steps: int, period: float, seed: int) -> tuple[float, Any]:
    from sitrobot.plugin import SituationController, SituationWrapper
    from sitrobot.plugin.soccer import BEHAVIOURS, SoccerSituation

    controllers = {k: SituationController(SoccerSituation(), BEHAVIOURS, reads="observation", period_s=period)
                   for k in range(4)}
    env = SituationWrapper(_env(seed), controllers)
    env.reset()
    start = time.perf_counter()
    for _ in range(steps):
        env.step()
    return time.perf_counter() - start, env.physics.data.qpos.copy()


def run(args: argparse.Namespace) -> int:
    from sitrobot.errors import UsageError

    if args.steps < 1 or args.repeats < 1 or not 0 <= args.period < float("inf"):  # NaN fails too
        raise UsageError("--steps and --repeats must be >= 1 and --period a finite number >= 0")
    import numpy as np

    import sitrobot  # noqa: F401  (MUJOCO_GL before dm_control loads)

    seconds: dict[str, list[float]] = {"env": [], "manual": [], "plugin": []}
    same = True
    for repeat in range(args.repeats):
        manual_s, manual_q, actions = _run_manual(args.steps, args.period, seed=repeat)
        plugin_s, plugin_q = _run_plugin(args.steps, args.period, seed=repeat)
        env_s, env_q = _run_env(args.steps, args.period, repeat, actions)
        same = same and np.array_equal(manual_q, plugin_q) and np.array_equal(manual_q, env_q)
        for name, value in (("manual", manual_s), ("plugin", plugin_s), ("env", env_s)):
            seconds[name].append(value)
    rate = {name: args.steps / statistics.median(values) for name, values in seconds.items()}
    figures = {
        "task": "dm_control.locomotion.soccer 2v2 BoxHead, 4 situation-driven players",
        "steps": args.steps, "period_s": args.period, "repeats": args.repeats,
        "steps_per_s": {name: round(value, 1) for name, value in rate.items()},
        "same_trajectory": bool(same),
        "plugin_overhead": round(rate["manual"] / rate["plugin"] - 1.0, 4),
        "analysis_and_behaviours_overhead": round(rate["env"] / rate["manual"] - 1.0, 4),
        "real_time_factor_plugin": round(rate["plugin"] * 0.025, 2),  # 25 ms of simulated time per step
    }
    if args.json:
        json.dump(figures, sys.stdout, indent=2)
        print()
    else:
        r = figures["steps_per_s"]
        print(f"{figures['task']}, {args.steps} control steps x {args.repeats}, decisions every "
              f"{args.period} s (median):")
        print(f"  env only {r['env']:8.1f} steps/s   manual {r['manual']:8.1f}   plugin {r['plugin']:8.1f}")
        analysis = 100 * figures["analysis_and_behaviours_overhead"]
        print(f"  plugin overhead over hand-wired code: {100 * figures['plugin_overhead']:+.1f} %; "
              f"analysis + behaviours over the bare task: {analysis:+.1f} %; "
              f"plugin runs {figures['real_time_factor_plugin']}x real time; "
              f"same trajectory in all three: {figures['same_trajectory']}")
    return 0
