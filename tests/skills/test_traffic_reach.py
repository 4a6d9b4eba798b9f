"""`traffic.beyond_reach`: a robot it calls too far away changes none of the rules' answers."""

import math

from hypothesis import given, settings
from hypothesis import strategies as st

from sitrobot.skills import traffic
from sitrobot.skills.traffic import Mover, TrafficRules

RULES = TrafficRules()


@st.composite
def movers(draw, name: str) -> Mover:
    """A robot anywhere in a 6 m square, moving or turning, maybe carrying a prop beside or ahead of it."""
    x, y = draw(st.floats(-3, 3)), draw(st.floats(-3, 3))
    yaw = draw(st.floats(-math.pi, math.pi))
    discs = [(x, y, draw(st.floats(0.2, 0.4)))]
    carrying = draw(st.booleans())
    if carrying:
        arm, bearing = draw(st.floats(0.3, 1.0)), draw(st.floats(-math.pi, math.pi))
        discs.append((x + arm * math.cos(bearing), y + arm * math.sin(bearing), draw(st.floats(0.1, 0.6))))
    partners = frozenset(draw(st.sampled_from([(), ("a",), ("b",), ("c",)])))
    return Mover(name, (x, y, yaw), draw(st.floats(-0.8, 0.8)), tuple(discs), carrying, partners - {name},
                 draw(st.floats(-2.0, 2.0)))


@settings(max_examples=400, deadline=None)
@given(me=movers("a"), second=movers("b"), third=movers("c"), v=st.floats(-0.8, 0.8),
       omega=st.floats(-2.0, 2.0), arc=st.floats(0.1, 3.0))
def test_robots_beyond_reach_change_no_rule(me, second, third, v, omega, arc):
    everyone = [me, second, third]
    def far(m: Mover) -> bool:
        return traffic.beyond_reach(me, m.pose[:2], traffic.reach_m(m.pose, m.footprint), RULES)

    near = [m for m in everyone if m is me or not far(m)]
    ranked_all, ranked_near = traffic.right_of_way(everyone), traffic.right_of_way(near)
    assert traffic.must_wait(me, ranked_all, RULES) == traffic.must_wait(me, ranked_near, RULES)
    assert traffic.must_give_way(me, ranked_all, RULES) == traffic.must_give_way(me, ranked_near, RULES)
    if me.carrying:
        others_all = [m for m in everyone if m is not me]
        others_near = [m for m in near if m is not me]
        assert (traffic.sweep_blocked(me, me.footprint[1], v, omega, others_all, RULES, arc)
                == traffic.sweep_blocked(me, me.footprint[1], v, omega, others_near, RULES, arc))


def test_a_robot_just_beyond_the_widest_gap_is_beyond_reach_and_one_inside_it_is_not():
    me = Mover("a", (0.0, 0.0, 0.0), 0.5, ((0.0, 0.0, 0.3),))
    widest = traffic.interaction_range_m(RULES)
    assert traffic.beyond_reach(me, (0.3 + 0.3 + widest + 1e-3, 0.0), 0.3, RULES)
    assert not traffic.beyond_reach(me, (0.3 + 0.3 + widest - 1e-3, 0.0), 0.3, RULES)
    # a prop it carries widens its reach
    carrier = Mover("a", (0.0, 0.0, 0.0), 0.5, ((0.0, 0.0, 0.3), (0.8, 0.0, 0.4)), True)
    assert not traffic.beyond_reach(carrier, (0.3 + 0.3 + widest + 1e-3, 0.0), 0.3, RULES)
