"""``SAILWrapper``: a gymnasium wrapper whose reward is the learned one."""

from __future__ import annotations

import os
from collections.abc import Iterable
from typing import Any, SupportsFloat, Union

import gymnasium as gym
import numpy as np
from gymnasium import spaces
from stable_baselines3.common.env_util import is_wrapped
from stable_baselines3.common.monitor import Monitor

from sb3_sail.absorbing import AbsorbingStateWrapper
from sb3_sail.callback import SAILCallback
from sb3_sail.demos import Demonstrations, load_demos
from sb3_sail.pairs import PairBuffer
from sb3_sail.reward import SAILReward

__all__ = ["ENV_REWARD_KEY", "SAILWrapper"]

#: ``info`` key under which the wrappers keep the environment's own reward.
ENV_REWARD_KEY = "env_reward"

DemosLike = Union[Demonstrations, str, "os.PathLike[str]", Any]


def build_reward_model(
    observation_space: spaces.Space,
    action_space: spaces.Space,
    expert_demos: DemosLike | None,
    method: str | None,
    reward_model: SAILReward | None,
    **reward_kwargs: Any,
) -> SAILReward:
    """
    Use ``reward_model`` if given (it must match the spaces; ``method`` and the reward's
    settings are its own, so they may not be given with it), else build one from the demos
    (``method`` ``None``: ``"sail-b"``).
    """
    if reward_model is not None:
        if reward_model.observation_space.shape != observation_space.shape or reward_model.action_space != action_space:
            raise ValueError(
                f"reward_model was made for {reward_model.observation_space} x {reward_model.action_space}, "
                f"but the environment has {observation_space} x {action_space}."
            )
        if method is not None and method != reward_model.method:
            raise ValueError(
                f"method={method!r} was given with a reward_model of method {reward_model.method!r}; give one or the other."
            )
        ignored = sorted(set(reward_kwargs) - {"absorbing", "max_episode_steps"})
        if expert_demos is not None or ignored:
            given = ", ".join((["expert_demos"] if expert_demos is not None else []) + ignored)
            raise ValueError(f"{given} given with a reward_model, which has its own: give one or the other.")
        if reward_kwargs.get("absorbing", False) != reward_model.absorbing:
            raise ValueError(
                f"absorbing={reward_kwargs.get('absorbing', False)} does "
                f"not match the reward_model's ({reward_model.absorbing})."
            )
        return reward_model
    if expert_demos is None:
        raise ValueError("Pass expert_demos (a path, Demonstrations or imitation trajectories) or a reward_model.")
    # SAILReward validates the demonstrations against the spaces.
    return SAILReward(observation_space, action_space, load_demos(expert_demos), method=method or "sail-b", **reward_kwargs)


def pair_buffer_for(reward_model: SAILReward) -> PairBuffer:
    """:return: the buffer a wrapper keeps its rewarded pairs in (it warns when an untrained reward gets no callback)"""
    pairs = PairBuffer(first_absorbing_only=not reward_model.records_each_absorbing_pair)
    pairs.needs_callback = reward_model.uses_discriminator and reward_model.n_disc_updates == 0
    return pairs


def step_rewards(reward_model: SAILReward, deferred: PairBuffer | None, obs: np.ndarray, acts: np.ndarray) -> np.ndarray:
    """:return: the learned reward of a step's pairs, or 0 where the callback rewards the rollout at its end (``deferred``)"""
    if deferred is None:
        return reward_model(obs, acts).astype(np.float32, copy=False)
    deferred.add(obs, acts)
    return np.zeros(len(obs), np.float32)


def _absorbing_wrapper(env: gym.Env) -> AbsorbingStateWrapper:
    while not isinstance(env, AbsorbingStateWrapper):
        env = env.env  # type: ignore[attr-defined]
    return env


def check_absorbing_states(env_states: Iterable[str], reward_model: SAILReward) -> None:
    """:raises ValueError: where an environment's absorbing state is not the one the reward model was padded with"""
    other = sorted(set(env_states) - {reward_model.absorbing_state})
    if reward_model.absorbing and other:
        raise ValueError(
            f"The environment's AbsorbingStateWrapper has absorbing_state={other[0]!r}, the reward model "
            f"absorbing_state={reward_model.absorbing_state!r}: give both the same."
        )


