"""``SAILWrapper``: a gymnasium wrapper whose reward is the learned one."""

from __future__ import annotations

from typing import Any, SupportsFloat, TypeVar

import gymnasium as gym
import numpy as np
from stable_baselines3.common.env_util import is_wrapped
from stable_baselines3.common.monitor import Monitor

from sb3_sail.absorbing import AbsorbingStateWrapper
from sb3_sail.envs.actions import UnclippedActions
from sb3_sail.envs.recording import (
    ENV_REWARD_KEY,
    DemosLike,
    PairRecorder,
    action_setup,
    build_reward_model,
    check_absorbing_states,
)
from sb3_sail.rewards import SAILReward

WrapperT = TypeVar("WrapperT", bound=gym.Wrapper)

__all__ = ["SAILWrapper"]


def _find_wrapper(env: gym.Env, kind: type[WrapperT]) -> WrapperT | None:
    """:return: the outermost wrapper of type ``kind`` in ``env``'s chain, ``None`` if there is none"""
    while isinstance(env, gym.Wrapper):
        if isinstance(env, kind):
            return env
        env = env.env
    return None


def _absorbing_wrapper(env: gym.Env) -> AbsorbingStateWrapper:
    while not isinstance(env, AbsorbingStateWrapper):
        env = env.env  # type: ignore[attr-defined]
    return env


class SAILWrapper(PairRecorder, gym.Wrapper):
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
        signed ``"sail-s"``, ``"gail-s"`` (:mod:`sb3_sail.rewards.methods`); not with ``reward_model``, which has its own
    :param reward_model: an existing reward model to use (e.g. loaded to resume training)
    :param absorbing: use absorbing states (:mod:`sb3_sail.absorbing`): the environment is
        wrapped in :class:`~sb3_sail.AbsorbingStateWrapper` (below this wrapper, above the
        ``Monitor``; with the reward's ``absorbing_state``) and the expert trajectories that
        terminated are padded to the time limit
    :param outside_training: the reward served while no :class:`~sb3_sail.SAILCallback` is
        training this wrapper (before or after ``learn``, or in a copy made for evaluation, such
        as rl-baselines3-zoo's ``enjoy``, whose reward model is untrained): ``"learned"`` (the
        default) or ``"env"``, the environment's own, so that what is printed is the task's return
    :param sampled_actions: the reward sees the Box actions the policy sampled, unclipped (the
        environment still gets them clipped to its bounds): :class:`~sb3_sail.SAILCallback` takes them
        from each rollout. ``None``: the recipe's choice (:class:`~sb3_sail.recipe.Recipe`: on for
        gymnasium's MuJoCo tasks with a support term), or the ``reward_model``'s
    :param expert_actions: with sampled actions, the expert's actions the reward sees: ``"executed"``
        (the default, clipped to the bounds) or ``"recorded"``
    :param reward_kwargs: passed to :class:`~sb3_sail.SAILReward`: ``disc_kwargs``,
        ``red_kwargs``, ``seed`` (without it, the algorithm's when training starts: the callback
        makes the reward model again under that seed)
    """

    def __init__(
        self,
        env: gym.Env,
        expert_demos: DemosLike | None = None,
        method: str | None = None,
        reward_model: SAILReward | None = None,
        absorbing: bool = False,
        outside_training: str = "learned",
        sampled_actions: bool | None = None,
        expert_actions: str = "executed",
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
        unclipped = _find_wrapper(env, UnclippedActions)
        env_id = env.spec.id if env.spec is not None else None
        bounds = unclipped.bounds if unclipped is not None else None
        actions = action_setup(env.action_space, bounds, sampled_actions, expert_actions, env_id, method, reward_model)
        self._init_recording(
            build_reward_model(
                env.observation_space,
                actions.reward_space,
                expert_demos,
                method,
                reward_model,
                env_id=env_id,
                real_bounds=actions.real_bounds,
                expert_actions=expert_actions,
                **reward_kwargs,
            ),
            outside_training,
            env_id,
            actions.from_rollouts,
        )
        if absorbing:
            check_absorbing_states([_absorbing_wrapper(env).absorbing_state], self.reward_model)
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
        reward = float(self._reward(prev_obs, act, np.asarray([env_reward]))[0])
        info[ENV_REWARD_KEY] = env_reward
        self._last_obs = obs
        return obs, reward, terminated, truncated, info
