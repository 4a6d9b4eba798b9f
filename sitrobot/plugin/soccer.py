"""Example plug-in: situation analysis for dm_control's locomotion soccer (BoxHead players).

Nothing of dm_control's soccer task is changed. Each situation-driven player reads only its own
egocentric observation (``reads="observation"``: positions of the ball, its teammate, its opponents and
both goals, all in the player's frame [m]) and chooses between two behaviours:

* ``attack``: go round behind the ball and drive it towards the opponents' goal;
* ``cover``: hold a point on the line from the own goal to the ball, facing the ball.

Its partner in the outcome matrix is the other player nearest to the ball, acting ``attack`` or
``cover`` too. The outcomes are expected values of the next few seconds of play (unit: an arbitrary
"goal value", greater is better for that player), from races to the ball: a player's chance to reach
the ball before an opponent is ``d_opponent / (d_player + d_opponent)`` (distances to the ball).

* With a teammate the outcome is the team's value, plus a small credit for the one on the ball:
  outcomes correspond (beta > 0); both attacking crowds the ball and leaves the goal open.
* With an opponent the situation is constant-sum (beta = -1): what one team gains the other loses.
* A partner far from the ball cannot change much: then the robot's own choice dominates its outcome
  and the situation has low interdependence (l_l).

So teammates' situations fall in l_hh (-> max_joint), contested ones with an opponent in l_hl
(-> min_risk), and uncontested ones in l_l (-> max_own).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

import numpy as np

from sitrobot.situation import OutcomeMatrix

ACTIONS = ("attack", "cover")

# Outcome scale ("goal value"): an attack's value, the cost of an exposed and of a defended goal.
_ATTACK_BASE, _ATTACK_FIELD = 4.0, 6.0  # attack value 4 at the own goal .. 10 at the opponents'
_EXPOSED_BASE, _EXPOSED_FIELD = 4.0, 8.0  # losing the ball with nobody covering
_DEFENDED_BASE, _DEFENDED_FIELD = 2.0, 4.0  # losing the ball with the goal covered
_CROWD = 2.0  # both teammates on the ball: one of them is wasted
_CREDIT = 0.5  # a player's own bonus for being the one on the ball
_IDLE = 0.8  # both teammates cover: the opponents get the ball, at this fraction of a defended loss
_MARKED = 0.4  # an attack against a covering opponent loses this fraction of its value (full contest)
_HALF_SUM = 10.0  # opponents' outcomes sum to twice this in every cell
_COVER_FRACTION = 0.35  # cover point: this far from the own goal towards the ball
_BEHIND_BALL_M = 0.8  # attack approaches this far behind the ball (away from the target goal)
_STEER_GAIN, _YAW_DAMPING = 2.0, 0.3  # steer per rad of heading error, per rad/s of yaw rate


def _xy(observation: Mapping[str, Any], key: str) -> np.ndarray:
    return np.asarray(observation[key], dtype=np.float64).reshape(-1)[:2]


def _others(observation: Mapping[str, Any]) -> list[tuple[str, np.ndarray]]:
    """(kind, ego position) of every other player: kind "teammate" or "opponent"."""
    found = []
    for kind in ("teammate", "opponent"):
        k = 0
        while f"{kind}_{k}_ego_position" in observation:
            found.append((kind, _xy(observation, f"{kind}_{k}_ego_position")))
            k += 1
    return found


def _race(d_self: float, d_other: float) -> float:
    """Chance to reach the ball first, from distances to it [m]."""
    return d_other / (d_self + d_other) if d_self + d_other > 0 else 0.5


class SoccerSituation:
    """The situation function of one player: its ego observation -> 2x2 OutcomeMatrix.

    `last_partner` is the kind ("teammate" / "opponent") of the partner of the latest matrix.
    """

    def __init__(self) -> None:
        self.last_partner: str | None = None

    def __call__(self, observation: Mapping[str, Any]) -> OutcomeMatrix:
        ball = _xy(observation, "ball_ego_position")
        own_goal = _xy(observation, "team_goal_mid")
        their_goal = _xy(observation, "opponent_goal_mid")
        others = _others(observation)
        if not others:
            raise ValueError("the soccer situation needs at least one other player")
        # (distance to the ball [m], kind) of every other player; the nearest is the partner
        near = sorted((float(np.linalg.norm(p - ball)), k) for k, p in others)
        d_partner, kind = near[0]
        d_opp = min((d for d, k in near if k == "opponent"), default=math.inf)
        d_robot = float(np.linalg.norm(ball))
        # threat in [0, 1]: 0 with the ball at the opponents' goal, 1 at the own goal
        pitch = max(float(np.linalg.norm(their_goal - own_goal)), 1e-6)
        threat = float(np.clip(1.0 - np.linalg.norm(ball - own_goal) / pitch, 0.0, 1.0))
        attack = _ATTACK_BASE + _ATTACK_FIELD * (1.0 - threat)
        exposed = _EXPOSED_BASE + _EXPOSED_FIELD * threat
        defended = _DEFENDED_BASE + _DEFENDED_FIELD * threat
        self.last_partner = kind
        if kind == "teammate":
            p_r = 1.0 if math.isinf(d_opp) else _race(d_robot, d_opp)
            p_t = 1.0 if math.isinf(d_opp) else _race(d_partner, d_opp)
            both = max(p_r, p_t)

            def value(p: float, loss: float) -> float:
                return p * attack - (1.0 - p) * loss

            team = np.array([[value(both, exposed) - _CROWD, value(p_r, defended)],
                             [value(p_t, defended), -_IDLE * defended]])
            robot = team + np.array([[_CREDIT, _CREDIT], [0.0, 0.0]])
            human = team + np.array([[_CREDIT, 0.0], [_CREDIT, 0.0]])
        else:
            p = _race(d_robot, d_partner)  # the robot's chance to beat this opponent to the ball
            contest = 1.0 - p  # how much the opponent can still change
            ours = np.array([[p * attack - (1.0 - p) * exposed, attack * (1.0 - _MARKED * contest)],
                             [-contest * defended, 0.0]])
            robot, human = _HALF_SUM + ours, _HALF_SUM - ours  # constant-sum
        return OutcomeMatrix(robot, human, robot_actions=ACTIONS, human_actions=ACTIONS)


def _drive(observation: Mapping[str, Any], target: np.ndarray, stop_within_m: float = 0.3,
           face: np.ndarray | None = None) -> np.ndarray:
    """BoxHead action (roll, steer, kick) driving towards an ego-frame target point [m].

    Measured on the BoxHead: negative `roll` drives along its ego +x axis (~3.1 m/s at -1); `steer` is a
    torque, negative turning it counter-clockwise (+z), so it is damped with the gyro's yaw rate.
    """
    yaw_rate = float(np.asarray(observation["sensors_gyro"], dtype=np.float64).reshape(-1)[2])  # [rad/s]
    distance = float(np.linalg.norm(target))
    look = target if distance >= stop_within_m else (face if face is not None else np.array([1.0, 0.0]))
    heading_error = math.atan2(look[1], look[0])  # [rad], positive: target to the left
    steer = float(np.clip(-_STEER_GAIN * heading_error + _YAW_DAMPING * yaw_rate, -1.0, 1.0))
    if distance < stop_within_m:
        return np.array([0.0, steer, 0.0])
    speed = float(np.clip(distance / 2.0, 0.2, 1.0)) * max(math.cos(heading_error), 0.0) ** 2
    return np.array([-speed, steer, 0.0])


def attack(observation: Mapping[str, Any]) -> np.ndarray:
    """Go round behind the ball and push it towards the opponents' goal, kicking when it is ahead."""
    ball = _xy(observation, "ball_ego_position")
    goal = _xy(observation, "opponent_goal_mid")
    to_goal = goal - ball
    to_goal /= max(float(np.linalg.norm(to_goal)), 1e-6)
    behind = ball - _BEHIND_BALL_M * to_goal
    ball_ahead = ball[0] > 0 and abs(math.atan2(ball[1], ball[0])) < 0.35
    aligned = float(np.dot(ball / max(float(np.linalg.norm(ball)), 1e-6), to_goal)) > 0.8
    if ball_ahead and aligned and np.linalg.norm(ball) < 2.0:
        action = _drive(observation, ball + 0.5 * to_goal, stop_within_m=0.0)
        action[2] = 1.0 if np.linalg.norm(ball) < 0.9 else 0.0
        return action
    return _drive(observation, behind)


def cover(observation: Mapping[str, Any]) -> np.ndarray:
    """Hold the point between the own goal and the ball, facing the ball."""
    ball = _xy(observation, "ball_ego_position")
    goal = _xy(observation, "team_goal_mid")
    return _drive(observation, goal + _COVER_FRACTION * (ball - goal), stop_within_m=0.7, face=ball)


BEHAVIOURS = {"attack": attack, "cover": cover}
