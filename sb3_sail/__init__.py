"""Support-weighted Adversarial Imitation Learning (SAIL) for Stable-Baselines3."""

from sb3_sail.absorbing import AbsorbingStateWrapper, pad_absorbing
from sb3_sail.callback import SAILCallback
from sb3_sail.compat import lunar_lander_id, resolve_env_id
from sb3_sail.demos import Demonstrations, load_demos
from sb3_sail.discriminator import Discriminator
from sb3_sail.reward import METHODS, SAILReward
from sb3_sail.spec import RunSpec
from sb3_sail.support import SupportEstimator
from sb3_sail.vec_wrapper import VecSAILWrapper
from sb3_sail.version import __version__
from sb3_sail.wrapper import ENV_REWARD_KEY, SAILWrapper

__all__ = [
    "ENV_REWARD_KEY",
    "METHODS",
    "AbsorbingStateWrapper",
    "Demonstrations",
    "Discriminator",
    "RunSpec",
    "SAILCallback",
    "SAILReward",
    "SAILWrapper",
    "SupportEstimator",
    "VecSAILWrapper",
    "__version__",
    "load_demos",
    "lunar_lander_id",
    "pad_absorbing",
    "resolve_env_id",
]
