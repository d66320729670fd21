"""Recording demonstrations from an expert: a policy function or an SB3 model."""

from __future__ import annotations

import platform
from collections.abc import Callable
from typing import Any

import gymnasium as gym
import numpy as np

from sb3_sail.demos.demonstrations import Demonstrations
from sb3_sail.version import __version__

__all__ = ["collect_demos", "lunar_lander_heuristic", "package_versions"]

Policy = Callable[[np.ndarray], Any] | Any


def _act(policy: Policy, obs: np.ndarray, deterministic: bool) -> Any:
    if hasattr(policy, "predict"):  # an SB3 model or policy
        action, _ = policy.predict(obs, deterministic=deterministic)
        return action
    return policy(obs)


def package_versions() -> dict[str, str]:
    from importlib import metadata

    versions = {"sb3_sail": __version__, "python": platform.python_version()}
    for package in ("gymnasium", "numpy", "stable-baselines3", "torch", "mujoco", "box2d"):
        try:
            versions[package] = metadata.version(package)
        except metadata.PackageNotFoundError:
            pass
    return versions


def collect_demos(
    env: gym.Env,
    policy: Policy,
    n_episodes: int,
    seed: int | None = 0,
    deterministic: bool = True,
    metadata: dict[str, Any] | None = None,
) -> Demonstrations:
    """
    Roll a policy out for whole episodes and record every (observation, action) pair.

    :param env: a single (not vectorised) environment; its reward is recorded as the return
    :param policy: a function ``obs -> action`` or anything with SB3's ``predict``
    :param n_episodes: number of episodes (trajectories)
    :param seed: seed of the first ``reset`` and of the action space's sampling; later episodes
        continue the environment's RNG
    :param deterministic: passed to ``predict``
    :param metadata: extra metadata to store; env id, returns and versions are added
    """
    if n_episodes < 1:
        raise ValueError(f"n_episodes must be >= 1, got {n_episodes}.")
    obs_list, act_list, lengths, terminal, returns = [], [], [], [], []
    obs, _ = env.reset(seed=seed)
    if seed is not None:  # a policy of env.action_space.sample() is then reproducible too
        env.action_space.seed(seed)
    for _ in range(n_episodes):
        total, length, done = 0.0, 0, False
        while not done:
            action = _act(policy, obs, deterministic)
            obs_list.append(np.asarray(obs))
            act_list.append(np.asarray(action))
            obs, reward, term, trunc, _ = env.step(action)
            total, length, done = total + float(reward), length + 1, term or trunc
        lengths.append(length)
        terminal.append(bool(term))
        returns.append(total)
        obs, _ = env.reset()
    spec = env.spec
    info = {
        "env_id": spec.id if spec is not None else None,
        "n_episodes": n_episodes,
        "seed": seed,
        "deterministic": deterministic,
        "return_mean": float(np.mean(returns)),
        "return_std": float(np.std(returns)),
        "versions": package_versions(),
        **(metadata or {}),
    }
    return Demonstrations.from_arrays(
        np.stack(obs_list), np.stack(act_list), lengths, terminal=terminal, returns=returns, metadata=info
    )


def lunar_lander_heuristic(env: gym.Env) -> Callable[[np.ndarray], int]:
    """
    :param env: a LunarLander environment (discrete)
    :return: gymnasium's built-in heuristic controller as a policy function
    """
    from gymnasium.envs.box2d.lunar_lander import heuristic

    base = env.unwrapped
    return lambda obs: int(heuristic(base, obs))
