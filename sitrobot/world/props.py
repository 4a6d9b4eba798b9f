"""Victims and hazards as composer Entities (models: models/victim, models/hazard).

Four kinds: "victim_light", "victim_heavy", "hazard_light", "hazard_heavy". Each prop has two handles
with sites `handle_0` (+x of the prop) and `handle_1` (-x). Handle site frame: x points out of the prop
(away from its centre), y is horizontal along the handle's width, z up; the handle bar lies along x.
A top grasp puts the gripper's grasp_site at the handle site with grasp z = -handle z (approach from
above) and grasp y = +-handle y (fingers close across the bar, horizontally): friction then carries the
load. Light kinds: one robot lifts them. Heavy kinds: two robots must (models/*/README.md).
"""

from __future__ import annotations

import dataclasses
import functools
from dataclasses import dataclass

import mujoco
import numpy as np
from dm_control import composer, mjcf
from dm_control.composer.observation import observable

from sitrobot.errors import SitrobotError
from sitrobot.world.assets import model_path

PROP_KINDS = ("victim_light", "victim_heavy", "hazard_light", "hazard_heavy")


@dataclass(frozen=True)
class PropGeometry:
    """Measured from the compiled MJCF: mass [kg], footprint half-extents along the prop's x and y [m]
    (handles included), height [m] and handle height [m] above the floor."""

    mass_kg: float
    half_x_m: float
    half_y_m: float
    height_m: float
    handle_height_m: float


@functools.cache
def prop_geometry(kind: str) -> PropGeometry:
    """The mass and footprint of a prop kind, from its MJCF (compiled once, ~ms)."""
    _check_kind(kind)
    category = kind.split("_")[0]
    model = mujoco.MjModel.from_xml_path(str(model_path(category, f"{kind}.xml")))
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    low = np.full(3, np.inf)
    high = np.full(3, -np.inf)
    for g in range(model.ngeom):
        if model.geom_contype[g] == 0 and model.geom_conaffinity[g] == 0:
            continue  # visual-only geoms
        centre = data.geom_xpos[g] + data.geom_xmat[g].reshape(3, 3) @ model.geom_aabb[g, :3]
        half = np.abs(data.geom_xmat[g].reshape(3, 3)) @ model.geom_aabb[g, 3:]
        low, high = np.minimum(low, centre - half), np.maximum(high, centre + half)
    handle = model.site("handle_0").id
    return PropGeometry(
        mass_kg=float(model.body_subtreemass[1]),
        half_x_m=float(max(-low[0], high[0])),
        half_y_m=float(max(-low[1], high[1])),
        height_m=float(high[2]),
        handle_height_m=float(data.site_xpos[handle][2]),
    )


def _check_kind(kind: str) -> None:
    if kind not in PROP_KINDS:
        raise SitrobotError(f"unknown prop kind {kind!r}; known: {', '.join(PROP_KINDS)}")


class Prop(composer.Entity):
    """A victim or a hazard. Attach with `arena.add_free_entity(prop)` (the free joint goes on the frame)."""

    def _build(self, kind: str, name: str | None = None, mass_kg: float | None = None) -> None:
        """kind: one of PROP_KINDS; name: the attachment prefix, default the kind; mass_kg: scale every
        part's mass so the prop weighs this much [kg] (default: the model's mass, for experiments)."""
        _check_kind(kind)
        self._kind = kind
        self._geometry = prop_geometry(kind)
        self._mjcf_root = mjcf.from_path(str(model_path(self.category, f"{kind}.xml")))
        if name is not None:
            if "/" in name or not name:
                raise SitrobotError(f"prop name must be non-empty without '/': {name!r}")
            self._mjcf_root.model = name
        self._mjcf_root.find("key", "home").remove()
        self._mjcf_root.find("body", kind).freejoint.remove()
        self._body = self._mjcf_root.find("body", kind)
        if mass_kg is not None:
            if not mass_kg > 0:
                raise SitrobotError(f"prop mass must be > 0 kg, got {mass_kg!r}")
            scale = mass_kg / self._geometry.mass_kg
            for geom in self._mjcf_root.find_all("geom"):
                if geom.mass is not None:
                    geom.mass = geom.mass * scale
            self._geometry = dataclasses.replace(self._geometry, mass_kg=float(mass_kg))

    def _build_observables(self):
        return _PropObservables(self)

    @property
    def mjcf_model(self):
        return self._mjcf_root

    @property
    def kind(self) -> str:
        return self._kind

    @property
    def category(self) -> str:
        """"victim" or "hazard"."""
        return self._kind.split("_")[0]

    @property
    def heavy(self) -> bool:
        return self._kind.endswith("_heavy")

    @property
    def geometry(self) -> PropGeometry:
        return self._geometry

    @property
    def body(self):
        return self._body

    @property
    def handle_sites(self) -> tuple:
        """(handle_0, handle_1) sites; see the module docstring for their frames."""
        return (self._mjcf_root.find("site", "handle_0"), self._mjcf_root.find("site", "handle_1"))

    @property
    def handle_geoms(self) -> tuple:
        return (self._mjcf_root.find("geom", "handle_0"), self._mjcf_root.find("geom", "handle_1"))

    def velocity(self, physics) -> np.ndarray:
        """(angular [rad/s], linear [m/s]) of the prop frame, world axes (6 values)."""
        result = np.zeros(6)
        body_id = physics.bind(self._body).element_id
        body = mujoco.mjtObj.mjOBJ_BODY
        mujoco.mj_objectVelocity(physics.model.ptr, physics.data.ptr, body, body_id, result, 0)
        return result

    def position(self, physics) -> np.ndarray:
        """[m] world position of the prop frame (on the floor under its centre when upright)."""
        return physics.bind(self._body).xpos.copy()


class _PropObservables(composer.Observables, composer.FreePropObservableMixin):
    """Position, orientation and velocities of the prop's body (world frame)."""

    @composer.observable
    def position(self):
        return observable.MJCFFeature("xpos", self._entity.body)

    @composer.observable
    def orientation(self):
        return observable.MJCFFeature("xquat", self._entity.body)

    @composer.observable
    def linear_velocity(self):
        """[m/s] velocity of the prop frame's origin, world axes."""
        return observable.Generic(lambda physics: self._entity.velocity(physics)[3:])

    @composer.observable
    def angular_velocity(self):
        """[rad/s] angular velocity, world axes."""
        return observable.Generic(lambda physics: self._entity.velocity(physics)[:3])
