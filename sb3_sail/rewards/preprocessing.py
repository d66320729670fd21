"""
Turning (observation, action) pairs into the flat float inputs of the reward networks.

Expert pairs and agent pairs go through the same function (invariant 1 of the design notes):
Box actions are clipped to the space's bounds, because that is what the environment executes
whatever the policy sampled or the expert recorded; Discrete actions are one-hot encoded.
"""

from __future__ import annotations

import numpy as np
from gymnasium import spaces

_F32_MAX = float(np.finfo(np.float32).max)

__all__ = ["action_dim", "check_spaces", "obs_dim", "pair_features", "preprocess_actions", "preprocess_obs"]


def check_spaces(observation_space: spaces.Space, action_space: spaces.Space) -> None:
    """
    Raise a ``TypeError`` for spaces the reward model cannot take.

    :param observation_space: must be a ``Box``
    :param action_space: must be a ``Box`` or a ``Discrete``
    """
    if not isinstance(observation_space, spaces.Box):
        raise TypeError(f"sb3-sail needs a Box observation space, got {observation_space}.")
    if not isinstance(action_space, (spaces.Box, spaces.Discrete)):
        raise TypeError(f"sb3-sail needs a Box or Discrete action space, got {action_space}.")


def obs_dim(observation_space: spaces.Space) -> int:
    """:return: the length of a flattened observation"""
    return int(np.prod(observation_space.shape or ()))


def action_dim(action_space: spaces.Space) -> int:
    """:return: the length of a preprocessed action (``n`` for ``Discrete(n)``)"""
    if isinstance(action_space, spaces.Discrete):
        return int(action_space.n)
    if not isinstance(action_space, spaces.Box):
        raise TypeError(f"sb3-sail needs a Box or Discrete action space, got {action_space}.")
    return int(np.prod(action_space.shape))


def preprocess_obs(observation_space: spaces.Space, obs: np.ndarray) -> np.ndarray:
    """
    :param observation_space: the environment's observation space
    :param obs: observations, shape ``(N, *observation_space.shape)``
    :return: float32 array of shape ``(N, obs_dim)``; finite values beyond float32's range are
        clipped to it instead of becoming inf (NaN and inf stay what they are)
    """
    obs = np.asarray(obs)
    if obs.dtype != np.float32:
        # the common case in one pass (every step calls this): finite and within float32's range
        if obs.size and obs.dtype.kind in "fiu" and float(np.abs(obs).max()) <= _F32_MAX:
            return obs.astype(np.float32).reshape(len(obs), -1)
        wide = obs.astype(np.float64)
        with np.errstate(invalid="ignore"):
            obs = np.where(np.isfinite(wide), np.clip(wide, -_F32_MAX, _F32_MAX), wide).astype(np.float32)
    return obs.reshape(len(obs), -1)


def preprocess_actions(action_space: spaces.Space, acts: np.ndarray) -> np.ndarray:
    """
    :param action_space: the environment's action space
    :param acts: actions, shape ``(N, *action_space.shape)`` (``(N,)`` or ``(N, 1)`` for Discrete)
    :return: float32 array of shape ``(N, action_dim)``: clipped Box actions or one-hot Discrete ones
    """
    acts = np.asarray(acts)
    if isinstance(action_space, spaces.Discrete):
        index = acts.reshape(len(acts)).astype(np.int64) - int(action_space.start)
        one_hot = np.zeros((len(index), int(action_space.n)), dtype=np.float32)
        one_hot[np.arange(len(index)), index] = 1.0
        return one_hot
    if not isinstance(action_space, spaces.Box):
        raise TypeError(f"sb3-sail needs a Box or Discrete action space, got {action_space}.")
    clipped = np.clip(acts.astype(np.float32).reshape(len(acts), *action_space.shape), action_space.low, action_space.high)
    return clipped.reshape(len(acts), -1)


def pair_features(
    observation_space: spaces.Space, action_space: spaces.Space, obs: np.ndarray, acts: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """:return: ``(preprocess_obs(obs), preprocess_actions(acts))``"""
    if len(obs) != len(acts):
        raise ValueError(f"Got {len(obs)} observations but {len(acts)} actions.")
    return preprocess_obs(observation_space, obs), preprocess_actions(action_space, acts)
