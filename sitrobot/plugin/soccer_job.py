"""Job kind `plugin_soccer`: situation analysis plugged into dm_control's locomotion soccer.

dm_control's own 2-vs-2 BoxHead soccer task (`dm_control.locomotion.soccer.load`), unchanged: every
player is driven by a SituationController through `SituationWrapper` (sitrobot.plugin.soccer: matrices
and behaviours). The home team runs the paper's Figure 5 process (location -> mapping -> transformation),
the away team the paper's control strategy, a fixed max_own. Each episode gets its own seed (child k
of `SeedSequence(seed)`) and builds its own environment; one JSON line per episode goes to
`episodes.jsonl` as it finishes, the totals to `summary.json`.
"""

from __future__ import annotations

import contextlib
import json
import math
import time
from collections import Counter, defaultdict
from pathlib import Path
from typing import Any

import numpy as np

from sitrobot.errors import UsageError
from sitrobot.specs import RunOptions, with_defaults

KIND = "plugin_soccer"
DEFAULTS: dict[str, Any] = {
    "team_size": 2,  # players per team
    "episodes": 3,
    "time_limit_s": 30.0,  # simulated seconds per episode
    "period_s": 0.25,  # simulated seconds between a player's decisions
    "seed": 2008,
    "home_strategy": "situation",  # "situation" (Figure 5) or a fixed transformation name
    "away_strategy": "max_own",
    "convention": "kelley",
    "camera": "soccer_ball/ball_cam_far",  # --video: the task's own camera that follows the ball
    "mirror": False,  # play each seed twice, the second time with the strategies swapped
}
QUICK = {"episodes": 1, "time_limit_s": 8.0, "mirror": False}
DM_CONTROL_TASK = "dm_control.locomotion.soccer.load(team_size={team_size}, walker_type=BOXHEAD)"


class _Tally:
    """What every decision of every player adds up to (hook target)."""

    def __init__(self) -> None:
        self.decisions = 0
        self.areas: Counter[str] = Counter()
        self.transformations: Counter[str] = Counter()
        self.behaviours: Counter[str] = Counter()
        self.by_partner: dict[str, Counter[str]] = defaultdict(Counter)
        self.ranges: dict[str, dict[str, list[float]]] = {}
        self.strategies: dict[str, dict[str, Counter[str]]] = defaultdict(lambda: defaultdict(Counter))

    def add(self, record: Any, partner: str | None, strategy: str) -> None:
        self.decisions += 1
        self.strategies[strategy]["areas"][record.area] += 1
        self.strategies[strategy]["transformations"][record.transformation] += 1
        self.strategies[strategy]["behaviours"][record.behaviour] += 1
        self.areas[record.area] += 1
        self.transformations[record.transformation] += 1
        self.behaviours[record.behaviour] += 1
        self.by_partner[partner or "none"][record.area] += 1
        ranges = self.ranges.setdefault(record.area, {})
        for field in ("alpha_robot", "beta"):
            value = getattr(record.location, field)
            if value is None:
                continue
            low_high = ranges.setdefault(field, [math.inf, -math.inf])
            low_high[0], low_high[1] = min(low_high[0], value), max(low_high[1], value)

    def locations_seen(self) -> dict[str, Any]:
        return {area: {"decisions": count, **{f: [round(v, 4) for v in lh]
                                              for f, lh in sorted(self.ranges.get(area, {}).items())}}
                for area, count in sorted(self.areas.items())}


def _strategy(name: str, team: str) -> str | None:
    from sitrobot.situation import known_transformations

    if name == "situation":
        return None
    if name not in known_transformations():
        raise UsageError(f"job {KIND!r}: {team}_strategy {name!r} is neither 'situation' nor a "
                         f"transformation; known: situation, {', '.join(known_transformations())}")
    return name


def _episode_seed(seed: np.random.SeedSequence) -> int:
    """An int seed for dm_control's RandomState (it takes no SeedSequence)."""
    return int(seed.generate_state(1, dtype=np.uint32)[0])


