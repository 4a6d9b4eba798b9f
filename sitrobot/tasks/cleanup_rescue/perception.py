"""How the autonomous robot perceives V and H: the victims and hazards waiting in the disaster area.

Two modes:
    state    from the simulator's state: props whose frame lies in the disaster area (zone query);
    camera   from a segmentation render of the arena's overhead camera: each prop whose geoms cover at
             least `MIN_PIXELS` pixels counts once, when the centre of its pixels, projected back onto
             the floor through the camera, lies in the disaster area.
The camera mode sees only what the camera sees: an occluded prop is not counted.

Robots that differ (the platform layout) also need what each of them can do with what is there
(`capabilities`, from the simulator's state): per robot, the props in the disaster area it can take by
itself (light, handles within its arm's reach, measured on its compiled model: `sitrobot.skills.reach`),
and the heavy ones the two can carry together (handles within both arms' reach at the pair's park).
"""

from __future__ import annotations

import math

import mujoco
import numpy as np

from sitrobot.errors import UsageError
from sitrobot.render.gl import require_rendering
from sitrobot.tasks.cleanup_rescue.domain import CATEGORIES, OPERATOR, ROBOT, SEARCH_ZONE
from sitrobot.world.arena import zone

CAMERA_WIDTH, CAMERA_HEIGHT = 320, 240  # segmentation render size [px]: ~4 cm per pixel on the floor
MIN_PIXELS = 4  # a prop covering fewer pixels is not seen


def perceive(physics, scene, mode: str) -> dict[str, int]:
    """{"victim": V, "hazard": H} as the robot perceives them in `mode` ("state" | "camera")."""
    if mode == "state":
        return state_counts(physics, scene)
    if mode == "camera":
        return camera_counts(physics, scene)
    raise UsageError(f"unknown perception {mode!r}; known: state, camera")


def state_counts(physics, scene) -> dict[str, int]:
    """Props per category whose frame lies in the disaster area."""
    area = zone(SEARCH_ZONE)
    return {c: sum(area.contains(p.position(physics)) for p in scene.props_of(c)) for c in CATEGORIES}


# the situation module's persons: the autonomous robot chooses rows, the operator's robot columns
PERSON = {ROBOT: "robot", OPERATOR: "human"}


def capabilities(physics, scene, params=None) -> dict[str, dict]:
    """{"alone": {"robot": {category: n}, "human": {...}}, "joint": {category: n}} of the props in the
    disaster area now (`sitrobot.situation.unequal`'s input); params: the behaviours' (their defaults)."""
    from sitrobot.behaviours.params import BehaviourParams
    from sitrobot.skills.reach import within_reach

    params = params or BehaviourParams()
    area = zone(SEARCH_ZONE)
    alone = {person: dict.fromkeys(CATEGORIES, 0) for person in PERSON.values()}
    joint = dict.fromkeys(CATEGORIES, 0)
    for prop in scene.props:
        if not area.contains(prop.position(physics)):
            continue
        heights = np.asarray(physics.bind(list(prop.handle_sites)).xpos)[:, 2]
        if prop.heavy:
            joint[prop.category] += all(
                within_reach(scene.robots[role], heights, scene.robots[role].spec.joint_reach_m,
                             params.pre_grasp_height_m) for role in PERSON)
            continue
        for role, person in PERSON.items():
            robot = scene.robots[role]
            closest_m = robot.spec.reach_m - params.repark_closer_m  # the closest a re-park stands
            alone[person][prop.category] += within_reach(robot, heights, closest_m, params.pre_grasp_height_m)
    return {"alone": alone, "joint": joint}


def camera_counts(physics, scene, width: int = CAMERA_WIDTH, height: int = CAMERA_HEIGHT) -> dict[str, int]:
    """Props per category seen by the overhead camera's segmentation render inside the disaster area."""
    require_rendering("camera perception")
    camera_id = int(physics.bind(scene.arena.overhead_camera).element_id)
    segmentation = physics.render(height=height, width=width, camera_id=camera_id, segmentation=True)
    ids, types = segmentation[..., 0], segmentation[..., 1]
    geom_pixels = types == int(mujoco.mjtObj.mjOBJ_GEOM)
    area = zone(SEARCH_ZONE)
    counts = dict.fromkeys(CATEGORIES, 0)
    for prop in scene.props:
        geom_ids = np.asarray(physics.bind(prop.mjcf_model.find_all("geom")).element_id).ravel()
        mask = geom_pixels & np.isin(ids, geom_ids)
        if int(mask.sum()) < MIN_PIXELS:
            continue
        rows, cols = np.nonzero(mask)
        floor_point = pixel_to_floor(physics, camera_id, float(cols.mean()) + 0.5, float(rows.mean()) + 0.5,
                                     width, height)
        if floor_point is not None and area.contains(floor_point):
            counts[prop.category] += 1
    return counts


def pixel_to_floor(physics, camera_id: int, u: float, v: float, width: int, height: int) -> np.ndarray | None:
    """Where the ray through pixel (u, v) [px, origin top left] meets the floor z = 0 [m], or None."""
    position = np.asarray(physics.data.cam_xpos[camera_id], dtype=float)
    rotation = np.asarray(physics.data.cam_xmat[camera_id], dtype=float).reshape(3, 3)
    fovy = math.radians(float(physics.model.cam_fovy[camera_id]))
    focal = 0.5 * height / math.tan(0.5 * fovy)  # [px]
    # MuJoCo cameras look along their -z axis, with +x to the right and +y up in the image.
    direction = rotation @ np.array([(u - 0.5 * width) / focal, -(v - 0.5 * height) / focal, -1.0])
    if direction[2] >= 0:
        return None
    return position + direction * (-position[2] / direction[2])
