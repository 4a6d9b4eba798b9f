"""Traffic rules between robots: who goes, who waits, who backs off, and what the planner keeps clear.

Pure numpy/math, no physics: a robot is a `Mover` (its pose, forward speed, the discs that cover it and
what it carries, and the robots it works with), and the rules are functions of movers. The legs
(`sitrobot.skills.legs`) build movers from the scene each control step; the tests script them.

One gap, `SAFETY_GAP_M`, is shared by the rule and the planner: a robot stops rather than drive closer
than that to another robot ahead of it, and the planner keeps other robots (and what they carry) that
much plus one grid cell away (`keep_out`), so a path it plans is never one the rule stops on. Partners
(the two robots of a joint carry) keep only clear of touching each other: they park side by side closer
than the gap.

Poses are (x [m], y [m], yaw [rad]); discs (x [m], y [m], radius [m]).
"""

from __future__ import annotations

import functools
import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

SAFETY_GAP_M = 0.2  # [m] no robot drives closer than this to another one ahead of it; the planner keeps it

Disc = tuple[float, float, float]  # (x [m], y [m], radius [m])

class Mover(NamedTuple):
    """One robot (or a pair carrying together) as the traffic rules see it.

    name: the robot's name; pose: its base pose; speed_m_s: its forward speed now [m/s];
    footprint: discs covering it and what it carries (base first); carrying: whether it holds a prop
    aloft; partners: robots it carries with (they keep clear of touching, not of the gap);
    turn_rad_s: its turn rate now [rad/s] (a carrier turning in place swings its prop round its base).
    (A named tuple: every robot builds one for each robot every control step, and a frozen
    dataclass's constructor costs several times a tuple's.)
    """

    name: str
    pose: tuple[float, float, float]
    speed_m_s: float = 0.0
    footprint: tuple[Disc, ...] = ()
    carrying: bool = False
    partners: frozenset[str] = frozenset()
    turn_rad_s: float = 0.0


@dataclass(frozen=True)
class TrafficRules:
    """The rule's distances and speeds (see each field's comment)."""

    safety_gap_m: float = SAFETY_GAP_M  # anyone stops rather than drive closer to a robot ahead
    yield_gap_m: float = 0.4  # the lower-ranked robot waits while a higher-ranked one is this close ahead
    yield_carry_gap_m: float = 0.7  # the same when either carries a prop (props swing wide in turns)
    standing_speed_m_s: float = 0.05  # slower than this a robot stands: plan around it, do not wait
    sweep_clearance_m: float = 0.1  # a prop swinging round its carrier keeps this clear of the others
    back_off_s: float = 1.5  # a stuck robot backs off this long, once more for each robot ranked above it


def reach_m(pose: Sequence[float], footprint: Sequence[Disc]) -> float:
    """[m] how far from the base position `pose` (x, y) the discs `footprint` reach (0 for none)."""
    x, y = pose[0], pose[1]
    return max((math.hypot(dx - x, dy - y) + radius for dx, dy, radius in footprint), default=0.0)


def interaction_range_m(rules: TrafficRules) -> float:
    """[m] the largest gap between two robots' discs at which any rule here still asks about the pair:
    the widest of the gaps and the sweep clearance (a little more, for the rounding of the distances
    it is compared with)."""
    return max(rules.safety_gap_m, rules.yield_gap_m, rules.yield_carry_gap_m, rules.sweep_clearance_m) + 1e-6


def beyond_reach(me: Mover, other_xy: Sequence[float], other_reach_m: float, rules: TrafficRules,
                 me_reach_m: float | None = None) -> bool:
    """Whether a robot whose base stands at `other_xy` (x, y) [m], its discs within `other_reach_m` [m]
    of it (`reach_m`), is too far from `me` for any rule to mind it: the distance between the bases
    less both reaches bounds every gap the rules measure between the two (`gap_ahead`, the swing's
    and the sweep's distances), and it exceeds `interaction_range_m`. `must_wait`, `must_give_way`
    and `sweep_blocked` answer the same with or without such a robot among the movers. `me_reach_m`:
    `reach_m` of `me`, where the caller has it (it asks about several robots)."""
    distance = math.hypot(other_xy[0] - me.pose[0], other_xy[1] - me.pose[1])
    own = reach_m(me.pose, me.footprint) if me_reach_m is None else me_reach_m
    return distance - own - other_reach_m > interaction_range_m(rules)


