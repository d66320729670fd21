"""What both reward wrappers share: building the reward model, and recording the pairs they reward."""

from __future__ import annotations

import os
import warnings
from collections.abc import Iterable
from typing import Any, NamedTuple, Union

import numpy as np
from gymnasium import spaces

from sb3_sail.absorbing import unpad_absorbing
from sb3_sail.callbacks import SAILCallback
from sb3_sail.demos import Demonstrations, load_demos
from sb3_sail.demos.demonstrations import check_demos_task
from sb3_sail.envs.actions import is_sampled_action_space, sampled_action_space
from sb3_sail.envs.pairs import PairBuffer
from sb3_sail.recipe import EXPERT_ACTIONS, Recipe
from sb3_sail.rewards import SAILReward

__all__ = ["ENV_REWARD_KEY", "ActionSetup", "PairRecorder", "action_setup", "build_reward_model", "check_absorbing_states"]

#: ``info`` key under which the wrappers keep the environment's own reward.
ENV_REWARD_KEY = "env_reward"

DemosLike = Union[Demonstrations, str, "os.PathLike[str]", Any]


class ActionSetup(NamedTuple):
    """The actions a reward wrapper's reward sees."""

    #: the action space the reward model is built with (wider than the environment's where it sees sampled actions)
    reward_space: spaces.Space
    #: the environment's own bounds, where the reward sees the sampled actions (``None``: it sees them clipped)
    real_bounds: spaces.Box | None
    #: whether the callback gives the reward each rollout's sampled actions (they do not pass the wrapper)
    from_rollouts: bool


def action_setup(
    action_space: spaces.Space,
    unclipped_bounds: spaces.Box | None,
    sampled_actions: bool | None,
    expert_actions: str,
    env_id: str | None,
    method: str | None,
    reward_model: SAILReward | None,
) -> ActionSetup:
    """
    Decide whether the reward sees the policy's sampled actions (:class:`~sb3_sail.recipe.Recipe`'s
    ``sampled_actions`` where ``None``), and how.

    :param action_space: the action space of the environment below the wrapper
    :param unclipped_bounds: the real bounds, where :class:`~sb3_sail.UnclippedActions` is below already
    """
    if expert_actions not in EXPERT_ACTIONS:
        raise ValueError(f"expert_actions must be one of {', '.join(EXPERT_ACTIONS)}, got {expert_actions!r}.")
    if unclipped_bounds is not None:  # UnclippedActions below: the sampled actions pass through the wrapper
        if sampled_actions is False:
            raise ValueError("sampled_actions=False, but the environment is wrapped in UnclippedActions: drop one.")
        return ActionSetup(action_space, unclipped_bounds, from_rollouts=False)
    if sampled_actions is None:
        if reward_model is not None:  # the setup the reward model was made with
            sampled_actions = is_sampled_action_space(reward_model.action_space)
        else:
            sampled_actions = Recipe.for_task(env_id, method or "sail-b", action_space=action_space).sampled_actions
    if not sampled_actions:
        return ActionSetup(action_space, None, from_rollouts=False)
    if not isinstance(action_space, spaces.Box):
        raise ValueError(f"sampled_actions needs Box actions, got {action_space}.")
    # SB3 clips the sampled actions before the wrapper sees them: the callback takes them from the rollout
    return ActionSetup(sampled_action_space(action_space), action_space, from_rollouts=True)


def build_reward_model(
    observation_space: spaces.Space,
    action_space: spaces.Space,
    expert_demos: DemosLike | None,
    method: str | None,
    reward_model: SAILReward | None,
    env_id: str | None = None,
    real_bounds: spaces.Box | None = None,
    expert_actions: str = "executed",
    **reward_kwargs: Any,
) -> SAILReward:
    """
    Use ``reward_model`` if given (it must match the spaces; ``method`` and the reward's
    settings are its own, so they may not be given with it), else build one from the demos
    (``method`` ``None``: ``"sail-b"``).

    :param env_id: the environment's id, checked against the task the demonstrations (or the
        reward model's) were recorded on: a warning where they differ
    :param real_bounds: the environment's own action bounds, where the reward sees the sampled actions
        (``action_space`` is wider): the demonstrations' actions are checked against these, and with
        ``expert_actions="executed"`` clipped to them
    """
    if reward_model is not None:
        if reward_model.observation_space.shape != observation_space.shape or reward_model.action_space != action_space:
            raise ValueError(
                f"reward_model was made for {reward_model.observation_space} x {reward_model.action_space}, "
                f"but the environment has {observation_space} x {action_space}."
            )
        if reward_model.observation_space != observation_space:
            warnings.warn(
                f"reward_model was made for observations in {reward_model.observation_space}, "
                f"but the environment's are in {observation_space}.",
                UserWarning,
                stacklevel=3,
            )
        check_demos_task(reward_model.expert_demos, env_id)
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
    demos = load_demos(expert_demos)
    check_demos_task(demos, env_id)
    if real_bounds is not None and expert_actions == "executed":
        # beyond a bound the expert's action told the environment nothing more than the bound
        demos = demos.validate(observation_space, real_bounds).clip_actions(real_bounds)
    elif real_bounds is not None:  # the reward's space is wider: count what lies beyond the real one
        demos.validate(observation_space, action_space, real_bounds=real_bounds)
    # SAILReward validates the demonstrations against the spaces.
    return SAILReward(observation_space, action_space, demos, method=method or "sail-b", **reward_kwargs)


