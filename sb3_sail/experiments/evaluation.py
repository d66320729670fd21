"""
Evaluation on the environment's own reward: deterministic episodes on a separate environment,
and the periodic evaluation that makes a run's training curve and keeps its best policy.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import gymnasium as gym
import numpy as np
import torch as th
from stable_baselines3.common.callbacks import BaseCallback
from stable_baselines3.common.off_policy_algorithm import OffPolicyAlgorithm
from stable_baselines3.common.vec_env import VecNormalize, unwrap_vec_wrapper

__all__ = ["EvalCurveCallback", "TrainingEpisodesCallback", "evaluate", "model_policy", "random_policy"]

Policy = Callable[[np.ndarray], Any]


def evaluate(make_env: Callable[[], gym.Env], policy: Policy, episodes: int, seed: int) -> np.ndarray:
    """
    Roll ``policy`` out for ``episodes`` episodes and return the environment's returns.

    :param make_env: builds the evaluation environment (the task's own reward and termination)
    :param policy: maps one raw observation to an action
    :param episodes: number of episodes
    :param seed: seed of the first reset (the following resets continue its RNG)
    :return: returns, float array of shape ``(episodes,)``
    """
    env = make_env()
    returns = np.zeros(episodes)
    try:
        for episode in range(episodes):
            obs, _ = env.reset(seed=seed if episode == 0 else None)
            done = False
            while not done:
                obs, reward, terminated, truncated, _ = env.step(policy(obs))
                returns[episode] += float(reward)
                done = terminated or truncated
    finally:
        env.close()
    return returns


def random_policy(space: gym.Space, seed: int) -> Policy:
    """:return: a policy sampling uniformly from ``space`` (the score of 0 in normalised results)"""
    space.seed(seed)
    return lambda obs: space.sample()


def model_policy(model: Any, normalizer: VecNormalize | None = None, clip: bool = True) -> Policy:
    """
    :param model: an SB3 model
    :param normalizer: normalises the observations first, when given
    :param clip: clip Box actions to the action space, as ``predict`` does; ``False``: the
        policy's own deterministic action (a Gaussian's mean, possibly beyond the bounds)
    :return: ``model``'s deterministic policy on raw observations
    """

    def policy(raw: np.ndarray) -> Any:
        obs = raw if normalizer is None else normalizer.normalize_obs(raw)
        if clip or model.policy.squash_output or not isinstance(model.action_space, gym.spaces.Box):
            action, _ = model.predict(obs, deterministic=True)
            return action
        tensor, vectorized = model.policy.obs_to_tensor(obs)
        with th.no_grad():
            action = model.policy._predict(tensor, deterministic=True).cpu().numpy()
        return action.reshape((-1, *model.action_space.shape)) if vectorized else action.reshape(model.action_space.shape)

    return policy


class EvalCurveCallback(BaseCallback):
    """
    Every ``every`` environment steps, evaluate the current policy over ``episodes``
    deterministic episodes on ``make_env()`` and append ``(steps, mean, std)`` to
    :attr:`curve`; when the mean beats the best so far, call ``on_best(mean)`` (which saves
    a snapshot). Logged as ``eval/mean_reward`` and ``eval/best_mean_reward``.

    :param make_env: builds the evaluation environment
    :param every: environment steps between evaluations
    :param episodes: episodes per evaluation
    :param seed: seed of the evaluation episodes (the same every time, so evaluations compare)
    :param on_best: called with the new best mean
    :param curve: the curve so far (on resume)
    :param best: the best mean so far (on resume)
    :param verbose: 1 prints each evaluation
    :param obs_transform: maps the evaluation environment's observations to the policy's
        (e.g. adds the absorbing-state indicator)
    :param on_evaluation: called with ``(steps, mean)`` after each evaluation (e.g.
        :meth:`~sb3_sail.CollapseMonitor.evaluation`)
    """

    def __init__(
        self,
        make_env: Callable[[], gym.Env],
        every: int,
        episodes: int,
        seed: int,
        on_best: Callable[[float], None] | None = None,
        curve: list[list[float]] | None = None,
        best: float = -np.inf,
        verbose: int = 0,
        obs_transform: Callable[[np.ndarray], np.ndarray] | None = None,
        on_evaluation: Callable[[int, float], None] | None = None,
    ) -> None:
        super().__init__(verbose)
        self.on_evaluation = on_evaluation
        self.obs_transform = obs_transform
        self.make_env, self.every, self.episodes, self.seed = make_env, every, episodes, seed
        self.on_best = on_best
        self.curve: list[list[float]] = list(curve or [])
        self.best = best
        self._next = 0

    def _on_training_start(self) -> None:
        done = self.curve[-1][0] if self.curve else 0
        self._next = (int(done) // self.every + 1) * self.every

    def _on_step(self) -> bool:
        if self.num_timesteps >= self._next:
            self.evaluate_now()
            self._next = (self.num_timesteps // self.every + 1) * self.every
        return True

    def _on_training_end(self) -> None:
        # The curve ends where training did, and a short run still gets a best policy.
        if not self.curve or self.curve[-1][0] < self.num_timesteps:
            self.evaluate_now()

    def evaluate_now(self) -> float:
        normalizer = unwrap_vec_wrapper(self.training_env, VecNormalize)
        policy = model_policy(self.model, normalizer)
        if self.obs_transform is not None:
            transform, inner = self.obs_transform, policy

            def policy(obs):
                return inner(transform(obs))

        returns = evaluate(self.make_env, policy, self.episodes, self.seed)
        mean = float(np.mean(returns))
        self.curve.append([int(self.num_timesteps), mean, float(np.std(returns))])
        if self.on_evaluation is not None:
            self.on_evaluation(int(self.num_timesteps), mean)
        self.logger.record("eval/mean_reward", mean)
        if mean > self.best:
            self.best = mean
            if self.on_best is not None:
                self.on_best(mean)
        self.logger.record("eval/best_mean_reward", self.best)
        if self.verbose:
            print(
                f"{self.num_timesteps} steps: eval return {mean:.1f} ± {self.curve[-1][2]:.1f} (best {self.best:.1f})",
                flush=True,
            )
        return mean


class TrainingEpisodesCallback(BaseCallback):
    """
    At the end of each rollout, append ``[steps, length, return]`` to :attr:`history`: the
    means over SB3's buffer of the last 100 finished training episodes (``model.ep_info_buffer``),
    i.e. exactly what SB3 logs as ``rollout/ep_len_mean`` and ``rollout/ep_rew_mean``; for an
    off-policy algorithm, whose rollouts are single steps, only after a step that ended an episode. Under this
    package's wrappers the return is the training environment's own reward (``Monitor`` sits
    below the reward wrapper) and, with absorbing states, the length runs to the true
    termination. Long episodes where the expert's are short are the mark of survival bias.

    :param history: the rows so far (on resume)
    """

    def __init__(self, history: list[list[float]] | None = None) -> None:
        super().__init__()
        self.history: list[list[float]] = list(history or [])
        self._last_episode: Any = None

    def _on_step(self) -> bool:
        return True

    def _on_rollout_end(self) -> None:
        episodes = self.model.ep_info_buffer
        # An off-policy "rollout" is one step: a row only when an episode has ended since the last
        if isinstance(self.model, OffPolicyAlgorithm) and episodes and episodes[-1] is self._last_episode:
            return
        if episodes:
            self._last_episode = episodes[-1]
            lengths, returns = [e["l"] for e in episodes], [e["r"] for e in episodes]
            self.history.append([int(self.num_timesteps), float(np.mean(lengths)), float(np.mean(returns))])