def required_gap(me: Mover, other: Mover, rules: TrafficRules) -> float:
    """[m] the gap `me` keeps to `other`: the safety gap, or 0 between partners."""
    return 0.0 if other.name in me.partners or me.name in other.partners else rules.safety_gap_m


def gap_ahead(me: Mover, other: Mover) -> float:
    """[m] the smallest gap between a disc of `me` and a disc of `other` whose centre lies ahead of it
    (in the half-plane the base faces); inf when nothing of `other` is ahead."""
    cos, sin = math.cos(me.pose[2]), math.sin(me.pose[2])
    best = math.inf
    for x, y, radius in me.footprint:
        for ox, oy, other_radius in other.footprint:
            dx, dy = ox - x, oy - y
            if dx * cos + dy * sin > 0.0:
                best = min(best, math.hypot(dx, dy) - radius - other_radius)
    return best


def gap(me: Mover, other: Mover) -> float:
    """[m] the smallest gap between any disc of `me` and any of `other` (negative: they overlap)."""
    return min((math.hypot(ox - x, oy - y) - r - o_r
                for x, y, r in me.footprint for ox, oy, o_r in other.footprint), default=math.inf)


def swing_radius(carrier: Mover) -> float:
    """[m] how far from its base a carrier's prop reaches as it swings round (0 without a prop)."""
    if not carrier.carrying or len(carrier.footprint) < 2:
        return 0.0
    bx, by, _ = carrier.pose
    px, py, prop_radius = carrier.footprint[-1]
    return math.hypot(px - bx, py - by) + prop_radius


def swinging(carrier: Mover, rules: TrafficRules = TrafficRules()) -> bool:
    """Whether a carrier turns more than it drives (its prop swings faster than it advances, and faster
    than a standing robot moves): its prop may sweep anywhere within `swing_radius` of its base."""
    sweep = swing_radius(carrier)
    return sweep > 0 and abs(carrier.turn_rad_s) * sweep >= max(abs(carrier.speed_m_s),
                                                                rules.standing_speed_m_s)


def swing_ahead(me: Mover, other: Mover, rules: TrafficRules = TrafficRules()) -> bool:
    """Whether `me` would drive into the swing of `other`: `other` is a carrier turning (`swinging`) and
    a disc of `me` that driving forward brings nearer its base is closer than the carry yield gap to
    the disc its prop sweeps round that base (room to stop from cruise speed). (A carrier with the
    right of way once drove its prop into the prop of a lower-ranked carrier turning in place beside
    its path: the turner's own swing check saw the other prop where it was, not where it came to;
    both props were knocked over.)"""
    if other.name in me.partners or me.name in other.partners or not swinging(other, rules):
        return False
    bx, by, _ = other.pose
    sweep = swing_radius(other)
    cos, sin = math.cos(me.pose[2]), math.sin(me.pose[2])
    for x, y, radius in me.footprint:
        dx, dy = bx - x, by - y
        if dx * cos + dy * sin > 0.0 and math.hypot(dx, dy) - radius - sweep < rules.yield_carry_gap_m:
            return True
    return False


def must_wait(me: Mover, ranked: Sequence[Mover], rules: TrafficRules = TrafficRules()) -> bool:
    """Whether `me` must not drive forward now. `ranked`: every mover in order of right of way (`me`
    among them; the first goes first).

    Anyone waits while another robot (what it carries included) is closer ahead than the required gap,
    or while driving on would take it into the swing of a carrier turning (`swing_ahead`); a robot
    also waits while a higher-ranked robot that is moving is within the yield gap ahead (the
    carry yield gap when either carries). A standing robot is not waited for: it is an obstacle that
    `keep_out` makes the planner go around, so a waiting robot never makes the other one wait
    (no deadlock), and only the lower-ranked one of two moving robots yields (no livelock)."""
    names = [m.name for m in ranked]
    rank = names.index(me.name)
    for k, other in enumerate(ranked):
        if other.name == me.name:
            continue
        ahead = gap_ahead(me, other)
        if ahead < required_gap(me, other, rules) or swing_ahead(me, other, rules):
            return True
        if k < rank and abs(other.speed_m_s) >= rules.standing_speed_m_s:
            limit = rules.yield_carry_gap_m if (me.carrying or other.carrying) else rules.yield_gap_m
            if ahead < limit:
                return True
    return False


