"""mink IK on the robot-only model: a handle's grasp pose reached within 1 cm, in IK and in physics."""

import math

import mujoco
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from sitrobot.adapters.prop_io import PropIO
from sitrobot.adapters.robot_io import RobotIO
from sitrobot.skills.grasp import grasp_target, lifted
from sitrobot.skills.ik import rotation_error
from sitrobot.world.scene import build_scene


@pytest.fixture(scope="module")
def parked():
    """A robot placed (set-up, before any trial) so that a light hazard's handle_1 is 0.52 m ahead."""
    scene = build_scene(["hazard_light"], robots=("robot",))
    physics = scene.physics()
    scene.reset(physics, np.random.default_rng(3))
    prop = PropIO(physics, scene.props[0])
    handle = prop.handle_matrix(1)
    outward = handle[:2, 0] / np.linalg.norm(handle[:2, 0])
    base_xy = handle[:2, 3] + 0.52 * outward
    yaw = math.atan2(-outward[1], -outward[0])
    scene.robots["robot"].set_pose(physics, position=(*base_xy, 0.0),
                                        quaternion=(math.cos(yaw / 2), 0, 0, math.sin(yaw / 2)))
    physics.forward()
    return scene, physics, RobotIO(physics, scene.robots["robot"]), prop


def test_ik_solution_puts_the_grasp_site_on_the_handle(parked):
    _, physics, io, prop = parked
    target = grasp_target(prop.handle_matrix(1), io.site_matrix())
    result = io.ik.solve(io.arm_q(), target, io.base_matrix())
    assert result.position_error_m < 0.01 and result.rotation_error_rad < 0.05
    reached = io.ik.site_pose(result.q, io.base_matrix())  # forward kinematics, world frame
    assert np.linalg.norm(reached[:3, 3] - target[:3, 3]) < 0.01
    assert rotation_error(reached[:3, :3], target[:3, :3]) < 0.05


def test_position_actuators_take_the_arm_there_within_1_cm(parked):
    _, physics, io, prop = parked
    handle = prop.handle_matrix(1)
    for dz in (0.12, 0.0):  # pre-grasp above the handle, then down onto it, IK at a 50 ms control rate
        target = lifted(grasp_target(handle, io.site_matrix()), dz)
        for _ in range(30):
            result = io.ik.solve(io.arm_q(), target, io.base_matrix())
            io.command_arm(result.q)
            for _ in range(25):
                physics.step()
    assert np.linalg.norm(io.site_matrix()[:3, 3] - handle[:3, 3]) < 0.01
    assert np.sum(physics.data.warning.number) == 0


def test_a_warm_start_tracks_a_moving_target_in_one_iteration_and_a_still_one_in_none():
    from sitrobot.adapters.robot_io import make_arm_ik
    from sitrobot.world.robot import WheeledManipulator

    robot = WheeledManipulator()
    warm, cold = make_arm_ik(robot), make_arm_ik(robot)
    cold.warm_start = False
    stowed = np.array([0.0, -0.6, 2.4, 1.2, 0.0])
    base = np.eye(4)
    target = warm.site_pose(np.array([0.1, 0.7, 1.1, 1.3, 0.0]))
    first = warm.solve(stowed, target, base)
    assert first.iterations > 1 and first.position_error_m < warm.tol_m
    # the arm lags behind (still stowed): the target met again costs no iteration, same solution
    again = warm.solve(stowed, target, base)
    assert again.iterations == 0
    np.testing.assert_array_equal(again.q, first.q)
    # the target rises 1 cm a control step (a lift): one iteration each, on target, where a solve from
    # the lagging arm values needs more
    for step in range(1, 6):
        raised = lifted(target, 0.01 * step)
        tracked = warm.solve(stowed, raised, base)
        from_arm = cold.solve(stowed, raised, base)
        assert tracked.iterations == 1 and tracked.position_error_m < warm.tol_m
        assert from_arm.iterations > 1
        assert np.linalg.norm(warm.site_pose(tracked.q)[:3, 3] - raised[:3, 3]) < warm.tol_m
    # a target far from the last one is solved from the arm's values, as without a warm start
    far = warm.site_pose(np.array([-0.4, 0.9, 0.9, 1.0, 0.2]))
    np.testing.assert_array_equal(warm.solve(stowed, far, base).q, cold.solve(stowed, far, base).q)


@settings(max_examples=60, deadline=None)
@given(axis=st.tuples(*[st.floats(-1, 1)] * 3).filter(lambda v: np.linalg.norm(v) > 0.1),
       angle=st.floats(0.0, 3.1), start=st.tuples(*[st.floats(-3, 3)] * 3))
def test_rotation_error_is_the_angle_between_two_rotations(axis, angle, start):
    def rodrigues(vector):
        theta = np.linalg.norm(vector)
        if theta == 0:
            return np.eye(3)
        k = np.array(vector) / theta
        skew = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
        return np.eye(3) + np.sin(theta) * skew + (1 - np.cos(theta)) * skew @ skew

    a = rodrigues(start)
    b = a @ rodrigues(np.array(axis) / np.linalg.norm(axis) * angle)
    assert abs(rotation_error(a, b) - angle) < 1e-6
    assert rotation_error(a, a) < 1e-6