def check_absorbing_states(env_states: Iterable[str], reward_model: SAILReward) -> None:
    """:raises ValueError: where an environment's absorbing state is not the one the reward model was padded with"""
    other = sorted(set(env_states) - {reward_model.absorbing_state})
    if reward_model.absorbing and other:
        raise ValueError(
            f"The environment's AbsorbingStateWrapper has absorbing_state={other[0]!r}, the reward model "
            f"absorbing_state={reward_model.absorbing_state!r}: give both the same."
        )


class PairRecorder:
    """
    The reward and the pair recording of a reward wrapper. The wrapper owns this state;
    :class:`~sb3_sail.SAILCallback` switches it through :meth:`start_recording`,
    :meth:`stop_recording`, :meth:`defer_rewards` and :meth:`take_deferred`, and reads :attr:`pairs`.
    """

    #: the reward model the wrapper serves and its callback trains (save it with :meth:`SAILReward.save`)
    reward_model: SAILReward

    def _init_recording(
        self,
        reward_model: SAILReward,
        outside_training: str = "learned",
        env_id: str | None = None,
        sampled_from_rollouts: bool = False,
    ) -> None:
        if outside_training not in ("learned", "env"):
            raise ValueError(f"outside_training must be 'learned' or 'env', got {outside_training!r}.")
        self.reward_model = reward_model
        #: whether the reward should see the actions the policy sampled, which only the algorithm's
        #: rollout keeps (SB3 clips them before the environment): :class:`~sb3_sail.SAILCallback` gives them
        self.sampled_from_rollouts = sampled_from_rollouts
        #: the task's id, where the environment says (the recipe depends on it)
        self.env_id = env_id
        self.outside_training = outside_training
        self._pairs = PairBuffer(first_absorbing_only=not reward_model.records_each_absorbing_pair)
        # warn when an untrained reward is served without a callback to train it
        self._pairs.needs_callback = reward_model.uses_discriminator and reward_model.n_disc_updates == 0
        self._deferred: PairBuffer | None = None

    @property
    def clone_demos(self) -> Demonstrations:
        """:return: the demonstrations the callback's cloned start and pull fit the policy to (the reward's, unpadded)"""
        demos = self.reward_model.expert_demos
        return unpad_absorbing(demos) if self.reward_model.absorbing else demos

    @property
    def pairs(self) -> PairBuffer:
        """:return: the (observation, action) pairs rewarded since the callback last took them"""
        return self._pairs

    def start_recording(self) -> None:
        """Keep every rewarded pair for the discriminator (a training run with a callback starts)."""
        self._pairs.enabled = True
        self._pairs.needs_callback = False  # it has one: steps served after training are not a mistake

    def stop_recording(self) -> None:
        """Keep no more pairs, and reward each step as it comes (the training run ended)."""
        self._pairs.enabled = False
        self._deferred = None

    def defer_rewards(self) -> None:
        """Until :meth:`take_deferred`, reward each step 0 and keep its pairs, to be rewarded in one batch."""
        self._deferred = PairBuffer()
        self._deferred.enabled = True

    def take_deferred(self) -> tuple[np.ndarray, np.ndarray] | None:
        """:return: the pairs served since :meth:`defer_rewards` in their order (``None``: none); rewards steps again"""
        deferred, self._deferred = self._deferred, None
        return None if deferred is None or len(deferred) == 0 else deferred.take()

    def _reward(self, obs: np.ndarray, acts: np.ndarray, env_rewards: np.ndarray) -> np.ndarray:
        """:return: the learned reward of a step's pairs (0 while deferred), which are recorded"""
        if self.outside_training == "env" and not self._pairs.enabled:
            return np.asarray(env_rewards, dtype=np.float32)
        if self._deferred is None:
            rewards = self.reward_model(obs, acts).astype(np.float32, copy=False)
        else:
            self._deferred.add(obs, acts)
            rewards = np.zeros(len(obs), np.float32)
        self._pairs.add(obs, acts)
        return rewards

    def callback(self, **kwargs: Any) -> SAILCallback:
        """:return: a :class:`~sb3_sail.SAILCallback` that trains this wrapper's discriminator (``kwargs``: its settings)"""
        return SAILCallback(self, **kwargs)
