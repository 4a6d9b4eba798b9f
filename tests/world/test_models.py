"""Every MJCF model compiles and steps 1 s under random controls without a MuJoCo warning
(MuJoCo Menagerie's model test), and the full scene does too; 20 s of random controls do not sink the
robot's arm into its own base (self-contact penetration <= 5 mm)."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from sitrobot.world.assets import models_dir
from sitrobot.world.scene import build_scene, warning_count

MODELS_DIR = models_dir()
MODEL_FILES = sorted(str(p.relative_to(MODELS_DIR)) for p in MODELS_DIR.glob("*/*.xml"))


def _random_controls(model: mujoco.MjModel, data: mujoco.MjData, seconds: float, seed: int) -> float:
    """Step under controls drawn anew every 0.1 s; returns the deepest penetration [m] of a contact
    between two bodies that are not the world (in a robot-only scene: the robot's self-contacts)."""
    rng = np.random.default_rng(seed)
    low, high = model.actuator_ctrlrange[:, 0], model.actuator_ctrlrange[:, 1]
    steps_per_change = int(0.1 / model.opt.timestep)
    deepest = 0.0
    for step in range(int(seconds / model.opt.timestep)):
        if model.nu and step % steps_per_change == 0:
            data.ctrl[:] = rng.uniform(low, high)
        mujoco.mj_step(model, data)
        if data.ncon:
            geoms = data.contact.geom[: data.ncon]
            off_world = (model.geom_bodyid[geoms[:, 0]] != 0) & (model.geom_bodyid[geoms[:, 1]] != 0)
            if off_world.any():
                deepest = max(deepest, float(-data.contact.dist[: data.ncon][off_world].min()))
    return deepest


def test_all_models_are_found():
    assert {"wheeled_manipulator/wheeled_manipulator.xml", "arena/arena.xml", "victim/victim_heavy.xml",
            "hazard/hazard_light.xml"} <= set(MODEL_FILES)


@pytest.mark.parametrize("path", MODEL_FILES)
def test_model_steps_under_random_controls_without_warnings(path):
    model = mujoco.MjModel.from_xml_path(str(MODELS_DIR / path))
    data = mujoco.MjData(model)
    if model.nkey:
        mujoco.mj_resetDataKeyframe(model, data, model.key("home").id)
    if "scene" in path or "arena" in path:  # the files that set the physics options
        assert model.opt.cone == mujoco.mjtCone.mjCONE_ELLIPTIC and model.opt.impratio == pytest.approx(10.0)
    _random_controls(model, data, 1.0, seed=len(path))
    assert np.all(np.isfinite(data.qpos))
    raised = [mujoco.mjtWarning(i).name for i in np.flatnonzero(data.warning.number)]
    assert not raised, raised


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_the_arm_does_not_sink_into_its_own_base_under_20_s_of_random_controls(seed):
    """The arm's links and pads against the chassis, wheels and casters (explicit pairs with a margin,
    models/wheeled_manipulator/README.md): without them a pad went 11-15 mm into the chassis."""
    model = mujoco.MjModel.from_xml_path(str(MODELS_DIR / "wheeled_manipulator/scene.xml"))
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key("home").id)
    assert _random_controls(model, data, 20.0, seed=seed) <= 0.005
    assert not data.warning.number.any()


def test_full_scene_steps_under_random_controls_without_warnings():
    scene = build_scene()
    physics = scene.physics()
    scene.reset(physics, np.random.RandomState(3))
    assert physics.model.opt.cone == mujoco.mjtCone.mjCONE_ELLIPTIC
    assert physics.model.opt.impratio == pytest.approx(10.0)
    # "auto" would pick sparse Jacobians for 102 dofs; every stored figure is dense's (arena.xml)
    assert physics.model.opt.jacobian == mujoco.mjtJacobian.mjJAC_DENSE
    _random_controls(physics.model.ptr, physics.data.ptr, 1.0, seed=3)
    assert np.all(np.isfinite(physics.data.qpos))
    assert warning_count(physics) == 0


def test_resting_objects_drift_less_than_2_mm_over_20_s():
    scene = build_scene()
    physics = scene.physics()
    scene.reset(physics, np.random.RandomState(11))
    while physics.data.time < 0.5:  # settle into the floor's soft contact first
        physics.step()
    start = np.array([p.position(physics) for p in scene.props])
    while physics.data.time < 20.5:
        physics.step()
    drift = np.linalg.norm(np.array([p.position(physics) for p in scene.props]) - start, axis=1)
    assert drift.max() < 0.002
    assert warning_count(physics) == 0


def test_same_seed_same_trajectory():
    """robosuite's determinism check: two scenes from one seed and one control sequence stay equal."""
    states = []
    for _ in range(2):
        scene = build_scene({"victim_light": 2, "hazard_heavy": 2})
        physics = scene.physics()
        scene.reset(physics, np.random.RandomState(21))
        _random_controls(physics.model.ptr, physics.data.ptr, 0.5, seed=21)
        states.append(physics.data.qpos.copy())
    np.testing.assert_array_equal(states[0], states[1])
