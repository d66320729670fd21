"""The reward wrappers, for a gymnasium environment and for a ``VecEnv``, and the action wrapper."""

from sb3_sail.envs.actions import UnclippedActions
from sb3_sail.envs.recording import ENV_REWARD_KEY, PairRecorder
from sb3_sail.envs.vec_wrapper import VecSAILWrapper
from sb3_sail.envs.wrapper import SAILWrapper

__all__ = ["ENV_REWARD_KEY", "PairRecorder", "SAILWrapper", "UnclippedActions", "VecSAILWrapper"]
