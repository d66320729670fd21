"""
Support-weighted Adversarial Imitation Learning (SAIL) for Stable-Baselines3: the plug-in.

These modules are what a user imports (wrappers, callback, reward model, demonstrations);
the experiment layer (:mod:`sb3_sail.experiments`) builds on them and is never imported here.
"""

from sb3_sail.absorbing import AbsorbingIndicatorWrapper, AbsorbingStateWrapper, pad_absorbing
from sb3_sail.actions import UnclippedActions
from sb3_sail.bc_regularizer import BCRegularizer
from sb3_sail.callback import SAILCallback
from sb3_sail.compat import lunar_lander_id, resolve_env_id
from sb3_sail.demos import Demonstrations, load_demos
from sb3_sail.discriminator import Discriminator
from sb3_sail.methods import METHODS, PAPER_METHODS, REWARD_METHODS, RewardMethod
from sb3_sail.pretrain import pretrain_policy
from sb3_sail.replay_buffer import SAILReplayBuffer
from sb3_sail.replay_callback import SAILReplayCallback
from sb3_sail.reward import SAILReward
from sb3_sail.support import SupportEstimator
from sb3_sail.vec_wrapper import VecSAILWrapper
from sb3_sail.version import __version__
from sb3_sail.wrapper import ENV_REWARD_KEY, SAILWrapper

__all__ = [
    "ENV_REWARD_KEY",
    "METHODS",
    "PAPER_METHODS",
    "REWARD_METHODS",
    "AbsorbingIndicatorWrapper",
    "AbsorbingStateWrapper",
    "BCRegularizer",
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
    "__version__",
    "load_demos",
    "lunar_lander_id",
    "pad_absorbing",
    "pretrain_policy",
    "resolve_env_id",
]


def __getattr__(name: str) -> object:
    # RunSpec belongs to the experiment layer (it needs yaml): importable from here as before
    # version 0.2, but only loaded when asked for, so that `import sb3_sail` stays light.
    if name == "RunSpec":
        from sb3_sail.experiments.spec import RunSpec

        return RunSpec
    raise AttributeError(f"module 'sb3_sail' has no attribute {name!r}")
