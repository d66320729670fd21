"""
Box actions as the policy sampled them, for the learned reward: the paper's action path.

SB3 clips a Gaussian policy's sampled action to the action space before ``env.step``, so a
reward wrapper sees the clipped action, and so does the discriminator. Beyond a bound every
sample is the same action to the reward, so nothing pulls a policy mean that has drifted past a
bound back (the guide's "Wrappers and callback" gives what was measured). OpenAI baselines' TRPO
and GAIL, which made the paper's numbers, sent the sampled action to MuJoCo unclipped (the simulator clamps controls to
their range) and gave the discriminator the sampled action. :class:`UnclippedActions` does the
same: put it below the reward wrapper (``make_vec_env(env_id, wrapper_class=UnclippedActions)``,
then :class:`~sb3_sail.VecSAILWrapper`). The wrappers' ``sampled_actions`` does it without this
wrapper, taking the sampled actions from each rollout. The environment still
gets the action clipped to its bounds, so its reward and dynamics are gymnasium's, while the
reward model sees the sampled one. Evaluate through the same wrapper: SB3's ``predict`` no
longer clips to the real bounds.
"""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces

__all__ = ["UnclippedActions", "is_sampled_action_space", "sampled_action_space"]

_WIDE = float(np.finfo(np.float32).max)


def sampled_action_space(bounds: spaces.Box) -> spaces.Box:
    """:return: a Box of ``bounds``' shape that SB3 never clips to: float32's largest finite numbers (SB3 refuses inf)"""
    return spaces.Box(-_WIDE, _WIDE, bounds.shape, np.float32)


def is_sampled_action_space(space: spaces.Space) -> bool:
    """:return: whether ``space`` is :func:`sampled_action_space`'s: actions reach the reward as sampled"""
    return isinstance(space, spaces.Box) and bool(np.all(space.high >= _WIDE)) and bool(np.all(space.low <= -_WIDE))


class UnclippedActions(gym.ActionWrapper):
    """
    Declare a Box action space SB3 never clips to, and clip each action to the real bounds here.

    The declared bounds are float32's largest finite numbers (SB3 refuses infinite ones), so
    wrappers above this one, a reward wrapper included, receive the policy's sampled action.

    :param env: an environment with a ``Box`` action space
    """

    def __init__(self, env: gym.Env) -> None:
        super().__init__(env)
        if not isinstance(env.action_space, spaces.Box):
            raise TypeError(f"UnclippedActions needs a Box action space, got {env.action_space}.")
        self.bounds = env.action_space
        self.action_space = sampled_action_space(env.action_space)

    def action(self, action: Any) -> np.ndarray:
        return np.clip(np.asarray(action, dtype=self.bounds.dtype), self.bounds.low, self.bounds.high)
