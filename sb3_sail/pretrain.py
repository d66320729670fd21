"""
Behavioural-cloning initialisation: the policy's mean action fitted to the demonstrations before
adversarial training starts, so that its first rollouts follow the expert's path instead of
whatever a random network does.
"""

from __future__ import annotations

import dataclasses
from typing import Any

import numpy as np
import torch as th
from gymnasium import spaces
from stable_baselines3.common.base_class import BaseAlgorithm
from stable_baselines3.common.policies import ActorCriticPolicy
from stable_baselines3.common.running_mean_std import RunningMeanStd
from stable_baselines3.common.vec_env import VecNormalize, unwrap_vec_normalize

from sb3_sail.absorbing import AbsorbingIndicatorWrapper, AbsorbingStateWrapper
from sb3_sail.demos.demonstrations import Demonstrations
from sb3_sail.sb3_internals import set_last_observations

__all__ = ["PolicyCloner", "clone_at_training_start", "pretrain_policy"]


def _has_absorbing_indicator(model: BaseAlgorithm) -> bool:
    """:return: whether the model's environments add the absorbing-state indicator to the observations"""
    env = model.get_env()
    if env is None:
        return False
    return any(any(env.env_is_wrapped(wrapper)) for wrapper in (AbsorbingStateWrapper, AbsorbingIndicatorWrapper))


def _policy_demos(model: BaseAlgorithm, demos: Demonstrations) -> Demonstrations:
    """
    :return: the demonstrations as the policy sees them (with the absorbing-state indicator, 0,
        where the environment adds one), validated against the model's spaces
    """
    space = model.observation_space
    if isinstance(space, spaces.Box) and len(space.shape) == 1 and demos.obs.ndim == 2:
        if demos.obs.shape[1] + 1 == space.shape[0] and _has_absorbing_indicator(model):
            # an absorbing-state indicator (sb3_sail.absorbing): 0, the expert's states are ordinary
            obs = np.concatenate([demos.obs, np.zeros((len(demos.obs), 1), demos.obs.dtype)], axis=1)
            demos = dataclasses.replace(demos, obs=obs)
    return demos.validate(space, model.action_space)


def _policy_observations(model: BaseAlgorithm, obs: np.ndarray) -> np.ndarray:
    """:return: the observations normalised as the policy gets them (a ``VecNormalize``'s statistics)"""
    obs = obs.astype(np.float32)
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


