"""The physical cleanup-and-rescue task for reinforcement-learning tools (needs the `envs` extra).

    CleanupRescueParallelEnv   PettingZoo ParallelEnv: both robots are agents, one decision per round
    CleanupRescueEnv           Gymnasium Env: the autonomous robot against a scripted operator type,
                               registered as "sitrobot/CleanupRescue-v0" when this package is imported

    >>> import gymnasium as gym
    >>> import sitrobot.envs
    >>> gym.register_envs(sitrobot.envs)  # Gymnasium's way to say the import registers the ids
    >>> env = gym.make("sitrobot/CleanupRescue-v0", operator="max_joint")
    >>> env = gym.make("sitrobot.envs:sitrobot/CleanupRescue-v0")  # "module:id": imports the module first
    >>> from sitrobot.envs import CleanupRescueParallelEnv  # PettingZoo
"""

from __future__ import annotations

try:
    import gymnasium
    import pettingzoo  # noqa: F401
except ImportError as error:  # one line, naming the fix
    from sitrobot.errors import SitrobotError

    raise SitrobotError(f"sitrobot.envs needs gymnasium and pettingzoo: pip install 'sitrobot[envs]' "
                        f"({error.name} is missing)") from None

from sitrobot.envs.parallel import CleanupRescueParallelEnv
from sitrobot.envs.single import CleanupRescueEnv

ENV_ID = "sitrobot/CleanupRescue-v0"

if ENV_ID not in gymnasium.registry:
    gymnasium.register(id=ENV_ID, entry_point="sitrobot.envs.single:CleanupRescueEnv")

__all__ = ["ENV_ID", "CleanupRescueEnv", "CleanupRescueParallelEnv"]
