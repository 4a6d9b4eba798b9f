"""DataViews: live views of MjData and the per-step contact table the grasp checks read."""

import numpy as np

from sitrobot.adapters.views import DataViews
from sitrobot.world.scene import build_scene


def _pairs(physics) -> set[frozenset[int]]:
    contact = physics.data.contact
    return {frozenset((int(a), int(b))) for a, b in zip(contact.geom1, contact.geom2, strict=True)}


def test_views_follow_the_physics_and_the_contact_table_is_rebuilt_after_each_step():
    scene = build_scene(["hazard_light", "victim_heavy"], robots=("robot",))
    physics = scene.physics()
    scene.reset(physics, np.random.default_rng(5))
    views = DataViews(physics)
    seen_changes = 0
    previous = None
    for _ in range(40):  # the props settle onto the floor: contacts appear and change
        physics.step(5)
        np.testing.assert_array_equal(views.xpos, physics.data.xpos)  # views, not copies
        table = views.touching()
        pairs = {frozenset((a, b)) for a, others in table.items() for b in others}
        assert pairs == _pairs(physics)
        assert all(a in table.get(b, ()) for a, others in table.items() for b in others)  # symmetric
        assert views.touching() is table  # the same step: the same table
        assert {frozenset(p) for p in views.contact_pairs()} == _pairs(physics)
        assert views.contact_pairs() is views.contact_pairs()
        seen_changes += previous is not None and pairs != previous
        previous = pairs
    assert physics.data.ncon > 0 and seen_changes > 0
    geoms = np.array([3, 1, 3])
    assert views.geom_set(geoms) == {1, 3} and views.geom_set(geoms) is views.geom_set(geoms.copy())


def test_geom_ids_are_the_bound_geoms_kept_per_compiled_model():
    from sitrobot.adapters.views import geom_ids

    scene = build_scene(["hazard_light"], robots=("robot",))
    robot, prop = scene.robots["robot"], scene.props[0]
    first, second = scene.physics(), scene.physics()  # two compilations of the same MJCF
    for element in (robot.mjcf_model, robot.gripper_body, prop.mjcf_model):
        ids = geom_ids(first, element)
        expected = np.array(first.bind(element.find_all("geom")).element_id, dtype=int).ravel()
        np.testing.assert_array_equal(ids, expected)
        assert geom_ids(first, element) is ids and not ids.flags.writeable  # kept for this model
        assert geom_ids(second, element) is not ids  # a new model resolves them afresh
        np.testing.assert_array_equal(geom_ids(second, element), expected)


def test_supported_and_pad_contacts_read_the_contact_pairs_as_the_table_says():
    from sitrobot.adapters.prop_io import PropIO
    from sitrobot.adapters.robot_io import RobotIO

    scene = build_scene(["hazard_light", "victim_heavy"], robots=("robot",))
    physics = scene.physics()
    scene.reset(physics, np.random.default_rng(5))
    views = DataViews(physics)
    props = [PropIO(physics, prop, views) for prop in scene.props]
    io = RobotIO(physics, scene.robots["robot"], views)
    floor = np.array([physics.model.name2id("floor", "geom")])
    floor.flags.writeable = False
    answers = set()
    for _ in range(30):  # the props settle onto the floor
        physics.step(5)
        table = views.touching()
        for prop in props:
            mine = set(prop.geoms.tolist())
            for holders in (io.gripper_geoms, floor):
                expected = any(other not in mine and other not in set(holders.tolist())
                               for geom in mine for other in table.get(geom, ()))
                assert prop.supported(holders) == expected
                answers.add(expected)
        for wanted in (floor, *(prop.geoms for prop in props)):
            expected = tuple(any(g in set(wanted.tolist()) for g in table.get(int(pad), ()))
                             for pad in io.pad_geoms)
            assert io.pad_contacts(wanted) == expected
    assert answers == {True, False}  # a prop on the floor is supported, unless the floor is what holds it
