"""The traffic rules alone: scripted robot positions, and scripted kinematic drives of the scenes that
failed in physics (a carrying robot and a free one, two carrying robots, a pair and a lone robot), each
planned on the grid around the others kept out by the traffic gap and stopped by the rule, showing that
every robot reaches its goal (no deadlock, no livelock) without ever touching another."""

import dataclasses
import math

import pytest

from sitrobot.skills import traffic
from sitrobot.skills.navigation import NavParams, Obstacle, PathFollower, UnicycleController
from sitrobot.skills.planner import Disc, GridPlanner, Rect
from sitrobot.skills.traffic import SAFETY_GAP_M, Mover, TrafficRules

RULES = TrafficRules()
BASE_M = 0.34  # the robot's bounding radius


def robot(name, x, y, yaw=0.0, speed=0.0, carry_m=0.0, partners=()):
    """A mover with a base disc and, when `carry_m` > 0, a carried prop of that radius ahead of it."""
    discs = [(x, y, BASE_M)]
    if carry_m:
        discs.append((x + 0.6 * math.cos(yaw), y + 0.6 * math.sin(yaw), carry_m))
    return Mover(name, (x, y, yaw), speed, tuple(discs), carry_m > 0, frozenset(partners))


def test_anyone_stops_short_of_a_robot_ahead_but_not_of_one_beside_or_behind():
    me = robot("b", 0.0, 0.0, speed=0.3)  # b is ranked last: only the safety gap concerns a
    close_ahead = robot("a", 2 * BASE_M + 0.5 * SAFETY_GAP_M, 0.0)
    assert traffic.must_wait(me, [close_ahead, me], RULES)
    assert traffic.must_wait(close_ahead, [close_ahead, me], RULES) is False  # me is behind it
    beside = robot("a", 0.0, 2 * BASE_M + 0.5 * SAFETY_GAP_M)
    assert not traffic.must_wait(me, [beside, me], RULES)
    far = robot("a", 2 * BASE_M + 1.5 * SAFETY_GAP_M, 0.0)
    assert not traffic.must_wait(me, [far, me], RULES)  # standing: plan around it, do not wait


def test_the_lower_ranked_robot_yields_to_a_moving_one_and_more_when_carrying():
    gap = 0.5 * (RULES.yield_gap_m + RULES.yield_carry_gap_m)
    a_moving = robot("a", 2 * BASE_M + gap, 0.0, yaw=math.pi, speed=0.3)
    b = robot("b", 0.0, 0.0, speed=0.3)
    assert not traffic.must_wait(b, [a_moving, b], RULES)  # beyond the free yield gap
    b_carrying = robot("b", 0.0, 0.0, speed=0.3, carry_m=0.2)  # its prop ahead closes the gap further
    assert traffic.must_wait(b_carrying, [a_moving, b_carrying], RULES)
    a_standing = a_moving._replace(speed_m_s=0.0)
    assert not traffic.must_wait(b, [a_standing, b], RULES)
    assert not traffic.must_wait(a_moving, [a_moving, b], RULES)  # a has the right of way


def test_partners_keep_clear_of_touching_not_of_the_gap():
    a = robot("a", 0.0, 0.0, speed=0.2, partners=("b",))
    b = robot("b", 2 * BASE_M + 0.05, 0.0, partners=("a",))
    assert not traffic.must_wait(a, [a, b], RULES)
    assert traffic.keep_out(a, [b], 0.07, RULES) == [b.footprint[0]]
    stranger = b._replace(name="c", partners=frozenset())
    assert traffic.must_wait(a._replace(partners=frozenset()), [a, stranger], RULES)
    (x, y, r), = traffic.keep_out(a, [stranger], 0.07, RULES)
    assert r == pytest.approx(BASE_M + SAFETY_GAP_M + 0.07)


