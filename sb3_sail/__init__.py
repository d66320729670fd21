"""
Support-weighted Adversarial Imitation Learning (SAIL) for Stable-Baselines3: the plug-in.

- :mod:`sb3_sail.envs`: the reward wrappers (:class:`SAILWrapper`, :class:`VecSAILWrapper`);
- :mod:`sb3_sail.callbacks`: :class:`SAILCallback`, :class:`SAILReplayCallback`, :class:`BCRegularizer`,
  :class:`WatchEvaluations`;
- :mod:`sb3_sail.recipe`: :class:`Recipe`, the recommended setup the wrappers and callback apply;
- :mod:`sb3_sail.collapse`: :class:`CollapseMonitor`, which tells when a learned reward has stopped teaching;
- :mod:`sb3_sail.buffers`: :class:`SAILReplayBuffer`, for off-policy algorithms;
- :mod:`sb3_sail.rewards`: the reward model, its methods, the discriminator and the support estimate;
- :mod:`sb3_sail.demos`: demonstrations; :mod:`sb3_sail.absorbing`: absorbing states.

The experiment layer (:mod:`sb3_sail.experiments`: runner, ``sb3-sail`` command, reports)
builds on these modules and is never imported here.
"""

from typing import TYPE_CHECKING

from sb3_sail._lazy import lazy_exports
from sb3_sail.version import __version__

__all__ = [
    "ENV_REWARD_KEY",
    "METHODS",
    "PAPER_METHODS",
    "REWARD_METHODS",
    "AbsorbingIndicatorWrapper",
    "AbsorbingStateWrapper",
    "BCRegularizer",
    "CollapseMonitor",
    "CollapseWarning",
    "Demonstrations",
    "Discriminator",
    "Recipe",
    "RewardMethod",
    "SAILCallback",
    "SAILReplayBuffer",
    "SAILReplayCallback",
    "SAILReward",
    "SAILWrapper",
    "SupportEstimator",
    "UnclippedActions",
    "VecSAILWrapper",
    "WatchEvaluations",
    "__version__",
    "load_demos",
    "lunar_lander_id",
    "pad_absorbing",
    "pretrain_policy",
    "resolve_env_id",
]

# Each name is imported where it is first used: `import sb3_sail` (and the `sb3-sail` command's
# --help) does not pay for torch and Stable-Baselines3 until they are needed.
_MODULES = {
    "AbsorbingIndicatorWrapper": "sb3_sail.absorbing",
    "AbsorbingStateWrapper": "sb3_sail.absorbing",
    "pad_absorbing": "sb3_sail.absorbing",
    "SAILReplayBuffer": "sb3_sail.buffers",
    "BCRegularizer": "sb3_sail.callbacks",
    "SAILCallback": "sb3_sail.callbacks",
    "SAILReplayCallback": "sb3_sail.callbacks",
    "WatchEvaluations": "sb3_sail.callbacks",
    "CollapseMonitor": "sb3_sail.collapse",
    "CollapseWarning": "sb3_sail.collapse",
    "lunar_lander_id": "sb3_sail.compat",
    "resolve_env_id": "sb3_sail.compat",
    "Demonstrations": "sb3_sail.demos",
    "load_demos": "sb3_sail.demos",
    "ENV_REWARD_KEY": "sb3_sail.envs",
    "SAILWrapper": "sb3_sail.envs",
    "UnclippedActions": "sb3_sail.envs",
    "VecSAILWrapper": "sb3_sail.envs",
    "pretrain_policy": "sb3_sail.pretrain",
    "Recipe": "sb3_sail.recipe",
    "METHODS": "sb3_sail.rewards",
    "PAPER_METHODS": "sb3_sail.rewards",
    "REWARD_METHODS": "sb3_sail.rewards",
    "Discriminator": "sb3_sail.rewards",
    "RewardMethod": "sb3_sail.rewards",
    "SAILReward": "sb3_sail.rewards",
    "SupportEstimator": "sb3_sail.rewards",
}
__getattr__, __dir__ = lazy_exports(__name__, _MODULES)

if TYPE_CHECKING:
    from sb3_sail.absorbing import AbsorbingIndicatorWrapper, AbsorbingStateWrapper, pad_absorbing
    from sb3_sail.buffers import SAILReplayBuffer
    from sb3_sail.callbacks import BCRegularizer, SAILCallback, SAILReplayCallback, WatchEvaluations
    from sb3_sail.collapse import CollapseMonitor, CollapseWarning
    from sb3_sail.compat import lunar_lander_id, resolve_env_id
    from sb3_sail.demos import Demonstrations, load_demos
    from sb3_sail.envs import ENV_REWARD_KEY, SAILWrapper, UnclippedActions, VecSAILWrapper
    from sb3_sail.pretrain import pretrain_policy
    from sb3_sail.recipe import Recipe
    from sb3_sail.rewards import (
        METHODS,
        PAPER_METHODS,
        REWARD_METHODS,
        Discriminator,
        RewardMethod,
        SAILReward,
        SupportEstimator,
    )
