"""The learned reward: the reward model, its methods, the discriminator and the support estimate (RED)."""

from typing import TYPE_CHECKING

from sb3_sail._lazy import lazy_exports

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

_MODULES = {
    "Discriminator": "sb3_sail.rewards.discriminator",
    "METHODS": "sb3_sail.rewards.methods",
    "PAPER_METHODS": "sb3_sail.rewards.methods",
    "REWARD_METHODS": "sb3_sail.rewards.methods",
    "RewardMethod": "sb3_sail.rewards.methods",
    "get_method": "sb3_sail.rewards.methods",
    "SAILReward": "sb3_sail.rewards.model",
    "combine": "sb3_sail.rewards.model",
    "SupportEstimator": "sb3_sail.rewards.support",
}
__getattr__, __dir__ = lazy_exports(__name__, _MODULES)

if TYPE_CHECKING:
    from sb3_sail.rewards.discriminator import Discriminator
    from sb3_sail.rewards.methods import METHODS, PAPER_METHODS, REWARD_METHODS, RewardMethod, get_method
    from sb3_sail.rewards.model import SAILReward, combine
    from sb3_sail.rewards.support import SupportEstimator
