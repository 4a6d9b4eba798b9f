"""The Beta posterior over deliveries: learned outcome matrices, their samples, updates and files."""

import json
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from sitrobot.situation import (
    ACTIONS,
    CONDITIONS,
    TARGET_CLASS,
    Deliveries,
    DeliveryPosterior,
    decide,
    figure1,
    location_distribution,
)
from sitrobot.situation import learned as learned_module

CLASS = TARGET_CLASS


def trial(condition, robot_action, partner_action, delivered_robot, delivered_partner, tag):
    """A trial's record: each robot sent for one object of its action's class; a joint carry when both
    take the same action in the dependent condition (one object, both robots sent for it)."""
    joint = condition == "dependent" and robot_action == partner_action
    mine = (f"{CLASS[robot_action]}_{tag}_r", CLASS[robot_action])
    theirs = mine if joint else (f"{CLASS[partner_action]}_{tag}_p", CLASS[partner_action])
    done = [mine[0]] * delivered_robot + [theirs[0]] * delivered_partner
    return Deliveries.from_trial(condition, robot_action, partner_action,
                                 {"autonomous": [mine], "teleoperated": [theirs]}, done)


def test_the_robots_prior_is_jeffreys():
    # the reference prior of a Bernoulli rate (the module docstring and docs/learning.md say why)
    assert learned_module.DEFAULT_PRIOR == "jeffreys"
    assert learned_module.PRIORS == {"jeffreys": (0.5, 0.5), "uniform": (1.0, 1.0)}
    assert DeliveryPosterior().prior == (0.5, 0.5)
    # one pseudo-observation, not two: after n failures the mean is 1/(2n + 2), the uniform's 1/(n + 2)
    jeffreys, uniform = DeliveryPosterior(), DeliveryPosterior(learned_module.PRIORS["uniform"])
    for n in range(10):
        for model in (jeffreys, uniform):
            model.update(trial("dependent", "cleanup", "rescue", 0, 0, n))
    cell = (CONDITIONS.index("dependent"), 0, 1)
    np.testing.assert_allclose(jeffreys.mean()[cell], [1 / 22, 1 / 22])
    np.testing.assert_allclose(uniform.mean()[cell], [1 / 12, 1 / 12])


def test_the_prior_knows_nothing_of_figure_1s_dependence():
    model = DeliveryPosterior()
    assert (model.a == 0.5).all() and (model.b == 0.5).all() and model.trials.sum() == 0
    independent, dependent = (model.mean_matrix(c, victims=4, hazards=2) for c in CONDITIONS)
    assert independent == dependent  # both conditions look alike before any experience
    assert independent.robot.tolist() == [[1.0, 1.0], [1.0, 1.0]]  # H * 1 * 0.5 and V * 0.5 * 0.5
    assert independent.human.tolist() == [[0.5, 2.0], [0.5, 2.0]]
    source = Path(learned_module.__file__).read_text()
    assert "_DELIVERS" not in source and "figure1(" not in source


def test_certain_figure_1_deliveries_give_the_figure_1_matrices():
    # a posterior concentrated on Figure 1's pattern: every pair delivers (independent), only matching
    # actions do (dependent); the mean matrix then approaches the Figure 1 matrix
    model = DeliveryPosterior()
    for n in range(300):
        for condition in CONDITIONS:
            for i in ACTIONS:
                for j in ACTIONS:
                    ok = condition == "independent" or i == j
                    model.update(trial(condition, i, j, ok, ok and not (condition == "dependent"), n))
    for condition in CONDITIONS:
        for v, h in ((1, 1), (4, 2), (6, 5)):
            np.testing.assert_allclose(model.mean_matrix(condition, v, h).robot,
                                       figure1(condition, v, h).robot, atol=0.03 * max(v, h))
            np.testing.assert_allclose(model.mean_matrix(condition, v, h).human,
                                       figure1(condition, v, h).human, atol=0.03 * max(v, h))
    assert (model.trials == 300).all()


def test_an_update_counts_each_object_once_and_by_its_class():
    model = DeliveryPosterior()
    model.update(trial("dependent", "rescue", "rescue", 1, 0, "a"))  # a joint carry: one victim
    c, r, v = CONDITIONS.index("dependent"), ACTIONS.index("rescue"), 1
    assert model.a[c, r, r, v] == 1.5 and model.b[c, r, r, v] == 0.5 and model.trials[c, r, r] == 1
    model.update(trial("dependent", "cleanup", "rescue", 0, 1, "b"))  # hazard failed, victim delivered
    cl = ACTIONS.index("cleanup")
    assert (model.a[c, cl, r], model.b[c, cl, r]) == (pytest.approx([0.5, 1.5]), pytest.approx([1.5, 0.5]))
    assert model.a.sum() + model.b.sum() == model.a.size + 3


@pytest.mark.parametrize("build, message", [
    (lambda: Deliveries.from_trial("dependent", "cleanup", "cleanup", {"a": [("x", "hazard")],
                                                                        "b": [("x", "victim")]}, []),
     "object 'x' is a hazard for one robot and a victim for 'b'"),
    (lambda: Deliveries.from_trial("dependent", "cleanup", "cleanup", {"a": [("x", "hazard")]}, ["y"]),
     "delivered object(s) 'y' no robot was sent for"),
])
def test_inconsistent_trial_records_are_refused(build, message):
    with pytest.raises(ValueError) as error:
        build()
    assert message in str(error.value)


