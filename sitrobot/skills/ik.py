"""Arm inverse kinematics with mink on a model of the robot's arm alone.

The full scene (two robots, a dozen free objects) has ~150 DoFs; a differential IK solve on it costs
~3x one on the robot alone. So each robot gets its own small `MjModel` compiled from the robot's MJCF
(`sitrobot.adapters.robot_io.arm_model`: only the arm joints left, the base fixed at the origin). Before
each solve the arm's joint values are copied from the scene, the target is moved from the world frame
into the robot's base frame, and mink solves a FrameTask on the grasp site plus a PostureTask, under
joint limits. `ArmIK` also takes a model with more DoFs (a free base, wheels, fingers): every DoF that
is not an arm joint is then frozen by a DofFreezingTask constraint, as in mink's mobile-manipulator
examples, which gives the same solution at a higher cost. The solution is meant to be sent as
position-actuator targets.
"""

from __future__ import annotations

import ctypes
import logging
import math
from collections.abc import Sequence
from dataclasses import dataclass

import daqp
import mink
import mujoco
import numpy as np

from sitrobot.errors import SitrobotError

_BOTTOM_ROW = np.array([0.0, 0.0, 0.0, 1.0])  # of every homogeneous transform
_C_INT = np.dtype(ctypes.c_int)  # DAQP's constraint senses (resolving a ctypes type costs ~5 us a call)
# mink's check of the joint limits, with safety_break False, only logs at DEBUG on this logger
_MINK_LOG = logging.getLogger("mink")


def se3_from_matrix(transform: np.ndarray) -> mink.SE3:
    """`mink.SE3.from_matrix(transform)` built in one step: the same quaternion (MuJoCo's
    mju_mat2Quat of the rotation) and translation, without mink's intermediate SO3 and checks."""
    wxyz_xyz = np.empty(7)
    mujoco.mju_mat2Quat(wxyz_xyz[:4], transform[:3, :3].ravel())
    wxyz_xyz[4:] = transform[:3, 3]
    return mink.SE3(wxyz_xyz=wxyz_xyz)


def pose_matrix(position: np.ndarray, rotation: np.ndarray) -> np.ndarray:
    """4x4 homogeneous transform from a position (3,) [m] and a rotation matrix (3, 3) or (9,)."""
    transform = np.empty((4, 4))
    transform[:3, :3] = rotation.reshape(3, 3)
    transform[:3, 3] = position
    transform[3] = _BOTTOM_ROW
    return transform


def invert(transform: np.ndarray) -> np.ndarray:
    """Inverse of a rigid 4x4 transform."""
    out = np.empty((4, 4))
    rotation = transform[:3, :3]
    out[:3, :3] = rotation.T
    out[:3, 3] = -rotation.T @ transform[:3, 3]
    out[3] = _BOTTOM_ROW
    return out


def rotation_error(a: np.ndarray, b: np.ndarray) -> float:
    """Angle [rad] of the rotation between rotation matrices `a` and `b`."""
    cos = (float(np.vdot(a, b)) - 1.0) / 2.0  # trace(a.T @ b) is the sum of the elementwise products
    return math.acos(min(max(cos, -1.0), 1.0))


def _rotation_error_rows(a: Sequence[float], b: Sequence[float]) -> float:
    """`rotation_error` of a rotation given as its 9 floats row by row (`a`, an MjData xmat row) and one
    given as the 16 floats of a 4x4 transform row by row (`b`): the same products summed in the same
    order as numpy's `vdot` of the two 3x3 matrices, so the same angle bit for bit (without numpy's
    per-call cost, which an IK solve pays several times)."""
    dot = (a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[4] + a[4] * b[5] + a[5] * b[6]
           + a[6] * b[8] + a[7] * b[9] + a[8] * b[10])
    cos = (dot - 1.0) / 2.0
    return math.acos(min(max(cos, -1.0), 1.0))


@dataclass(frozen=True)
class IKResult:
    """A solve's arm joint values [rad or m], remaining errors [m], [rad] and iterations used."""

    q: np.ndarray
    position_error_m: float
    rotation_error_rad: float
    iterations: int


