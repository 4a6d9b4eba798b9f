"""SlipMonitor: how far a grasped handle moved in the grasp site's frame since the grasp was made."""

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from sitrobot.skills.grasp import SlipMonitor
from sitrobot.skills.ik import invert, pose_matrix


def _rotation(angles) -> np.ndarray:
    (a, b, c) = angles
    rz = np.array([[np.cos(a), -np.sin(a), 0], [np.sin(a), np.cos(a), 0], [0, 0, 1]])
    ry = np.array([[np.cos(b), 0, np.sin(b)], [0, 1, 0], [-np.sin(b), 0, np.cos(b)]])
    rx = np.array([[1, 0, 0], [0, np.cos(c), -np.sin(c)], [0, np.sin(c), np.cos(c)]])
    return rz @ ry @ rx


angles = st.tuples(*[st.floats(-3.1, 3.1)] * 3)
points = st.tuples(*[st.floats(-5, 5)] * 3).map(np.array)


@settings(max_examples=50, deadline=None)
@given(site_angles=angles, site_at=points, grip=points, move_angles=angles, move_to=points,
       slide=st.tuples(*[st.floats(-0.1, 0.1)] * 3).map(np.array))
def test_slip_is_the_handle_displacement_in_the_site_frame(site_angles, site_at, grip, move_angles,
                                                            move_to, slide):
    site = pose_matrix(site_at, _rotation(site_angles))
    handle = site @ pose_matrix(grip * 0.05, np.eye(3))
    monitor = SlipMonitor()
    monitor.start(site, handle)
    # carry the site and handle anywhere together: no slip; then slide the handle in the site frame
    carry = pose_matrix(move_to, _rotation(move_angles))
    assert monitor.update(carry @ site, carry @ handle) < 1e-9
    slid = carry @ site @ pose_matrix(slide, np.eye(3)) @ invert(site) @ handle
    assert abs(monitor.update(carry @ site, slid) - np.linalg.norm(slide)) < 1e-9
    assert monitor.max_slip_m >= monitor.last_slip_m
    monitor.stop()
    assert monitor.update(site, slid) == 0.0


@settings(max_examples=50, deadline=None)
@given(site_angles=angles, site_at=points, grip=points, move_angles=angles, move_to=points)
def test_the_slip_from_mjdata_rows_is_the_slip_from_4x4_poses(site_angles, site_at, grip, move_angles,
                                                               move_to):
    # as MjData holds them: a site's xmat row of 9 and its xpos, a handle's xpos
    site = pose_matrix(site_at, _rotation(site_angles))
    handle = site @ pose_matrix(grip * 0.05, np.eye(3))
    from_poses, from_rows = SlipMonitor(), SlipMonitor()
    from_poses.start(site, handle)
    from_rows.start(site, handle)
    moved = pose_matrix(move_to, _rotation(move_angles))
    xmat, xpos = moved[:3, :3].ravel().copy(), moved[:3, 3].copy()
    slip = from_poses.update(moved, handle)
    assert from_rows.update_at(xmat.reshape(3, 3), xpos, handle[:3, 3].copy()) == slip
    assert from_rows.max_slip_m == from_poses.max_slip_m


@settings(max_examples=200, deadline=None)
@given(site_angles=angles, site_at=points, grip=points, move_angles=angles, move_to=points)
def test_the_slip_is_numpys_arithmetic_bit_for_bit(site_angles, site_at, grip, move_angles, move_to):
    # the monitor works on floats; the numbers must be those of the numpy expression it replaced
    site = pose_matrix(site_at, _rotation(site_angles))
    handle = site @ pose_matrix(grip * 0.05, np.eye(3))
    monitor = SlipMonitor()
    monitor.start(site, handle)
    moved = pose_matrix(move_to, _rotation(move_angles))
    offset = moved[:3, :3].T @ (handle[:3, 3] - moved[:3, 3]) - monitor.reference
    assert monitor.update(moved, handle) == float(np.sqrt(float(offset @ offset)))