@pytest.mark.parametrize("deliveries, message", [
    (Deliveries("sunny", "cleanup", "rescue", ()),
     "unknown condition 'sunny'; known: independent, dependent"),
    (Deliveries("dependent", "dance", "rescue", ()), "unknown robot action 'dance'; known: cleanup, rescue"),
    (Deliveries("dependent", "cleanup", "cleanup", (("v0", "victim", True),)),
     "object 'v0' is a victim, but neither cleanup nor cleanup sends a robot for a victim"),
    (Deliveries("dependent", "cleanup", "rescue", (("d0", "debris", True),)),
     "unknown object class 'debris'; known: hazard, victim"),
])
def test_updates_that_do_not_fit_the_actions_are_refused(deliveries, message):
    model = DeliveryPosterior()
    with pytest.raises(ValueError) as error:
        model.update(deliveries)
    assert message in str(error.value)
    assert (model.a == 0.5).all() and (model.b == 0.5).all()  # nothing half-counted


@settings(max_examples=30, deadline=None)
@given(st.integers(0, 2**32 - 1), st.sampled_from(CONDITIONS), st.integers(0, 6), st.integers(0, 6))
def test_samples_are_seeded_bounded_and_centred_on_the_mean(seed, condition, victims, hazards):
    model = DeliveryPosterior()
    rng = np.random.default_rng(seed)
    for k in range(20):
        i, j = ACTIONS[rng.integers(2)], ACTIONS[rng.integers(2)]
        model.update(trial(condition, i, j, int(rng.random() < 0.7), int(rng.random() < 0.4), k))
    robot, human = model.sample_matrices(condition, victims, hazards, 4000, seed)
    again = model.sample_matrices(condition, victims, hazards, 4000, np.random.SeedSequence(seed))
    np.testing.assert_array_equal(robot, again[0])
    assert robot.shape == human.shape == (4000, 2, 2)
    top_r = np.array([[hazards, hazards], [victims / 2, victims / 2]])
    top_h = np.array([[hazards / 2, victims], [hazards / 2, victims]])
    assert (robot >= 0).all() and (robot <= top_r).all() and (human >= 0).all() and (human <= top_h).all()
    mean = model.mean_matrix(condition, victims, hazards)
    np.testing.assert_allclose(robot.mean(axis=0), mean.robot, atol=0.05 * max(1, victims, hazards))
    np.testing.assert_allclose(human.mean(axis=0), mean.human, atol=0.05 * max(1, victims, hazards))


def test_learning_from_deliveries_finds_the_dependence_and_the_areas():
    # deliveries as the physics gives them: light objects always arrive (independent); in the dependent
    # condition a lone robot cannot lift, a pair on the same object can. (V, H) near alpha_R = 0.75 (e.g.
    # V = 2, H = 5: 0.765) need this many objects per pair before their most probable area settles.
    model = DeliveryPosterior()
    for k in range(40):
        for i in ACTIONS:
            for j in ACTIONS:
                model.update(trial("independent", i, j, 1, 1, k))
                model.update(trial("dependent", i, j, int(i == j), 0, k))
    for condition in CONDITIONS:
        agree = 0
        for v in range(1, 7):
            for h in range(1, 7):
                robot, human = model.sample_matrices(condition, v, h, 300, 10 * v + h)
                dist = location_distribution(robot, human)
                given = decide(figure1(condition, v, h)).area
                agree += dist.area_names[int(dist.most_probable_area)] == given
        assert agree >= 35, (condition, agree)  # of 36


def test_json_round_trip_and_file(tmp_path):
    model = DeliveryPosterior(prior=(1.0, 1.0))
    model.update(trial("dependent", "cleanup", "rescue", 1, 0, "x"))
    again = DeliveryPosterior.from_json(model.to_json())
    np.testing.assert_array_equal(again.a, model.a)
    np.testing.assert_array_equal(again.b, model.b)
    np.testing.assert_array_equal(again.trials, model.trials)
    path = model.save(tmp_path / "posterior.json")
    loaded = DeliveryPosterior.load(path)
    assert loaded.to_dict() == model.to_dict() and json.loads(path.read_text())["version"] == 1
    assert [p.name for p in tmp_path.iterdir()] == ["posterior.json"]  # no temporary file left


def test_bad_posterior_files_are_named(tmp_path):
    good = DeliveryPosterior().to_dict()
    cases = [
        ("{", "is not valid JSON"),
        (json.dumps({"format": "other"}), 'not a delivery posterior (expected "format": '),
        (json.dumps({**good, "version": 7}), "version 7 is not 1"),
        (json.dumps({**good, "cells": good["cells"][:-1]}), "needs each of the 16 cells once, got 15 cells"),
        (json.dumps({**good, "cells": [{**good["cells"][0], "a": -1}] + good["cells"][1:]}),
         "cell 0: a and b must be finite numbers > 0, got -1 and 0.5"),
        (json.dumps({**good, "cells": [{**good["cells"][0], "class": "rubble"}] + good["cells"][1:]}),
         "cell 0: unknown object class 'rubble'"),
        (json.dumps({**good, "prior": [0, 1]}), "a Beta prior needs two finite numbers > 0"),
    ]
    for text, message in cases:
        path = tmp_path / "p.json"
        path.write_text(text)
        with pytest.raises(ValueError) as error:
            DeliveryPosterior.load(path)
        assert message in str(error.value) and str(path) in str(error.value)
        assert "\n" not in str(error.value)
    with pytest.raises(ValueError, match="cannot read the delivery posterior .*missing.json"):
        DeliveryPosterior.load(tmp_path / "missing.json")
    with pytest.raises(ValueError, match="the number of samples must be an integer >= 1, got 0"):
        DeliveryPosterior().sample(0, 1)
