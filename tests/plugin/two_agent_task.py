"""A two-agent composer task of the test suite's own: two carts on parallel rails, one agent each.

`action_spec` is a list of two specs (one motor per cart, force in [-1, 1] N) and the observation is
composer's default FLAT dict of the carts' enabled observables (``cart_0/position``,
``cart_0/velocity``, ``cart_1/...``), unlike soccer, whose task returns one dict per player. Reward: how
close the carts are to each other (they earn together by meeting).
"""

from __future__ import annotations

import numpy as np
from dm_control import composer, mjcf
from dm_control.composer.observation import observable
from dm_env import specs


class Cart(composer.Entity):
    """A 0.2 kg box on a frictionless slide joint along x, driven by a motor (gear 1: ctrl = force [N])."""

    def _build(self, name: str, y: float) -> None:
        self._model = mjcf.RootElement(model=name)
        body = self._model.worldbody.add("body", name="body", pos=[0, y, 0.1])
        self.joint = body.add("joint", name="slide", type="slide", axis=[1, 0, 0], range=[-2, 2],
                              limited=True, damping=0.5)
        body.add("geom", type="box", size=[0.1, 0.1, 0.05], mass=0.2, contype=0, conaffinity=0)
        self.motor = self._model.actuator.add("motor", name="motor", joint=self.joint, ctrlrange=[-1, 1],
                                              ctrllimited=True, gear=[1])

    def _build_observables(self) -> CartObservables:
        return CartObservables(self)

    @property
    def mjcf_model(self) -> mjcf.RootElement:
        return self._model


class CartObservables(composer.Observables):
    @composer.observable
    def position(self) -> observable.MJCFFeature:
        return observable.MJCFFeature("qpos", self._entity.joint)  # [m]

    @composer.observable
    def velocity(self) -> observable.MJCFFeature:
        return observable.MJCFFeature("qvel", self._entity.joint)  # [m/s]


class TwoCarts(composer.Task):
    """Carts 0 and 1 start at x = -0.5 and +0.5 m; each agent's action is its cart's motor force."""

    def __init__(self) -> None:
        self._arena = composer.Arena()
        self.carts = [Cart(name=f"cart_{k}", y=0.3 * k) for k in range(2)]
        for cart in self.carts:
            self._arena.attach(cart)
            for obs in cart.observables.as_dict().values():
                obs.enabled = True
        self.set_timesteps(control_timestep=0.02, physics_timestep=0.005)

    @property
    def root_entity(self) -> composer.Arena:
        return self._arena

    def action_spec(self, physics) -> list[specs.BoundedArray]:
        return [specs.BoundedArray((1,), np.float64, -1.0, 1.0, name=f"cart_{k}/motor") for k in range(2)]

    def initialize_episode(self, physics, random_state) -> None:
        for cart, x in zip(self.carts, (-0.5, 0.5), strict=True):
            physics.bind(cart.joint).qpos = x
            physics.bind(cart.joint).qvel = 0.0

    def before_step(self, physics, action, random_state) -> None:
        physics.bind([cart.motor for cart in self.carts]).ctrl = np.concatenate(
            [np.ravel(a) for a in action])

    def get_reward(self, physics) -> float:
        x = physics.bind([cart.joint for cart in self.carts]).qpos
        return float(-abs(x[0] - x[1]))


def load(time_limit: float = 2.0, seed: int = 0) -> composer.Environment:
    return composer.Environment(TwoCarts(), time_limit=time_limit, random_state=seed,
                                strip_singleton_obs_buffer_dim=True)
