"""
Support-weighted Adversarial Imitation Learning (SAIL) for Stable-Baselines3: the plug-in.

- :mod:`sb3_sail.envs`: the reward wrappers (:class:`SAILWrapper`, :class:`VecSAILWrapper`);
- :mod:`sb3_sail.callbacks`: :class:`SAILCallback`, :class:`SAILReplayCallback`, :class:`BCRegularizer`,
  :class:`WatchEvaluations`;
- :mod:`sb3_sail.collapse`: :class:`CollapseMonitor`, which tells when a learned reward has stopped teaching;
- :mod:`sb3_sail.buffers`: :class:`SAILReplayBuffer`, for off-policy algorithms;
- :mod:`sb3_sail.rewards`: the reward model, its methods, the discriminator and the support estimate;
- :mod:`sb3_sail.demos`: demonstrations; :mod:`sb3_sail.absorbing`: absorbing states.

The experiment layer (:mod:`sb3_sail.experiments`: runner, ``sb3-sail`` command, reports)
builds on these modules and is never imported here.
"""

from sb3_sail.absorbing import AbsorbingIndicatorWrapper, AbsorbingStateWrapper, pad_absorbing
from sb3_sail.buffers import SAILReplayBuffer
from sb3_sail.callbacks import BCRegularizer, SAILCallback, SAILReplayCallback, WatchEvaluations
from sb3_sail.collapse import CollapseMonitor, CollapseWarning
from sb3_sail.compat import lunar_lander_id, resolve_env_id
from sb3_sail.demos import Demonstrations, load_demos
from sb3_sail.envs import ENV_REWARD_KEY, SAILWrapper, UnclippedActions, VecSAILWrapper
from sb3_sail.pretrain import pretrain_policy
from sb3_sail.rewards import METHODS, PAPER_METHODS, REWARD_METHODS, Discriminator, RewardMethod, SAILReward, SupportEstimator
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