class ArmIK:
    """mink IK for one arm on the arm's own model (or a robot-only one, see the module doc).

    Args:
        model: the robot's arm (or the whole robot) compiled from its MJCF; the body `base_body`
            stands for the base.
        site: the grasp site's name in `model`.
        arm_joints: names of the joints IK may move, in the order of the returned `q`.
        base_body: name of the body whose world pose the caller passes as the base pose.
        posture: preferred arm joint values (same order), pulled toward with `posture_cost`.
        dt: integration step of one IK iteration [s]; with gain 1 a task error shrinks ~fully per step.
        max_iterations / tol_m / tol_rad: a solve stops when both errors are below the tolerances.
        warm_start / warm_start_m: start from the previous solution when the target moved less than
            `warm_start_m` [m] since (see `solve`).
        orientation_cost: 0 ignores the grasp site's orientation (a 4-DoF arm cannot reach every pose).
    """

    def __init__(
        self,
        model: mujoco.MjModel,
        site: str,
        arm_joints: Sequence[str],
        base_body: str,
        posture: Sequence[float] | None = None,
        *,
        position_cost: float = 1.0,
        orientation_cost: float = 0.3,
        posture_cost: float = 1e-3,
        damping: float = 1e-3,
        dt: float = 1.0,
        max_iterations: int = 20,
        tol_m: float = 2e-3,
        tol_rad: float = 0.05,
        warm_start: bool = True,
        warm_start_m: float = 0.05,
    ):
        self.model = model
        self.site = site
        self._site_id = self._id(mujoco.mjtObj.mjOBJ_SITE, site, "site")
        self._base_id = self._id(mujoco.mjtObj.mjOBJ_BODY, base_body, "body")
        joint_ids = [self._id(mujoco.mjtObj.mjOBJ_JOINT, name, "joint") for name in arm_joints]
        self.arm_qpos = np.array([model.jnt_qposadr[j] for j in joint_ids])
        arm_dofs = {int(model.jnt_dofadr[j]) for j in joint_ids}
        self.configuration = mink.Configuration(model)
        self._q = self.configuration.q.copy()
        self.frame_task = mink.FrameTask(
            frame_name=site,
            frame_type="site",
            position_cost=position_cost,
            orientation_cost=orientation_cost,
            lm_damping=1e-3,
        )
        self.posture_task = mink.PostureTask(model, cost=posture_cost)
        q_posture = self._q.copy()
        if posture is not None:
            q_posture[self.arm_qpos] = np.asarray(posture, dtype=float)
        self.posture_task.set_target(q_posture)
        frozen = [dof for dof in range(model.nv) if dof not in arm_dofs]
        self.constraints = [mink.DofFreezingTask(model, dof_indices=frozen)] if frozen else []
        self.limits = [mink.ConfigurationLimit(model)]
        self.tasks = [self.frame_task, self.posture_task]
        # The frozen DoFs' equality rows A dq = b, as mink stacks them: constant (a selection of DoFs
        # and a zero error), so built once rather than at every solve.
        self._equality = (
            (np.vstack([c.compute_jacobian(self.configuration) for c in self.constraints]),
             np.hstack([-c.gain * c.compute_error(self.configuration) for c in self.constraints]))
            if self.constraints else None
        )
        # A model whose every DoF is an arm joint (hinges or slides: `arm_model`) has nothing to freeze;
        # its QP is then built here from mink's frame-task residual, with the posture task (Jacobian I,
        # error q - q*) and the joint limits ([I; -I] dq <= gain (q_max - q, q - q_min)) written out
        # for such joints: the problem mink.build_ik states, without its per-task objects.
        self._arm_qp = not frozen and all(
            int(model.jnt_type[j]) in (int(mujoco.mjtJoint.mjJNT_HINGE), int(mujoco.mjtJoint.mjJNT_SLIDE))
            for j in range(model.njnt))
        if self._arm_qp:
            limit = self.limits[0]
            limited = np.asarray(limit.indices, dtype=int)
            rows = (np.vstack([np.eye(model.nv)[limited], -np.eye(model.nv)[limited]])
                    if limited.size else np.zeros((0, model.nv)))
            gain = float(limit.gain)
            self._limit_rows = rows
            # h = gain (q_max - q, q - q_min) = gain ((q_max, -q_min) - rows q)
            self._limit_h0 = gain * np.concatenate((np.asarray(limit.upper, dtype=float)[limited],
                                                    -np.asarray(limit.lower, dtype=float)[limited]))
            self._limit_gain_rows = gain * rows
            self._no_lower = np.full(rows.shape[0], -1e30)
            self._senses = np.zeros(rows.shape[0], dtype=_C_INT)
            cost = np.broadcast_to(np.asarray(self.posture_task.cost, dtype=float), (model.nv,)).copy()
            # the posture rows' weighted error cost * (-gain (q - q*)) = scale * (q - q*), Jacobian diag(cost)
            self._posture_scale = -float(self.posture_task.gain) * cost
            self._posture_cost = cost
            self._posture_lm = float(self.posture_task.lm_damping)
        self.damping = damping
        self.dt = dt
        self.max_iterations = max_iterations
        self.tol_m = tol_m
        self.tol_rad = tol_rad
        self.warm_start = warm_start
        self.warm_start_m = warm_start_m
        # the previous solve's target in the model frame, its 4x4 transform as 16 floats row by row
        self._last_rows: list[float] | None = None
        self._orientation_free = orientation_cost == 0
        self.configuration.update(self._q)
        # the base body's pose inside the robot-only model (usually identity, or a fixed height)
        self._base_in_model = pose_matrix(
            self.configuration.data.xpos[self._base_id], self.configuration.data.xmat[self._base_id]
        )
        self._base_is_identity = bool(np.array_equal(self._base_in_model, np.eye(4)))  # (an arm model's)

    def _id(self, kind: mujoco.mjtObj, name: str, label: str) -> int:
        index = mujoco.mj_name2id(self.model, kind, name)
        if index < 0:
            raise SitrobotError(f"robot model has no {label} named {name!r}")
        return index

    def to_model_frame(self, world_target: np.ndarray, world_base: np.ndarray) -> np.ndarray:
        """A world-frame 4x4 target expressed in the IK model's frame, given the base's world pose."""
        rotation = world_base[:3, :3]
        local = np.empty((4, 4))  # invert(world_base) @ world_target, without building the inverse
        local[:3, :3] = rotation.T @ world_target[:3, :3]
        local[:3, 3] = rotation.T @ (world_target[:3, 3] - world_base[:3, 3])
        local[3] = _BOTTOM_ROW
        return local if self._base_is_identity else self._base_in_model @ local

    def site_pose(self, q_arm: np.ndarray, world_base: np.ndarray | None = None) -> np.ndarray:
        """Forward kinematics: the grasp site's 4x4 pose for arm values `q_arm` (world frame if
        `world_base` is given, else the robot-only model's frame)."""
        self._q[self.arm_qpos] = q_arm
        self.configuration.update(self._q)
        data = self.configuration.data
        pose = pose_matrix(data.site_xpos[self._site_id], data.site_xmat[self._site_id])
        if world_base is None:
            return pose
        return world_base @ invert(self._base_in_model) @ pose

    def solve(
        self, q_arm: np.ndarray, world_target: np.ndarray, world_base: np.ndarray
    ) -> IKResult:
        """Arm joint values that put the grasp site at `world_target` (4x4), from the current values
        `q_arm` copied from the scene and the base's world pose `world_base` (4x4).

        With `warm_start` the solve starts from the previous solution instead when the target (in the
        base frame) lies within `warm_start_m` of the previous one: tracking a target that moves a
        little each control step then takes one iteration, and one that has not moved none (only the
        forward kinematics), where a solve from the lagging arm values takes several."""
        target = self.to_model_frame(world_target, world_base)
        self.frame_task.set_target(se3_from_matrix(target))
        rows = target.ravel().tolist()  # the target's 16 numbers, for the error checks on floats
        last = self._last_rows
        near = last is not None and self.warm_start and (
            math.dist((rows[3], rows[7], rows[11]), (last[3], last[7], last[11])) < self.warm_start_m
            and _rotation_error_rows([*rows[0:3], *rows[4:7], *rows[8:11]], last) < 10 * self.tol_rad
        )
        if not near:
            self._q[self.arm_qpos] = q_arm
        self._last_rows = rows
        self.configuration.update(self._q)
        iterations = 0
        position_error, rot_error = self._errors(rows)
        while not self._converged(position_error, rot_error) and iterations < self.max_iterations:
            iterations += 1
            self.configuration.integrate_inplace(self._velocity(), self.dt)
            position_error, rot_error = self._errors(rows)
        q = self.configuration.q[self.arm_qpos].copy()
        self._q[:] = self.configuration.q
        return IKResult(q, position_error, rot_error, iterations)

    def _velocity(self) -> np.ndarray:
        """One differential IK step's velocity: ``mink.solve_ik(configuration, tasks, dt, "daqp",
        damping, limits=limits, constraints=constraints)``, with the constant equality rows built once
        and DAQP called directly with the arrays qpsolvers would pass it (the same numbers in the same
        order, so the same velocity bit for bit), without the per-call wrapping of mink's and
        qpsolvers' problem and solution objects."""
        configuration = self.configuration
        if _MINK_LOG.isEnabledFor(logging.DEBUG):  # all it would do is log out-of-limit joints
            configuration.check_limits(safety_break=False)
        if self._arm_qp:
            return self._arm_velocity()
        problem = mink.build_ik(configuration, self.tasks, self.dt, self.damping, self.limits, None)
        H, c, G, h = problem.P, problem.q, problem.G, problem.h
        A, b = self._equality if self._equality is not None else (None, None)
        n_ineq = 0 if G is None else G.shape[0]
        n_eq = 0 if A is None else A.shape[0]
        # as qpsolvers' DAQP interface lays them out: inequalities first, then equalities (sense 5)
        upper: np.ndarray
        rows: np.ndarray
        if n_ineq and n_eq:
            upper = np.empty(n_ineq + n_eq)
            upper[:n_ineq], upper[n_ineq:] = h, b
            rows = np.empty((n_ineq + n_eq, c.size))
            rows[:n_ineq], rows[n_ineq:] = G, A
        else:
            upper = np.asarray(h if n_ineq else (b if n_eq else np.zeros(0)), dtype=float)
            rows = np.asarray(G if n_ineq else (A if n_eq else np.zeros((0, c.size))), dtype=float)
        lower = np.full(n_ineq + n_eq, -1e30)
        sense = np.zeros(n_ineq + n_eq, dtype=_C_INT)
        sense[n_ineq:] = 5
        x, _, exitflag, _ = daqp.solve(H, c, rows, upper, lower, sense, primal_start=None)
        if exitflag <= 0:
            raise mink.NoSolutionFound("daqp")
        return x / self.dt

    def _arm_velocity(self) -> np.ndarray:
        """`_velocity` on a model of arm joints only: the QP of ``mink.build_ik(configuration, [frame,
        posture], dt, damping, [ConfigurationLimit])`` assembled from mink's frame-task residual and the
        posture and limit rows of hinge or slide joints (for them q2 - q1 is mj_differentiatePos'),
        solved by DAQP. The same problem as mink's; tests/skills/test_ik.py checks the velocities agree."""
        configuration = self.configuration
        weighted_jacobian, weighted_error, mu = self.frame_task.compute_qp_residual(configuration)
        q = configuration.data.qpos
        posture_error = self._posture_scale * (q - self.posture_task.target_q)  # (as set now)
        if self._posture_lm:
            mu += self._posture_lm * float(posture_error @ posture_error)
        cost = self._posture_cost
        H = weighted_jacobian.T @ weighted_jacobian
        H.flat[:: H.shape[0] + 1] += cost * cost + (self.damping + mu)
        c = -(weighted_error @ weighted_jacobian) - cost * posture_error
        upper = self._limit_h0 - self._limit_gain_rows @ q
        x, _, exitflag, _ = daqp.solve(H, c, self._limit_rows, upper, self._no_lower, self._senses,
                                       primal_start=None)
        if exitflag <= 0:
            raise mink.NoSolutionFound("daqp")
        return x / self.dt

    def _errors(self, target_rows: list[float]) -> tuple[float, float]:
        """(position [m], rotation [rad]) error of the grasp site in the configuration now, from the
        target's 4x4 transform as 16 floats row by row: on floats, the arithmetic of
        ``norm(site_xpos - target[:3, 3])`` (its squares summed in order) and `rotation_error`."""
        data = self.configuration.data
        x, y, z = data.site_xpos[self._site_id].tolist()
        dx, dy, dz = x - target_rows[3], y - target_rows[7], z - target_rows[11]
        position_error = math.sqrt(dx * dx + dy * dy + dz * dz)
        return position_error, _rotation_error_rows(data.site_xmat[self._site_id].tolist(), target_rows)

    def _converged(self, position_error: float, rot_error: float) -> bool:
        return position_error < self.tol_m and (self._orientation_free or rot_error < self.tol_rad)