def keep_out(me: Mover, others: Sequence[Mover], margin_m: float,
             rules: TrafficRules = TrafficRules()) -> list[Disc]:
    """Discs the planner treats as obstacles for `me`: every disc of every other mover grown by the
    gap `me` keeps to it, plus `margin_m` (the planner's discretisation: it tests cell centres, a path
    between them passes up to a cell's half-diagonal closer) where that gap is not 0."""
    discs: list[Disc] = []
    for other in others:
        if other.name == me.name:
            continue
        grow = required_gap(me, other, rules)
        grow = grow + margin_m if grow > 0 else 0.0
        discs.extend((x, y, radius + grow) for x, y, radius in other.footprint)
    return discs


def sweep_blocked(me: Mover, prop: Disc, v: float, omega: float, others: Sequence[Mover],
                  rules: TrafficRules = TrafficRules(), arc_rad: float = 0.5 * math.pi) -> bool:
    """While `me` carries the prop `prop` and turns more than it drives (|omega| x sweep radius > |v|),
    whether another mover lies in the arc the prop swings through next (`arc_rad` in the direction of
    the turn, at most a quarter turn: what is left of a turn in place it knows the end of; a neighbour
    on the other side is no reason to wait, which once deadlocked two robots)."""
    x0, y0, _ = me.pose
    arm_x, arm_y = prop[0] - x0, prop[1] - y0
    sweep = math.hypot(arm_x, arm_y) + prop[2]
    if abs(omega) * sweep <= abs(v):
        return False
    turn = 1.0 if omega >= 0 else -1.0
    swung = [(x0 + c * arm_x - turn * s * arm_y, y0 + turn * s * arm_x + c * arm_y)
             for c, s in _arc(min(arc_rad, 0.5 * math.pi))]
    for other in others:
        if other.name == me.name or other.name in me.partners:
            continue
        for x, y, radius in other.footprint:
            reach = radius + prop[2] + rules.sweep_clearance_m
            for sx, sy in swung:
                if math.hypot(sx - x, sy - y) < reach:
                    return True
    return False


@functools.lru_cache(maxsize=256)
def _arc(span_rad: float) -> tuple[tuple[float, float], ...]:
    """(cos, sin) of 7 angles evenly from 0 to `span_rad` [rad]; kept per span (a carrier asks about the
    same quarter turn at every control step of a turn)."""
    return tuple((math.cos(a), math.sin(a)) for a in np.linspace(0.0, span_rad, 7).tolist())


def right_of_way(movers: Sequence[Mover]) -> list[Mover]:
    """The movers in order of right of way: carriers first (a robot with a prop aloft is the slower and
    the wider one to steer), then in the given order (the scene's)."""
    return [m for m in movers if m.carrying] + [m for m in movers if not m.carrying]  # (a stable sort)


def must_give_way(me: Mover, ranked: Sequence[Mover], rules: TrafficRules = TrafficRules()) -> bool:
    """Whether `me`, free and waiting, should back away rather than stand: it stands within the disc a
    carrier's prop sweeps round that carrier's base, where it may be what keeps the carrier from turning
    while the carrier is what `me` waits for (each waiting on the other was a deadlock)."""
    if me.carrying or not must_wait(me, ranked, rules):
        return False
    x, y, _ = me.pose
    for other in ranked:
        if other.name == me.name or not other.carrying or len(other.footprint) < 2:
            continue
        bx, by, _ = other.pose
        px, py, prop_radius = other.footprint[-1]
        sweep = math.hypot(px - bx, py - by) + prop_radius + rules.sweep_clearance_m
        if math.hypot(x - bx, y - by) - me.footprint[0][2] < sweep:
            return True
    return False


def back_off_s(me: str, ranked: Sequence[str], rules: TrafficRules = TrafficRules()) -> float:
    """[s] how long a stuck robot backs off: `back_off_s` once more for each robot ranked above it, so
    two robots stuck against each other do not come back at the same time."""
    return rules.back_off_s * (1 + list(ranked).index(me))
