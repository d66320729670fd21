"""
Behavioural-cloning initialisation: the policy's mean action fitted to the demonstrations before
adversarial training starts, so that its first rollouts follow the expert's path instead of
whatever a random network does.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import torch as th
from gymnasium import spaces
from stable_baselines3.common.base_class import BaseAlgorithm
from stable_baselines3.common.policies import ActorCriticPolicy
from stable_baselines3.common.vec_env import VecNormalize, unwrap_vec_normalize

from sb3_sail.demos import Demonstrations

__all__ = ["pretrain_policy"]


def _policy_observations(model: BaseAlgorithm, demos: Demonstrations) -> np.ndarray:
    obs = demos.obs.astype(np.float32)
    space = model.observation_space
    if isinstance(space, spaces.Box) and space.shape and obs.shape[1:] != space.shape:
        if len(space.shape) == 1 and obs.ndim == 2 and obs.shape[1] + 1 == space.shape[0]:
            # an absorbing-state indicator (sb3_sail.absorbing): 0, the expert's states are ordinary
            obs = np.concatenate([obs, np.zeros((len(obs), 1), np.float32)], axis=1)
        else:
            raise ValueError(f"The demonstrations' observations have shape {obs.shape[1:]}, the policy's {space.shape}.")
    env = model.get_env()
    normalize = unwrap_vec_normalize(env) if env is not None else None
    if isinstance(normalize, VecNormalize) and normalize.norm_obs:
        rms = normalize.obs_rms
        if isinstance(rms, dict):
            raise ValueError("pretrain_policy supports flat observations only, not Dict spaces.")
        if rms.count < 1:  # nothing seen yet: start the running statistics from the expert's states
            rms.mean, rms.var, rms.count = obs.mean(axis=0).astype(np.float64), obs.var(axis=0) + 1e-8, float(len(obs))
        obs = normalize.normalize_obs(obs)
    return obs


def pretrain_policy(
    model: BaseAlgorithm,
    demos: Demonstrations,
    gradient_steps: int = 1000,
    batch_size: int = 64,
    learning_rate: float = 1e-3,
    seed: int | None = 0,
) -> float:
    """
    Fit the mean action of ``model.policy`` to the demonstrations (mean squared error to the
    expert's actions clipped to the bounds; cross-entropy for ``Discrete`` actions), leaving the
    policy's log-std and value network as they are, so that exploration starts as wide as it
    would have. Call it after creating the model and before ``model.learn``.

    If the model's environment is a ``VecNormalize`` that has seen nothing yet, its observation
    statistics start from the demonstrations' observations (they keep updating in training), so
    the policy is fitted on the inputs it will get.

    :param model: an SB3 on-policy algorithm with a Gaussian (``Box``) or categorical
        (``Discrete``) policy, e.g. TRPO or PPO
    :param demos: the demonstrations, raw observations as the environment returns them
    :param gradient_steps: Adam steps
    :param batch_size: pairs per step
    :param learning_rate: Adam's learning rate
    :param seed: seed of the minibatches
    :return: the loss over all pairs after fitting
    """
    if gradient_steps < 0 or batch_size < 1:
        raise ValueError(f"Need gradient_steps >= 0 and batch_size >= 1, got {gradient_steps} and {batch_size}.")
    policy = model.policy
    if not isinstance(policy, ActorCriticPolicy):
        raise ValueError(f"pretrain_policy needs an actor-critic policy (TRPO, PPO, A2C), got {type(policy).__name__}.")
    action_space = model.action_space
    obs = th.as_tensor(_policy_observations(model, demos), device=policy.device)
    if isinstance(action_space, spaces.Box):
        target = th.as_tensor(np.clip(demos.acts, action_space.low, action_space.high), dtype=th.float32)
    elif isinstance(action_space, spaces.Discrete):
        target = th.as_tensor(demos.acts.reshape(-1), dtype=th.long)
    else:
        raise ValueError(f"pretrain_policy supports Box and Discrete actions, got {action_space}.")
    target = target.to(policy.device)

    def loss_of(index: th.Tensor) -> th.Tensor:
        distribution: Any = policy.get_distribution(obs[index]).distribution
        if isinstance(action_space, spaces.Box):
            return (distribution.mean - target[index].reshape(distribution.mean.shape)).pow(2).mean()
        return th.nn.functional.cross_entropy(distribution.logits, target[index])

    parameters = [p for name, p in policy.named_parameters() if name != "log_std" and p.requires_grad]
    optimizer = th.optim.Adam(parameters, lr=learning_rate)
    rng = np.random.default_rng(seed)
    policy.set_training_mode(True)
    for _ in range(gradient_steps):
        loss = loss_of(th.as_tensor(rng.integers(0, len(obs), batch_size), device=policy.device))
        optimizer.zero_grad()
        loss.backward()
        optimizer.step()
    policy.set_training_mode(False)
    with th.no_grad():
        return float(loss_of(th.arange(len(obs), device=policy.device)))