def run_episode(params: dict[str, Any], seed: np.random.SeedSequence, tally: _Tally,
                recorder: Any = None) -> dict[str, Any]:
    """One soccer episode; returns its JSON-ready result."""
    from dm_control.locomotion import soccer as dm_soccer

    from sitrobot.plugin.controller import SituationController
    from sitrobot.plugin.soccer import BEHAVIOURS, SoccerSituation
    from sitrobot.plugin.wrapper import SituationWrapper

    team_size = int(params["team_size"])
    env = dm_soccer.load(team_size=team_size, time_limit=float(params["time_limit_s"]),
                         random_state=_episode_seed(seed), terminate_on_goal=False)
    controllers = {}
    for agent in range(2 * team_size):
        home = agent < team_size
        situation = SoccerSituation()

        strategy = params["home_strategy" if home else "away_strategy"]

        def hook(record: Any, situation: SoccerSituation = situation, strategy: str = strategy) -> None:
            tally.add(record, situation.last_partner, strategy)

        controllers[agent] = SituationController(
            situation, BEHAVIOURS, reads="observation", period_s=float(params["period_s"]),
            transformation=_strategy(params["home_strategy" if home else "away_strategy"],
                                     "home" if home else "away"),
            convention=params["convention"], on_decision=hook,
            name=f"{'home' if home else 'away'}{agent % team_size}")
    wrapped = SituationWrapper(env, controllers)
    goals = {"home": 0, "away": 0}
    steps, territory = 0, 0.0
    timestep = wrapped.reset()
    while True:
        if recorder is not None:
            recorder.capture(env.physics, _overlay(controllers, goals))
        if timestep.last():
            break
        timestep = wrapped.step()
        steps += 1
        home_view = timestep.observation[0]
        goals["home"] += int(np.ravel(home_view["stats_home_score"])[0] > 0)
        goals["away"] += int(np.ravel(home_view["stats_away_score"])[0] > 0)
        territory += _territory(home_view)
    per_player = {c.name: c.totals.to_dict() for c in controllers.values()}
    control_timestep = env.control_timestep()
    env.close()
    return {"steps": steps, "sim_time_s": round(steps * control_timestep, 6), "goals": goals,
            "home_territory": round(territory / max(steps, 1), 4), "players": per_player}


def _territory(home_view: Any) -> float:
    """Where the ball is, seen by the home team: -1 at its own goal, +1 at the away goal."""
    ball = np.ravel(home_view["ball_ego_position"])[:2]
    own = np.ravel(home_view["team_goal_mid"])[:2]
    theirs = np.ravel(home_view["opponent_goal_mid"])[:2]
    pitch = max(float(np.linalg.norm(theirs - own)), 1e-6)
    return float(np.clip((np.linalg.norm(ball - own) - np.linalg.norm(ball - theirs)) / pitch, -1.0, 1.0))


def _overlay(controllers: dict[int, Any], goals: dict[str, int]) -> dict[str, str]:
    """Heads-up text: each player's decision in force, and the score."""
    fields = {}
    for controller in controllers.values():
        r = controller.current
        fields[controller.name] = "-" if r is None else f"{r.area} -> {r.transformation} -> {r.behaviour}"
    fields["goals (home:away)"] = f"{goals['home']}:{goals['away']}"
    return fields


def _check(p: dict[str, Any]) -> None:
    """Refuse a bad parameter with one line naming it."""
    for key in ("team_size", "episodes"):
        if not isinstance(p[key], int) or isinstance(p[key], bool) or p[key] < 1:
            raise UsageError(f"job {KIND!r}: {key} must be an integer >= 1, got {p[key]!r}")
    if not 1 <= p["team_size"] <= 11:
        raise UsageError(f"job {KIND!r}: team_size must be between 1 and 11, got {p['team_size']}")
    for key, least in (("time_limit_s", "> 0"), ("period_s", ">= 0")):
        value = p[key]
        number = isinstance(value, int | float) and not isinstance(value, bool) and math.isfinite(value)
        if not number or value < 0 or (value == 0 and least == "> 0"):
            raise UsageError(f"job {KIND!r}: {key} must be a number of seconds {least}, got {value!r}")
    if not isinstance(p["seed"], int) or isinstance(p["seed"], bool) or p["seed"] < 0:
        raise UsageError(f"job {KIND!r}: seed must be a non-negative integer, got {p['seed']!r}")
    if not isinstance(p["camera"], str) or not p["camera"]:
        raise UsageError(f"job {KIND!r}: camera must be a camera name, got {p['camera']!r}")
    if not isinstance(p["mirror"], bool):
        raise UsageError(f"job {KIND!r}: mirror must be true or false, got {p['mirror']!r}")
    _strategy(p["home_strategy"], "home"), _strategy(p["away_strategy"], "away")
    from sitrobot.situation import get_convention

    try:
        get_convention(p["convention"])
    except ValueError as error:
        raise UsageError(f"job {KIND!r}: {error}") from None


def check_job(params: dict[str, Any]) -> dict[str, Any]:
    """The job's parameters with their defaults, checked (UsageError naming a bad one)."""
    merged = with_defaults(KIND, params, DEFAULTS)
    _check(merged)
    return merged