class PolicyCloner:
    """
    Behavioural-cloning steps on an actor-critic policy, shared by :func:`pretrain_policy` and
    :class:`~sb3_sail.callbacks.BCRegularizer`: one Adam optimiser over the policy's
    action network (never its log-std or value network), its minibatches drawn from the
    demonstrations. The observations are normalised again at each call, so a ``VecNormalize``
    whose statistics move in training is followed.

    :param model: an SB3 on-policy algorithm with a ``Box`` or ``Discrete`` action space
    :param demos: the demonstrations, raw observations as the environment returns them
    :param batch_size: pairs per step
    :param learning_rate: Adam's learning rate
    :param seed: seed of the minibatches
    :param caller: named in the errors
    """

    def __init__(
        self,
        model: BaseAlgorithm,
        demos: Demonstrations,
        batch_size: int = 64,
        learning_rate: float = 1e-3,
        seed: int | None = 0,
        caller: str = "PolicyCloner",
    ) -> None:
        if batch_size < 1 or learning_rate <= 0:
            raise ValueError(f"Need batch_size >= 1 and learning_rate > 0, got {batch_size} and {learning_rate}.")
        policy = model.policy
        if not isinstance(policy, ActorCriticPolicy):
            raise ValueError(f"{caller} needs an actor-critic policy (TRPO, PPO, A2C), got {type(policy).__name__}.")
        action_space = model.action_space
        if not isinstance(action_space, (spaces.Box, spaces.Discrete)):
            raise ValueError(f"{caller} supports Box and Discrete actions, got {action_space}.")
        if not isinstance(model.observation_space, spaces.Box):
            raise ValueError(f"{caller} supports Box observations, got {model.observation_space}.")
        demos = _policy_demos(model, demos)  # refuses demonstrations that do not fit now, not at the first step
        if isinstance(action_space, spaces.Box):
            target = th.as_tensor(np.clip(demos.acts, action_space.low, action_space.high), dtype=th.float32)
        else:
            target = th.as_tensor(demos.acts.reshape(-1), dtype=th.long)
        self.model, self.demos, self.policy, self.batch_size = model, demos, policy, batch_size
        self.continuous = isinstance(action_space, spaces.Box)
        self.target = target.to(policy.device)
        parameters = [p for name, p in policy.named_parameters() if name != "log_std" and p.requires_grad]
        self.optimizer = th.optim.Adam(parameters, lr=learning_rate)
        self.rng = np.random.default_rng(seed)

    def _loss_of(self, obs: th.Tensor, index: th.Tensor) -> th.Tensor:
        distribution: Any = self.policy.get_distribution(obs[index]).distribution
        if self.continuous:
            return (distribution.mean - self.target[index].reshape(distribution.mean.shape)).pow(2).mean()
        return th.nn.functional.cross_entropy(distribution.logits, self.target[index])

    def _observations(self) -> th.Tensor:
        return th.as_tensor(_policy_observations(self.model, self.demos.obs), device=self.policy.device)

    def fit(self, gradient_steps: int, learning_rate: float | None = None) -> None:
        """
        :param gradient_steps: Adam steps
        :param learning_rate: this call's learning rate (default: the one given at creation)
        """
        if learning_rate is not None:
            for group in self.optimizer.param_groups:
                group["lr"] = learning_rate
        obs = self._observations()
        training = self.policy.training
        self.policy.set_training_mode(True)
        for _ in range(gradient_steps):
            loss = self._loss_of(obs, th.as_tensor(self.rng.integers(0, len(obs), self.batch_size), device=obs.device))
            self.optimizer.zero_grad()
            loss.backward()
            self.optimizer.step()
        self.policy.set_training_mode(training)

    def loss(self) -> float:
        """:return: the cloning loss over all pairs"""
        obs = self._observations()
        with th.no_grad():
            return float(self._loss_of(obs, th.arange(len(obs), device=obs.device)))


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
    if gradient_steps < 0:
        raise ValueError(f"Need gradient_steps >= 0, got {gradient_steps}.")
    cloner = PolicyCloner(model, demos, batch_size, learning_rate, seed, "pretrain_policy")
    cloner.fit(gradient_steps)
    return cloner.loss()


def clone_at_training_start(model: BaseAlgorithm, demos: Demonstrations, gradient_steps: int, seed: int | None = 0) -> float:
    """
    :func:`pretrain_policy` from inside ``learn``, once its environment has been reset (a callback's
    start), as if it had been called before ``learn``: a ``VecNormalize`` that has seen only the
    reset's observations starts its statistics from the demonstrations, then takes those
    observations in, and the algorithm's next observations are normalised with the result.

    :return: the loss over all pairs after fitting
    """
    env = model.get_env()
    normalize = unwrap_vec_normalize(env) if env is not None else None
    reset_only = (
        isinstance(normalize, VecNormalize)
        and normalize.norm_obs
        and normalize.training
        and isinstance(normalize.obs_rms, RunningMeanStd)
        and normalize.obs_rms.count < normalize.num_envs + 1
    )
    if not reset_only:
        return pretrain_policy(model, demos, gradient_steps, seed=seed)
    assert isinstance(normalize, VecNormalize) and isinstance(normalize.obs_rms, RunningMeanStd)
    original = normalize.get_original_obs()
    normalize.obs_rms = RunningMeanStd(shape=normalize.obs_rms.mean.shape)  # nothing seen: pretrain_policy seeds it
    loss = pretrain_policy(model, demos, gradient_steps, seed=seed)
    normalize.obs_rms.update(original)
    set_last_observations(model, normalize.normalize_obs(original))
    return loss
