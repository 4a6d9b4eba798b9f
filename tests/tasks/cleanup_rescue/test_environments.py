"""One trial environment per condition and time limit per thread, reused; closed ones rebuilt."""

from __future__ import annotations

import gc
import threading

import numpy as np

from sitrobot.tasks.cleanup_rescue import environments
from sitrobot.tasks.cleanup_rescue.trial import make_environment
from sitrobot.tasks.cleanup_rescue.trial_config import MAX_PER_KIND, TrialConfig

LIGHT = TrialConfig(condition="independent", strategy="max_own", time_limit_s=1.0)
HEAVY = TrialConfig(condition="dependent", strategy="situation", time_limit_s=1.0)


def test_trials_of_a_condition_share_one_environment_with_every_slot():
    environments.forget()
    first, task = make_environment(LIGHT, np.random.SeedSequence(1), reuse=True)
    again, same_task = make_environment(TrialConfig(condition="independent", strategy="situation",
                                                    time_limit_s=1.0), np.random.SeedSequence(2), reuse=True)
    assert again is first and same_task is task and task.config.strategy == "situation"
    assert len(task.scene.slots) == 2 * MAX_PER_KIND
    heavy, _ = make_environment(HEAVY, np.random.SeedSequence(1), reuse=True)
    longer, _ = make_environment(TrialConfig(time_limit_s=2.0), np.random.SeedSequence(1), reuse=True)
    fresh, _ = make_environment(LIGHT, np.random.SeedSequence(1))
    assert len({id(first), id(heavy), id(longer), id(fresh)}) == 4


def test_a_reused_environment_is_reseeded_and_a_closed_one_rebuilt():
    environments.forget()
    env, _ = make_environment(LIGHT, np.random.SeedSequence(5), reuse=True)
    env.reset()
    placed = env.physics.data.qpos.copy()
    make_environment(LIGHT, np.random.SeedSequence(6), reuse=True)[0].reset()  # another trial between
    again, _ = make_environment(LIGHT, np.random.SeedSequence(5), reuse=True)
    again.reset()
    np.testing.assert_array_equal(again.physics.data.qpos, placed)
    again.close()
    rebuilt, _ = make_environment(LIGHT, np.random.SeedSequence(5), reuse=True)
    assert rebuilt is not again and not rebuilt.closed
    rebuilt.reset()
    np.testing.assert_array_equal(rebuilt.physics.data.qpos, placed)


def test_each_thread_keeps_its_own_environment():
    """Two threads running trials at once (a Dask worker's threads) never share a scene."""
    environments.forget()
    mine, _ = make_environment(LIGHT, np.random.SeedSequence(1), reuse=True)
    theirs: list = []

    def other() -> None:
        theirs.append(make_environment(LIGHT, np.random.SeedSequence(1), reuse=True)[0])
        theirs.append(make_environment(LIGHT, np.random.SeedSequence(2), reuse=True)[0])

    thread = threading.Thread(target=other)
    thread.start()
    thread.join()
    assert theirs[0] is not mine and theirs[1] is theirs[0]
    assert make_environment(LIGHT, np.random.SeedSequence(3), reuse=True)[0] is mine


def test_a_physics_only_environment_is_kept_apart_and_camera_perception_keeps_the_paint():
    environments.forget()
    drawn, _ = make_environment(LIGHT, np.random.SeedSequence(1), reuse=True)
    physics_only, _ = make_environment(LIGHT, np.random.SeedSequence(1), reuse=True, visuals=False)
    assert physics_only is not drawn and physics_only.physics.model.ngeom < drawn.physics.model.ngeom
    assert make_environment(LIGHT, np.random.SeedSequence(2), reuse=True, visuals=False)[0] is physics_only
    camera = TrialConfig(condition="independent", strategy="max_own", time_limit_s=1.0, perception="camera")
    seen, _ = make_environment(camera, np.random.SeedSequence(1), reuse=True, visuals=False)
    assert seen.physics.model.ngeom == drawn.physics.model.ngeom  # its segmentation render needs them


def test_a_trial_keeps_the_paint_only_for_what_may_render_it():
    from sitrobot.tasks.cleanup_rescue.trial import run_trial

    class Reader:  # reads the state only
        renders = False

        def capture(self, physics, overlay) -> None:
            self.ngeom = physics.model.ngeom

    class Camera:  # may render (no `renders` said)
        def capture(self, physics, overlay) -> None:
            self.ngeom = physics.model.ngeom

    reader, camera = Reader(), Camera()
    a = run_trial(LIGHT, 1, reader)
    b = run_trial(LIGHT, 1, camera)
    assert reader.ngeom < camera.ngeom
    assert {**a, "wall_time_s": 0} == {**b, "wall_time_s": 0}


def test_a_kept_environment_is_frozen_once_at_its_first_reuse_and_forget_unfreezes_it():
    """What a kept environment holds is left out of later full garbage collections (`gc.freeze`)."""
    environments.forget()
    assert gc.get_freeze_count() == 0
    env, _ = make_environment(LIGHT, np.random.SeedSequence(1), reuse=True)
    assert gc.get_freeze_count() == 0  # built; its first trial has not run
    again, _ = make_environment(LIGHT, np.random.SeedSequence(2), reuse=True)
    assert again is env and gc.get_freeze_count() > 10_000
    assert not any(o is env for o in gc.get_objects())  # frozen objects are out of the collector's lists
    made_since: list = []
    make_environment(LIGHT, np.random.SeedSequence(3), reuse=True)
    assert any(o is made_since for o in gc.get_objects())  # once per environment, not at every trial
    environments.forget()
    assert gc.get_freeze_count() == 0
    assert any(o is env for o in gc.get_objects())
