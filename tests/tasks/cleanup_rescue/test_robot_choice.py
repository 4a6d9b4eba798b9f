"""A cleanup trial with a chosen robot per role: the scene is built with it, the environment kept for
reuse is keyed by it, and the result says which robots ran."""

from __future__ import annotations

import numpy as np

from sitrobot.tasks.cleanup_rescue.environments import forget, trial_environment
from sitrobot.tasks.cleanup_rescue.trial import run_trial
from sitrobot.tasks.cleanup_rescue.trial_config import TrialConfig
from sitrobot.world.robots import LONG_ARM


def test_a_trial_with_a_long_arm_for_the_operator_delivers_and_reports_it():
    config = TrialConfig(condition="independent", strategy="max_own", victims=1, hazards=1,
                         robots={"operator": "long_arm"})
    result = run_trial(config, np.random.SeedSequence(3))
    assert result["robots"] == ["wheeled_manipulator", "long_arm"]
    assert result["arrived"] == {"robot": True, "operator": True}, result["failures"]
    assert result["delivered"] == {"victims": 1, "hazards": 1}


def test_the_kept_environment_is_keyed_by_the_robots():
    forget()
    state = np.random.RandomState(0)
    plain = TrialConfig(condition="independent", victims=1, hazards=1)
    long = TrialConfig(condition="independent", victims=1, hazards=1, robots={"operator": "long_arm"})
    _, first = trial_environment(plain, 1, 1, state)
    _, second = trial_environment(long, 1, 1, state)
    _, again = trial_environment(plain, 1, 1, state)
    assert second is not first and again is first
    assert second.scene.robots["operator"].spec is LONG_ARM
    assert first.scene.robots["operator"].spec.name == "wheeled_manipulator"
    forget()


def test_a_spec_chooses_the_robots_per_role(tmp_path):
    import pytest

    from sitrobot.errors import UsageError
    from sitrobot.specs import load_spec

    spec = tmp_path / "long_arm.toml"
    job_text = '[[job]]\nkind = "cleanup"\nparams = {{ trials = 1, robots = {{ operator = "{}" }} }}\n'
    spec.write_text(job_text.format("long_arm"))
    (job,) = load_spec(spec)
    assert job.params["robots"] == {"operator": "long_arm"}
    spec.write_text(job_text.format("tall"))
    with pytest.raises(UsageError, match="unknown robot 'tall'"):
        load_spec(spec)
