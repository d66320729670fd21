"""What a run may be asked for by name, without importing torch or Stable-Baselines3 (the ``sb3-sail`` command's choices)."""

from __future__ import annotations

from sb3_sail.rewards.methods import METHODS

__all__ = ["ALL_METHODS", "VARIANTS"]

#: BC (imitation's, no reward) and the reward methods, the paper's first in its order
ALL_METHODS = ("bc", *METHODS)
#: LunarLander's variants (:mod:`sb3_sail.experiments.lunar_lander`, which needs Box2D)
VARIANTS = ("default", "no-terminal", "goal-terminal")