class SAILWrapper(gym.Wrapper):
    """
    Replace an environment's reward with a learned one (Wang et al., "Support-weighted
    Adversarial Imitation Learning", https://arxiv.org/abs/2002.08803).

    The reward of a step is ``r(s, a)`` for the observation ``s`` the agent acted on and the
    action ``a`` the environment received. The environment's own reward is kept in
    ``info["env_reward"]``; a :class:`~stable_baselines3.common.monitor.Monitor` is put *below*
    this wrapper when the environment has none, so SB3's ``rollout/ep_rew_mean`` and every
    evaluation report the task's own return.

    Train with the callback this wrapper makes, which updates the discriminator from the pairs
    rewarded here::

        env = SAILWrapper(gym.make("CartPole-v1"), demos, method="sail-b")
        model = PPO("MlpPolicy", env)
        model.learn(100_000, callback=env.callback())

    .. warning::
        Inside a ``SubprocVecEnv`` each worker would hold its own copy of the discriminator,
        which the callback cannot train: the callback refuses it. Use
        :class:`~sb3_sail.VecSAILWrapper` around the vectorised environment instead.

    :param env: the environment
    :param expert_demos: a demonstrations file, :class:`~sb3_sail.Demonstrations` or
        ``imitation`` trajectories; not needed if ``reward_model`` is given
    :param method: ``"sail-b"`` (the default), ``"sail"``, ``"gail"``, ``"gail-b"``, ``"red"``, or the
        signed ``"sail-s"``, ``"gail-s"`` (:mod:`sb3_sail.methods`); not with ``reward_model``, which has its own
    :param reward_model: an existing reward model to use (e.g. loaded to resume training)
    :param absorbing: use absorbing states (:mod:`sb3_sail.absorbing`): the environment is
        wrapped in :class:`~sb3_sail.AbsorbingStateWrapper` (below this wrapper, above the
        ``Monitor``; with the reward's ``absorbing_state``) and the expert trajectories that
        terminated are padded to the time limit
    :param reward_kwargs: passed to :class:`~sb3_sail.SAILReward`: ``disc_kwargs``,
        ``red_kwargs``, ``seed``
    """

    def __init__(
        self,
        env: gym.Env,
        expert_demos: DemosLike | None = None,
        method: str | None = None,
        reward_model: SAILReward | None = None,
        absorbing: bool = False,
        **reward_kwargs: Any,
    ) -> None:
        if not is_wrapped(env, Monitor):
            env = Monitor(env)
        if absorbing:
            if not is_wrapped(env, AbsorbingStateWrapper):
                state = reward_kwargs.get("absorbing_state", "zeros") if reward_model is None else reward_model.absorbing_state
                env = AbsorbingStateWrapper(env, absorbing_state=state)
            reward_kwargs.update(absorbing=True, max_episode_steps=_absorbing_wrapper(env).max_episode_steps)
        super().__init__(env)
        self.reward_model = build_reward_model(
            env.observation_space, env.action_space, expert_demos, method, reward_model, **reward_kwargs
        )
        if absorbing:
            check_absorbing_states([_absorbing_wrapper(env).absorbing_state], self.reward_model)
        self.pairs = pair_buffer_for(self.reward_model)
        # set by the callback during a rollout it rewards in one batch at the rollout's end
        self.deferred: PairBuffer | None = None
        self._last_obs: np.ndarray | None = None

    def reset(self, **kwargs: Any) -> tuple[Any, dict[str, Any]]:
        obs, info = self.env.reset(**kwargs)
        self._last_obs = obs
        return obs, info

    def step(self, action: Any) -> tuple[Any, SupportsFloat, bool, bool, dict[str, Any]]:
        if self._last_obs is None:
            raise gym.error.ResetNeeded("Call reset() before step().")
        obs, env_reward, terminated, truncated, info = self.env.step(action)
        prev_obs, act = np.asarray(self._last_obs)[None], np.asarray(action)[None]
        reward = float(step_rewards(self.reward_model, self.deferred, prev_obs, act)[0])
        self.pairs.add(prev_obs, act)
        info[ENV_REWARD_KEY] = env_reward
        self._last_obs = obs
        return obs, reward, terminated, truncated, info

    def callback(self, **kwargs: Any) -> SAILCallback:
        """:return: a :class:`~sb3_sail.SAILCallback` that trains this wrapper's discriminator"""
        return SAILCallback(self, **kwargs)