def test_a_turning_carrier_waits_only_for_what_its_prop_swings_into():
    carrier = robot("a", 0.0, 0.0, carry_m=0.3)
    prop = carrier.footprint[1]  # 0.6 m ahead (+x); a left turn swings it toward +y
    left = robot("b", 0.0, 1.0)
    right = robot("b", 0.0, -1.0)
    assert traffic.sweep_blocked(carrier, prop, 0.0, 0.5, [left], RULES)
    assert not traffic.sweep_blocked(carrier, prop, 0.0, 0.5, [right], RULES)
    assert not traffic.sweep_blocked(carrier, prop, 0.5, 0.1, [left], RULES)  # driving more than turning
    # a turn in place with 0.3 rad left sweeps only that arc: a robot a quarter turn away is no reason to
    # wait, one within the rest of the turn is
    assert not traffic.sweep_blocked(carrier, prop, 0.0, 0.5, [left], RULES, arc_rad=0.3)
    near = robot("c", 0.7, 0.45)
    assert traffic.sweep_blocked(carrier, prop, 0.0, 0.5, [near], RULES, arc_rad=0.3)


def test_no_one_drives_into_the_swing_of_a_carrier_turning_in_place():
    # Figure 8 seed 13, independent trial 26: the carrier with the right of way drove its drum toward
    # a lower-ranked carrier turning in place beside its path; the turner's prop swung into it and
    # both drums toppled. Whoever drives on into a turning carrier's swing waits, whatever its rank.
    turner = robot("b", 0.0, 0.0, yaw=math.pi / 2, carry_m=0.3)._replace(turn_rad_s=0.6)
    reach = traffic.swing_radius(turner)
    assert reach == pytest.approx(0.9)
    ahead = robot("a", -(reach + 0.3 + 0.6 + 0.4), 0.0, speed=0.6, carry_m=0.3)  # its prop 0.4 m short
    ranked = traffic.right_of_way([ahead, turner])
    assert ranked[0] is ahead  # the driver has the right of way ...
    assert traffic.must_wait(ahead, ranked, RULES)  # ... and still waits
    assert not traffic.must_wait(ahead._replace(pose=(ahead.pose[0], ahead.pose[1], math.pi)),
                                 ranked, RULES)  # driving away from the swing
    still = turner._replace(turn_rad_s=0.0)
    assert not traffic.must_wait(ahead, traffic.right_of_way([ahead, still]), RULES)  # not turning
    driving = turner._replace(speed_m_s=0.6, turn_rad_s=0.1)  # a gentle curve, not a swing
    assert not traffic.must_wait(ahead, traffic.right_of_way([ahead, driving]), RULES)
    far = robot("a", -(reach + 0.3 + 0.6 + RULES.yield_carry_gap_m + 0.05), 0.0, speed=0.6, carry_m=0.3)
    assert not traffic.must_wait(far, traffic.right_of_way([far, turner]), RULES)
    partner = ahead._replace(partners=frozenset({"b"}))
    assert not traffic.must_wait(partner, traffic.right_of_way([partner, turner]), RULES)


def test_back_off_times_differ_by_rank():
    first = traffic.back_off_s("a", ["a", "b"], RULES)
    assert traffic.back_off_s("b", ["a", "b"], RULES) == pytest.approx(2 * first)


# --- scripted kinematic drives ------------------------------------------------------------------

DT = 0.1  # [s] a control step of the drives
PLANNER = GridPlanner((-4.0, 4.0, -2.5, 2.5), resolution=0.1)


