"""
Every use of Stable-Baselines3's private attributes, gathered here so that a change in SB3 breaks one
module, and its tests (``tests/test_sb3_internals.py``, on both CI stacks), not silently the reward.

SB3 has no public route for these:

- the observations an on-policy algorithm acts on next (``_last_obs``) and whether each environment
  starts an episode there (``_last_episode_starts``): needed to bootstrap the rollout's last values
  when its rewards are written after the rollout, and to renormalise them after a cloned start
  changes a ``VecNormalize``'s statistics.

Two more uses live beside the code that needs them, and are tested here too: the replay buffer
overrides ``ReplayBuffer._get_samples`` (:mod:`sb3_sail.buffers`) to relabel each batch, and the
callback writes the rollout buffer's ``rewards`` and reads its ``actions`` (the sampled ones), which
SB3 keeps public.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from stable_baselines3.common.base_class import BaseAlgorithm

__all__ = ["last_episode_starts", "last_observations", "set_last_observations"]


def last_observations(model: BaseAlgorithm) -> Any:
    """:return: the observations the algorithm acts on next (as its policy gets them)"""
    return model._last_obs


def set_last_observations(model: BaseAlgorithm, obs: Any) -> None:
    """Replace the observations the algorithm acts on next."""
    model._last_obs = obs


def last_episode_starts(model: BaseAlgorithm) -> np.ndarray:
    """:return: whether each environment starts an episode at :func:`last_observations`"""
    return model._last_episode_starts  # type: ignore[return-value]
