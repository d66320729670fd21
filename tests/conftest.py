from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest
import torch as th
from stable_baselines3.common.callbacks import BaseCallback

from sb3_sail import Demonstrations, lunar_lander_id
from sb3_sail.demos.rollouts import collect_demos, lunar_lander_heuristic

# One thread: the networks are small, and two test processes (CI's stages, xdist) would oversubscribe.
th.set_num_threads(1)

# Small networks and short fits keep the suite fast; the behaviour under test does not depend on size.
FAST_RED = {"epochs": 30, "target_arch": (64, 64), "predictor_arch": (64,), "output_dim": 32}


def cartpole_expert(obs: np.ndarray) -> int:
    """A scripted controller that balances CartPole for the full 500 steps."""
    x, v, theta, omega = obs
    return int(theta + 0.5 * omega + 0.01 * x + 0.1 * v > 0)


@pytest.fixture(scope="session")
def cartpole_demos() -> Demonstrations:
    return collect_demos(gym.make("CartPole-v1"), cartpole_expert, n_episodes=6, seed=0)


@pytest.fixture(scope="session")
def lunar_demos() -> Demonstrations:
    pytest.importorskip("Box2D")
    env = gym.make(lunar_lander_id())
    return collect_demos(env, lunar_lander_heuristic(env), n_episodes=8, seed=0)


@pytest.fixture
def pendulum_env() -> gym.Env:
    return gym.make("Pendulum-v1")


@pytest.fixture
def random_box_demos() -> Demonstrations:
    rng = np.random.default_rng(0)
    obs = rng.normal(size=(120, 3)).astype(np.float32)
    acts = rng.uniform(-2, 2, size=(120, 1)).astype(np.float32)
    return Demonstrations.from_arrays(obs, acts, [40, 40, 40])


class StopAt(BaseCallback):
    """Stands for a session stopped once training passed ``steps`` (after a checkpoint there)."""

    def __init__(self, steps: int) -> None:
        super().__init__()
        self.steps = steps

    def _on_step(self) -> bool:
        return self.num_timesteps < self.steps


def pendulum_expert(obs: np.ndarray) -> np.ndarray:
    """A scripted swing-up: energy pumping, then a PD controller upright (return about -140 to -180)."""
    cos, sin, speed = obs
    if cos > 0.85:
        torque = -10.0 * np.arctan2(sin, cos) - 2.0 * speed
    else:
        energy = 0.5 * speed**2 - 15.0 * (1.0 - cos)  # 0 upright at rest
        torque = -0.5 * energy * speed if abs(speed) > 0.1 else 1.0
    return np.clip([torque], -2.0, 2.0).astype(np.float32)


@pytest.fixture(scope="session")
def pendulum_demos() -> Demonstrations:
    return collect_demos(gym.make("Pendulum-v1"), pendulum_expert, n_episodes=10, seed=100)