def run_job(params: dict[str, Any], out: Path, options: RunOptions) -> dict[str, Any]:
    check_job(params)  # the spec's own values, before --quick replaces some of them
    p = {**DEFAULTS, **params, **(QUICK if options.quick else {})}
    import sitrobot  # noqa: F401  (MUJOCO_GL before dm_control loads)
    from sitrobot.render.video import finish_video

    tally = _Tally()
    seeds = np.random.SeedSequence(int(p["seed"])).spawn(p["episodes"])
    games = [(k, seed, swapped) for k, seed in enumerate(seeds) for swapped in ((False, True) if p["mirror"]
                                                                                  else (False,))]
    episodes: list[dict[str, Any]] = []
    goals: Counter[str] = Counter()
    territory: list[float] = []
    by_strategy: dict[str, Counter[str]] = defaultdict(Counter)
    started = time.perf_counter()
    with open(out / "episodes.jsonl", "w") as lines:
        for k, seed, swapped in games:
            game = dict(p)
            if swapped:
                game["home_strategy"], game["away_strategy"] = p["away_strategy"], p["home_strategy"]
            recorder = None
            if options.video and not episodes:  # one path: the first game's video
                from sitrobot.render.video import VideoRecorder

                recorder = VideoRecorder(options.video, camera=str(p["camera"]))
            with recorder if recorder is not None else contextlib.nullcontext():
                result = {"episode": k, "mirrored": swapped,
                          "strategies": {"home": game["home_strategy"], "away": game["away_strategy"]},
                          **run_episode(game, seed, tally, recorder)}
                # "video", or "video_error" when it could not be written: the episode is kept either way
                finish_video(recorder, result)
            episodes.append(result)
            goals.update(result["goals"])
            territory.append(result["home_territory"] * result["steps"])
            for side, other, sign in (("home", "away", 1.0), ("away", "home", -1.0)):
                record = by_strategy[game[f"{side}_strategy"]]
                record["games"] += 1
                record["goals_for"] += result["goals"][side]
                record["goals_against"] += result["goals"][other]
                record["steps"] += result["steps"]
                record["territory_sum"] += sign * result["home_territory"] * result["steps"]
            lines.write(json.dumps(result) + "\n")
            lines.flush()
    wall_s = time.perf_counter() - started
    steps = sum(e["steps"] for e in episodes)
    summary = {
        "dm_control_task": DM_CONTROL_TASK.format(team_size=p["team_size"]),
        "decisions": tally.decisions,
        "locations_seen": tally.locations_seen(),
        "transformations_used": dict(sorted(tally.transformations.items())),
        "areas_by_partner": {k: dict(sorted(v.items())) for k, v in sorted(tally.by_partner.items())},
        "behaviours": dict(sorted(tally.behaviours.items())),
        "goals": {"home": goals["home"], "away": goals["away"]},
        # mean ball position seen by the home team: -1 at its own goal, +1 at the away goal
        "home_territory": None,
        "strategies": {"home": p["home_strategy"], "away": p["away_strategy"]},
        # per strategy over every game it played (both sides when mirrored); territory from its own side
        "by_strategy": {name: {"games": r["games"], "goals_for": r["goals_for"],
                               "goals_against": r["goals_against"],
                               "territory": round(r["territory_sum"] / max(r["steps"], 1), 4),
                               **{k: dict(sorted(v.items()))
                                  for k, v in sorted(tally.strategies[name].items())}}
                        for name, r in sorted(by_strategy.items())},
        "episodes": p["episodes"], "games": len(episodes), "control_steps": steps,
        "sim_time_s": round(sum(e["sim_time_s"] for e in episodes), 3),
        "wall_s": round(wall_s, 2), "control_steps_per_s": round(steps / wall_s, 1) if wall_s else None,
        "params": p,
    }
    summary["home_territory"] = round(sum(territory) / max(steps, 1), 4)
    if options.video:
        summary["video"] = episodes[0].get("video")
        if "video_error" in episodes[0]:
            summary["video_error"] = episodes[0]["video_error"]
    (out / "summary.json").write_text(json.dumps(summary, indent=2) + "\n")
    summary["text"] = _text(summary)
    return summary


def _text(s: dict[str, Any]) -> str:
    lines = [f"{s['dm_control_task']}: {s['games']} game(s), {s['control_steps']} control steps "
             f"({s['sim_time_s']} s simulated) in {s['wall_s']} s",
             f"decisions: {s['decisions']}; goals home ({s['strategies']['home']}) {s['goals']['home']} : "
             f"{s['goals']['away']} away ({s['strategies']['away']}); "
             f"home territory {s['home_territory']:+.3f} (-1 own goal .. +1 away goal)"]
    for name, r in s["by_strategy"].items():
        behaviours = ", ".join(f"{b} {n}" for b, n in r["behaviours"].items())
        transformations = ", ".join(f"{x} {n}" for x, n in r["transformations"].items())
        lines.append(f"  {name:9s} {r['games']} game(s): goals {r['goals_for']}:{r['goals_against']}, "
                     f"territory {r['territory']:+.3f}; {behaviours}; {transformations}")
    for partner, areas in s["areas_by_partner"].items():
        lines.append(f"  partner {partner:9s} " + ", ".join(f"{a} {n}" for a, n in areas.items()))
    lines.append("  transformations: " + ", ".join(f"{t} {n}" for t, n in s["transformations_used"].items()))
    return "\n".join(lines)
