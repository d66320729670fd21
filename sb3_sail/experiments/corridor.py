"""
A toy task where success ends the episode, as a landing ends LunarLander's: survival bias in
miniature, cheap enough for a test.

The agent walks a corridor of cells ``0..length``, starting at 0; action 0 steps left (not past
0), 1 steps right, 2 "crashes". Reaching the last cell ends the episode with environment reward
1, a crash ends it with -1; otherwise the reward is 0 and ``TimeLimit`` truncates at 60 steps.
The observation is the one-hot cell. The expert walks right, reaching the goal in ``length``
steps. A learned reward that pays every step (the paper's) can make walking back and forth to
the time limit worth more than the goal; one that charges agent-like steps can make crashing
at once worth more. Registered as::

    gym.make("sb3_sail.experiments.corridor:Corridor-v0")
"""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces

__all__ = ["CORRIDOR_ID", "Corridor", "corridor_expert"]

CORRIDOR_ID = "sb3_sail.experiments.corridor:Corridor-v0"
LEFT, RIGHT, CRASH = 0, 1, 2


class Corridor(gym.Env[np.ndarray, int]):
    """
    :param length: cells from the start to the goal
    """

    def __init__(self, length: int = 6) -> None:
        if length < 1:
            raise ValueError(f"Corridor needs length >= 1, got {length}.")
        self.length = length
        self.observation_space = spaces.Box(0.0, 1.0, (length + 1,), np.float32)
        self.action_space = spaces.Discrete(3)  # type: ignore[assignment]  # gymnasium types it Space[int], Discrete's is int64
        self.x = 0

    def _obs(self) -> np.ndarray:
        return np.eye(self.length + 1, dtype=np.float32)[self.x]

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None) -> tuple[np.ndarray, dict[str, Any]]:
        super().reset(seed=seed)
        self.x = 0
        return self._obs(), {}

    def step(self, action: int) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        if action == CRASH:
            return self._obs(), -1.0, True, False, {"outcome": "crashed"}
        self.x = max(0, self.x + (1 if action == RIGHT else -1))
        at_goal = self.x == self.length
        return self._obs(), float(at_goal), at_goal, False, {"outcome": "goal"} if at_goal else {}


def corridor_expert(obs: np.ndarray) -> int:
    """:return: the expert's action: right, always"""
    return RIGHT


if CORRIDOR_ID.split(":")[1] not in gym.envs.registry:
    gym.register(CORRIDOR_ID.split(":")[1], entry_point=f"{__name__}:Corridor", max_episode_steps=60)
