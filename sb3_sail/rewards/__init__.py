"""The learned reward: the reward model, its methods, the discriminator and the support estimate (RED)."""

from sb3_sail.rewards.discriminator import Discriminator
from sb3_sail.rewards.methods import METHODS, PAPER_METHODS, REWARD_METHODS, RewardMethod, get_method
from sb3_sail.rewards.model import SAILReward, combine
from sb3_sail.rewards.support import SupportEstimator

__all__ = [
    "METHODS",
    "PAPER_METHODS",
    "REWARD_METHODS",
    "Discriminator",
    "RewardMethod",
    "SAILReward",
    "SupportEstimator",
    "combine",
    "get_method",
]