@dataclasses.dataclass
class Driver:
    """A scripted unicycle (a robot, or a pair moving as one) with its footprint as offsets in its frame."""

    name: str
    pose: list[float]
    goal: tuple[float, float]
    offsets: list[tuple[float, float, float]]  # (ahead [m], left [m], radius [m]) of each disc
    carrying: bool = False
    speed: float = 0.0
    follower: PathFollower | None = None
    best: tuple[float, float] = (math.inf, 0.0)  # (best distance to the goal, time reached)
    backing_until: float = -math.inf
    waited_s: float = 0.0
    turn: float = 0.0  # [rad/s] the last step's turn rate

    def mover(self) -> Mover:
        x, y, yaw = self.pose
        c, s = math.cos(yaw), math.sin(yaw)
        discs = tuple((x + a * c - b * s, y + a * s + b * c, r) for a, b, r in self.offsets)
        return Mover(self.name, (x, y, yaw), self.speed, discs, self.carrying, turn_rad_s=self.turn)

    @property
    def radius(self) -> float:
        return max(math.hypot(a, b) + r for a, b, r in self.offsets)

    def distance(self) -> float:
        return math.hypot(self.goal[0] - self.pose[0], self.goal[1] - self.pose[1])


def drive(drivers: list[Driver], rects=(), seconds: float = 90.0,
          give_way: bool = True) -> tuple[float, dict[str, float]]:
    """Step every driver with the legs' loop: plan around the others kept out by the traffic gap (every
    2 s), follow by pure pursuit, wait where the rule says (carriers first, then in list order), give
    way to a carrier, back off after 3 s without progress (`give_way` False: rank in list order and
    never give way, the rules before). Returns the least gap seen between any two footprints [m] and when each
    driver arrived [s] (inf: never)."""
    arrived = {d.name: math.inf for d in drivers}
    least = math.inf
    steps = int(seconds / DT)
    for k in range(steps):
        now = k * DT
        for d in drivers:
            if d.distance() < 0.1:
                arrived[d.name] = min(arrived[d.name], now)
                d.speed = 0.0
                continue
            movers = [o.mover() for o in drivers]
            me = movers[drivers.index(d)]
            others = [m for m in movers if m.name != d.name]
            if d.distance() < d.best[0] - 0.05:
                d.best = (d.distance(), now)
            v, omega = 0.0, 0.0
            if now < d.backing_until:
                v = -0.15
            elif now - d.best[1] > 3.0:
                d.backing_until = now + traffic.back_off_s(d.name, [o.name for o in drivers], RULES)
                d.best = (d.distance(), d.backing_until)
                d.follower = None
            else:
                if d.follower is None or k % 20 == 0:
                    path = None
                    for rules in (RULES, dataclasses.replace(RULES, safety_gap_m=0.0)):
                        discs = [Disc(*c) for c in traffic.keep_out(me, others, 0.08, rules)]
                        occupied = PLANNER.occupancy(list(rects), discs, d.radius)
                        path = PLANNER.plan(d.pose[:2], d.goal, occupied, start_clearance_m=d.radius)
                        if path is not None:
                            break
                    controller = UnicycleController(NavParams(max_speed_m_s=0.6), robot_radius_m=d.radius)
                    d.follower = PathFollower(controller, path or [d.goal], lookahead_m=0.45)
                obstacles = [Obstacle(x, y, r) for m in others for x, y, r in m.footprint]
                v, omega, _ = d.follower.step(d.pose, obstacles)
                ranked = traffic.right_of_way(movers) if give_way else movers
                if give_way and v > 0 and traffic.must_give_way(me, ranked, RULES):
                    v, omega = -0.15, 0.0
                elif v > 0 and traffic.must_wait(me, ranked, RULES) or (
                        me.carrying and traffic.sweep_blocked(me, me.footprint[-1], v, omega, others, RULES)):
                    v, omega = 0.0, 0.0
                    d.waited_s += DT
            d.speed, d.turn = v, omega
            d.pose[0] += v * math.cos(d.pose[2]) * DT
            d.pose[1] += v * math.sin(d.pose[2]) * DT
            d.pose[2] += omega * DT
        movers = [d.mover() for d in drivers]
        least = min([least] + [traffic.gap(a, b) for i, a in enumerate(movers) for b in movers[i + 1:]])
        if all(math.isfinite(t) for t in arrived.values()):
            break
    return least, arrived


