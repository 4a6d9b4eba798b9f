"""A scene compiled for physics alone: the geoms that only draw left out of the model.

A geom with ``contype = conaffinity = 0`` never collides: it is there to be drawn (a robot's painted
shell and tyres, a prop's markings, the arena's zone paint). It still costs MuJoCo its pose and bounding
box at every step of an awake body, and the cleanup scene has ~160 of them against ~120 that collide.
Left out, they make a step cheaper (docs/benchmarks.md), and the dynamics stay the same bit for bit as
long as every compiled constant outside the geoms stays the same. Two kinds of constant come from geoms:

- a body without an explicit inertial takes its mass from its geoms (the heavy hazard's drum shell):
  such a body keeps its draw-only geoms;
- a hinge's `dof_length` (the reach of the subtree it turns, a length scale of the joint) is measured
  on every geom below it: the physics-only model takes the full model's.

`compile_physics` checks the result: every array of the model but the geoms' own (and the indices into
them) must equal the full model's, else (or where something names a draw-only geom, so that the model
does not compile without it) it compiles the full model. Nothing can be rendered from a
physics-only model, nor seen by the camera perception, so only runs that do neither use it
(`sitrobot.tasks.environment.Environment(visuals=False)`).

The geoms are taken out of the MJCF text that dm_control writes (where every geom has a name, an unnamed
one `//unnamed_geom_N`), by name, after MuJoCo's own parser has resolved their classes: the rest of the
text is untouched, so the remaining elements compile as in the full model, and `physics.bind` finds them
by the same names. Binding a left-out geom raises; `sitrobot.adapters.views.geom_ids` binds only the
geoms a model has.
"""

from __future__ import annotations

import xml.etree.ElementTree as ElementTree
from collections.abc import Mapping

import mujoco
import numpy as np
from dm_control import mjcf

# model arrays that index or describe geoms (they differ when geoms are left out, by design)
_GEOM_ARRAYS = ("body_geomadr", "body_geomnum", "body_bvhadr", "body_bvhnum", "pair_geom1", "pair_geom2")
# constants measured on geoms that the physics-only model takes from the full one
_TAKEN = ("dof_length",)
_INERTIAL = ("body_mass", "body_inertia", "body_ipos", "body_iquat")


def draw_only_geoms(xml: str, assets: Mapping[str, bytes]) -> set[str]:
    """Names of the geoms of the MJCF text `xml` whose resolved contype and conaffinity are both 0."""
    spec = mujoco.MjSpec.from_string(xml, dict(assets))
    return {geom.name for geom in spec.geoms if geom.contype == 0 and geom.conaffinity == 0}


def without_geoms(xml: str, names: set[str]) -> str:
    """The MJCF text `xml` without the geoms named in `names` (everything else as written)."""
    root = ElementTree.fromstring(xml)
    for parent in root.iter():
        for child in [c for c in parent if c.tag == "geom" and c.get("name") in names]:
            parent.remove(child)
    return ElementTree.tostring(root, encoding="unicode")


def _geom_names(model: mujoco.MjModel, ids: np.ndarray) -> list[str | None]:
    return [mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_GEOM, int(i)) for i in ids]


def differences(full: mujoco.MjModel, physics_only: mujoco.MjModel) -> list[str]:
    """The model arrays, other than the geoms' own, in which `physics_only` differs from `full`; the
    explicit contact pairs compared by their geoms' names."""
    found = []
    for name in dir(full):
        if name.startswith(("_", "geom_", "bvh_", "name")) or name in _GEOM_ARRAYS:
            continue
        a = getattr(full, name, None)
        if isinstance(a, np.ndarray) and not np.array_equal(a, getattr(physics_only, name)):
            found.append(name)
    for pair in ("pair_geom1", "pair_geom2"):
        if _geom_names(full, getattr(full, pair)) != _geom_names(physics_only, getattr(physics_only, pair)):
            found.append(pair)
    return found


def _left_out(full: mujoco.MjModel, candidates: set[str], xml: str, assets: Mapping[str, bytes]) -> set[str]:
    """The draw-only geoms to leave out: all but those of bodies whose inertial they make."""
    trial = mujoco.MjModel.from_xml_string(without_geoms(xml, candidates), dict(assets))
    moved = np.zeros(full.nbody, dtype=bool)
    for name in _INERTIAL:
        moved |= (getattr(full, name) != getattr(trial, name)).reshape(full.nbody, -1).any(axis=1)
    keep = {mujoco.mj_id2name(full, mujoco.mjtObj.mjOBJ_GEOM, g) for g in range(full.ngeom)
            if moved[full.geom_bodyid[g]]}
    return candidates - keep


def compile_physics(mjcf_model, visuals: bool = True) -> mjcf.Physics:
    """`mjcf.Physics.from_mjcf_model(mjcf_model)`, or with `visuals` False the same model without its
    draw-only geoms, where that leaves its dynamics as they are (see the module doc)."""
    if visuals:
        return mjcf.Physics.from_mjcf_model(mjcf_model)
    xml, assets = mjcf_model.to_xml_string(), mjcf_model.get_assets()
    candidates = draw_only_geoms(xml, assets)
    if not candidates:
        return mjcf.Physics.from_xml_string(xml, assets=assets)
    full = mujoco.MjModel.from_xml_string(xml, dict(assets))
    try:
        physics = mjcf.Physics.from_xml_string(
            without_geoms(xml, _left_out(full, candidates, xml, assets)), assets=assets)
    except ValueError:  # something names a draw-only geom (a sensor on it, say): the full model
        return mjcf.Physics.from_xml_string(xml, assets=assets)
    model = physics.model.ptr
    for name in _TAKEN:
        getattr(model, name)[...] = getattr(full, name)
    if differences(full, model):  # a constant this module does not know of: the full model, to be safe
        return mjcf.Physics.from_xml_string(xml, assets=assets)
    return physics


__all__ = ["compile_physics", "differences", "draw_only_geoms", "without_geoms"]
