"""``VecSAILWrapper``: the learned reward for a whole ``VecEnv``, computed in the main process."""

from __future__ import annotations

from typing import Any

import numpy as np
from stable_baselines3.common.monitor import Monitor
from stable_baselines3.common.vec_env import (
    VecEnv,
    VecEnvWrapper,
    VecMonitor,
    VecNormalize,
    unwrap_vec_wrapper,
)
from stable_baselines3.common.vec_env.base_vec_env import VecEnvObs, VecEnvStepReturn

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

__all__ = ["VecSAILWrapper"]


class VecSAILWrapper(PairRecorder, VecEnvWrapper):
    """
    Replace the rewards of a ``VecEnv`` with a learned one, all environments of a step in one
    batch. The reward model lives in the main process, so this is correct with
    ``SubprocVecEnv`` too (per-process copies of a discriminator would silently go stale).

    Put it directly on the vectorised environment and *under* ``VecNormalize``, so the reward
    sees raw observations, as the expert's were recorded::

        venv = VecSAILWrapper(make_vec_env("Hopper-v4", n_envs=8), demos)
        venv = VecNormalize(venv, norm_reward=False)
        model = TRPO("MlpPolicy", venv)
        model.learn(1_000_000, callback=venv.callback())  # VecNormalize forwards .callback

    The environment's reward is kept in ``infos[i]["env_reward"]``. When the environments
    have no ``Monitor``, a ``VecMonitor`` is put below this wrapper, so SB3 logs the task's own
    return.

    :param venv: the vectorised environment (must not be wrapped in ``VecNormalize``)
    :param expert_demos: a demonstrations file, :class:`~sb3_sail.Demonstrations` or
        ``imitation`` trajectories; not needed if ``reward_model`` is given
    :param method: ``"sail-b"`` (the default), ``"sail"``, ``"gail"``, ``"gail-b"``, ``"red"``, or the
        signed ``"sail-s"``, ``"gail-s"`` (:mod:`sb3_sail.rewards.methods`); not with ``reward_model``, which has its own
    :param reward_model: an existing reward model to use
    :param absorbing: use absorbing states (:mod:`sb3_sail.absorbing`); the environments must
        be wrapped in :class:`~sb3_sail.AbsorbingStateWrapper`
        (``make_vec_env(..., wrapper_class=AbsorbingStateWrapper)``)
    :param outside_training: the reward served while no :class:`~sb3_sail.SAILCallback` is
        training this wrapper (before or after ``learn``, or in a copy made for evaluation, such
        as rl-baselines3-zoo's ``enjoy``, whose reward model is untrained): ``"learned"`` (the
        default) or ``"env"``, the environment's own, so that what is printed is the task's return
    :param sampled_actions: the reward sees the Box actions the policy sampled, unclipped (the
        environments still get them clipped to their bounds): :class:`~sb3_sail.SAILCallback` takes them
        from each rollout. ``None``: the recipe's choice (:class:`~sb3_sail.recipe.Recipe`: on for
        gymnasium's MuJoCo tasks with a support term), or the ``reward_model``'s
    :param expert_actions: with sampled actions, the expert's actions the reward sees: ``"executed"``
        (the default, clipped to the bounds) or ``"recorded"``
    :param reward_kwargs: passed to :class:`~sb3_sail.SAILReward`: ``disc_kwargs``, ``red_kwargs``, ``seed`` (without
        it, the algorithm's when training starts: the callback makes the reward model again under that seed)
    """

    def __init__(
        self,
        venv: VecEnv,
        expert_demos: DemosLike | None = None,
        method: str | None = None,
        reward_model: SAILReward | None = None,
        absorbing: bool = False,
        outside_training: str = "learned",
        sampled_actions: bool | None = None,
        expert_actions: str = "executed",
        **reward_kwargs: Any,
    ) -> None:
        if unwrap_vec_wrapper(venv, VecNormalize) is not None:
            raise ValueError(
                "VecSAILWrapper must sit below VecNormalize, so that the reward sees raw observations "
                "like the expert's: use VecNormalize(VecSAILWrapper(venv, demos)), not the other way round."
            )
        if absorbing:
            if not all(venv.env_is_wrapped(AbsorbingStateWrapper)):
                raise ValueError(
                    "absorbing=True needs every environment wrapped in AbsorbingStateWrapper: "
                    "make_vec_env(env_id, n_envs, wrapper_class=AbsorbingStateWrapper)."
                )
            limits = set(venv.get_attr("max_episode_steps"))
            if len(limits) != 1:
                raise ValueError(f"The environments have different time limits {sorted(limits)}; absorbing states need one.")
            reward_kwargs.update(absorbing=True, max_episode_steps=limits.pop())
        if unwrap_vec_wrapper(venv, VecMonitor) is None and not all(venv.env_is_wrapped(Monitor)):
            venv = VecMonitor(venv)
        try:  # the task's id, to compare with the demonstrations' (a VecEnv of other kinds may not say)
            spec = venv.get_attr("spec", [0])[0]
        except (AttributeError, NotImplementedError):
            spec = None
        env_id = getattr(spec, "id", None)
        unclipped = None
        if all(venv.env_is_wrapped(UnclippedActions)):  # the reward sees sampled actions: the real bounds count
            unclipped = venv.env_method("get_wrapper_attr", "bounds", indices=[0])[0]
        actions = action_setup(venv.action_space, unclipped, sampled_actions, expert_actions, env_id, method, reward_model)
        super().__init__(venv)
        self._init_recording(
            build_reward_model(
                venv.observation_space,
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
            check_absorbing_states(venv.get_attr("absorbing_state"), self.reward_model)
        self._last_obs: Any = None  # the last observations (VecEnvObs), the pairs' states
        self._actions: np.ndarray | None = None

    def reset(self) -> VecEnvObs:
        obs = self.venv.reset()
        self._last_obs = obs
        return obs

    def step_async(self, actions: np.ndarray) -> None:
        self._actions = np.array(actions, copy=True)
        self.venv.step_async(actions)

    def step_wait(self) -> VecEnvStepReturn:
        obs, env_rewards, dones, infos = self.venv.step_wait()
        if self._last_obs is None or self._actions is None:
            raise RuntimeError("Call reset() before step().")
        # Auto-reset returns the next episode's first observation in obs, but the pair that
        # earned this reward is the previous observation and this action.
        rewards = self._reward(self._last_obs, self._actions, env_rewards)
        for info, env_reward in zip(infos, env_rewards, strict=False):
            info[ENV_REWARD_KEY] = float(env_reward)
        self._last_obs = obs
        return obs, rewards, dones, infos