@settings(max_examples=200, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), scale=st.sampled_from([1e-6, 1e-3, 1.0, 10.0]))
def test_the_solvers_float_error_checks_are_numpys_bit_for_bit(seed, scale):
    # ArmIK checks its errors on floats; they must be the numbers of the numpy expressions they replaced
    from sitrobot.adapters.robot_io import make_arm_ik
    from sitrobot.skills.ik import _rotation_error_rows
    from sitrobot.world.robot import WheeledManipulator

    ik = _ARM_IK.get("ik") or _ARM_IK.setdefault("ik", make_arm_ik(WheeledManipulator()))
    rng = np.random.default_rng(seed)
    q = ik.configuration.q.copy()
    q[ik.arm_qpos] = rng.uniform(-1.0, 1.0, size=len(ik.arm_qpos))
    ik.configuration.update(q)
    data = ik.configuration.data
    target = rng.normal(size=(4, 4))
    target[:3, 3] = data.site_xpos[ik._site_id] + rng.normal(size=3) * scale
    position_error, rot_error = ik._errors(target.ravel().tolist())
    offset = data.site_xpos[ik._site_id] - target[:3, 3]
    assert position_error == math.sqrt(float(offset @ offset))
    assert rot_error == rotation_error(data.site_xmat[ik._site_id].reshape(3, 3), target[:3, :3])
    other = rng.normal(size=(4, 4))
    assert (_rotation_error_rows(other[:3, :3].ravel().tolist(), target.ravel().tolist())
            == rotation_error(other[:3, :3], target[:3, :3]))


_ARM_IK: dict = {}


@settings(max_examples=50, deadline=None)
@given(axis=st.tuples(st.floats(-1, 1), st.floats(-1, 1), st.floats(-1, 1)).filter(
           lambda a: np.linalg.norm(a) > 1e-3),
       angle=st.floats(-np.pi, np.pi),
       position=st.tuples(st.floats(-2, 2), st.floats(-2, 2), st.floats(-2, 2)))
def test_se3_from_matrix_is_minks_bit_for_bit(axis, angle, position):
    import mink

    from sitrobot.skills.ik import pose_matrix, se3_from_matrix

    rotation = np.empty(4)
    mujoco.mju_axisAngle2Quat(rotation, np.asarray(axis, dtype=float) / np.linalg.norm(axis), angle)
    matrix = np.empty(9)
    mujoco.mju_quat2Mat(matrix, rotation)
    transform = pose_matrix(np.asarray(position), matrix)
    assert np.array_equal(se3_from_matrix(transform).wxyz_xyz, mink.SE3.from_matrix(transform).wxyz_xyz)


_ARM_CASES = st.tuples(st.integers(0, 2**32 - 1), st.floats(-0.2, 0.7), st.floats(-0.5, 0.5),
                       st.floats(0.0, 0.9))


@settings(max_examples=60, deadline=None)
@given(_ARM_CASES)
def test_the_arm_qp_is_the_problem_mink_solves(case):
    """The arm-only model's QP (`ArmIK._arm_velocity`) gives mink.solve_ik's velocity for the same frame
    and posture tasks under the joint limits, at any arm values and target pose."""
    import mink
    from scipy.spatial.transform import Rotation

    from sitrobot.adapters.robot_io import make_arm_ik
    from sitrobot.world.robot import WheeledManipulator

    seed, x, y, z = case
    ik = make_arm_ik(WheeledManipulator())
    assert ik._arm_qp and ik.model.nv == 5
    rng = np.random.default_rng(seed)
    ik.configuration.update(rng.uniform(ik.model.jnt_range[:, 0], ik.model.jnt_range[:, 1]))
    target = np.eye(4)
    target[:3, :3] = Rotation.random(random_state=seed).as_matrix()
    target[:3, 3] = (x, y, z)
    ik.frame_task.set_target(mink.SE3.from_matrix(target))
    ours = ik._arm_velocity()
    minks = mink.solve_ik(ik.configuration, ik.tasks, ik.dt, "daqp", ik.damping, limits=ik.limits)
    assert np.allclose(ours, minks, rtol=1e-9, atol=1e-9)


def test_the_arm_model_keeps_the_grasp_site_where_the_whole_robot_has_it():
    """The same arm values put the grasp site at the same pose in the arm-only model (5 DoFs, base
    fixed) as in the robot-only model with a free base at the origin; both IKs solve alike."""
    from sitrobot.adapters.robot_io import arm_model, robot_only_model
    from sitrobot.skills.ik import ArmIK
    from sitrobot.world.robot import WheeledManipulator

    robot = WheeledManipulator()
    spec = robot.spec
    arm, whole = arm_model(robot), robot_only_model(robot)
    assert arm.nv == len(spec.arm_joints) and whole.nv > arm.nv
    iks = [ArmIK(model, spec.grasp_site, spec.arm_joints, spec.base_body, posture=spec.ik_posture)
           for model in (arm, whole)]
    rng = np.random.default_rng(7)
    base = np.eye(4)
    base[:3, 3] = (1.0, -2.0, 0.0)
    for _ in range(20):
        q = rng.uniform(arm.jnt_range[:, 0], arm.jnt_range[:, 1])
        poses = [ik.site_pose(q, base) for ik in iks]
        assert np.allclose(poses[0], poses[1], atol=1e-12)
    target = iks[1].site_pose(np.array(spec.ik_posture) + 0.2, base)
    solved = [ik.solve(np.array(spec.ik_posture), target, base) for ik in iks]
    assert np.allclose(solved[0].q, solved[1].q, atol=1e-9)
    assert solved[0].iterations == solved[1].iterations