LONE = [(0.0, 0.0, BASE_M)]
CARRYING = [(0.0, 0.0, BASE_M), (0.6, 0.0, 0.35)]  # a light prop held ahead
PAIR = [(0.0, 0.8, BASE_M), (0.0, -0.8, BASE_M), (0.65, 0.0, 0.6)]  # two bases side by side, prop ahead


def test_a_carrier_passes_a_free_robot_standing_in_its_way_without_stopping():
    # the free robot stands parked on the carrier's straight line (bench grasp seed 0, trial 30): the
    # carrier's plan keeps the gap, so the rule never stops it
    carrier = Driver("a", [-2.5, 0.0, 0.0], (2.5, 0.0), CARRYING, carrying=True)
    parked = Driver("b", [0.0, 0.1, math.pi / 2], (0.0, 0.1), LONE)
    least, arrived = drive([carrier, parked])
    assert math.isfinite(arrived["a"]) and carrier.waited_s == 0.0
    assert least > SAFETY_GAP_M - 0.05


@pytest.mark.parametrize("carrier_first", [True, False])
def test_a_carrier_and_a_free_robot_swap_places_head_on(carrier_first):
    carrier = Driver("carrier", [-2.5, 0.0, 0.0], (2.5, 0.05), CARRYING, carrying=True)
    free = Driver("free", [2.5, 0.05, math.pi], (-2.5, 0.0), LONE)
    least, arrived = drive([carrier, free] if carrier_first else [free, carrier])
    assert all(t < 60.0 for t in arrived.values()), arrived
    assert least > 0.0


def test_two_carriers_swap_places_head_on():
    a = Driver("a", [-2.5, 0.0, 0.0], (2.5, 0.0), CARRYING, carrying=True)
    b = Driver("b", [2.5, 0.0, math.pi], (-2.5, 0.0), CARRYING, carrying=True)
    least, arrived = drive([a, b])
    assert all(t < 60.0 for t in arrived.values()), arrived
    assert least > 0.0


def test_two_carriers_cross_through_a_gap_between_props():
    # a passage wide enough for one at a time: one waits, the other goes, then the first
    rects = [Rect(0.0, 1.7, 0.0, 0.3, 0.9), Rect(0.0, -1.7, 0.0, 0.3, 0.9)]
    a = Driver("a", [-2.5, 0.0, 0.0], (2.5, 0.0), CARRYING, carrying=True)
    b = Driver("b", [2.5, 0.2, math.pi], (-2.5, 0.2), CARRYING, carrying=True)
    least, arrived = drive([a, b], rects)
    assert all(t < 80.0 for t in arrived.values()), arrived
    assert least > 0.0


@pytest.mark.parametrize("pair_first", [True, False])
def test_a_pair_and_a_lone_robot_pass_each_other(pair_first):
    pair = Driver("pair", [-2.5, 0.0, 0.0], (2.0, 0.0), PAIR, carrying=True)
    lone = Driver("lone", [2.5, 0.3, math.pi], (-2.5, 0.3), LONE)
    least, arrived = drive([pair, lone] if pair_first else [lone, pair])
    assert all(t < 60.0 for t in arrived.values()), arrived
    assert least > 0.0


@pytest.mark.parametrize("free_first", [True, False])
def test_a_free_robot_in_a_carriers_swing_makes_room_for_it(free_first):
    # seed 1, independent trial 3: the carrier must turn right with its prop; the free robot, bound for
    # a park pose where the carrier stands, is in that swing and too close ahead to go on. Each waited
    # for the other until the stall back-offs. Now the carrier has the right of way, the free robot
    # backs out of its swing, and the carrier never waits.
    carrier = Driver("carrier", [0.0, 0.0, 0.0], (-1.5, -2.0), CARRYING, carrying=True)
    free = Driver("free", [-0.58, -0.49, 1.13], (-0.29, 0.06), LONE)
    least, arrived = drive([free, carrier] if free_first else [carrier, free])
    assert all(t < 30.0 for t in arrived.values()), arrived
    assert carrier.waited_s == 0.0 and least > 0.0
