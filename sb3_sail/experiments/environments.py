"""The environments of a run: the one it trains on (its variant and wrappers) and the one it is evaluated on."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import gymnasium as gym

from sb3_sail.absorbing import AbsorbingIndicatorWrapper, AbsorbingStateWrapper, ordinary_observation
from sb3_sail.compat import resolve_env_id
from sb3_sail.envs.actions import UnclippedActions
from sb3_sail.experiments.evaluation import Policy
from sb3_sail.experiments.spec import RunSpec

__all__ = [
    "TaskSpaces",
    "env_maker",
    "on_evaluation_env",
    "task_spaces",
    "training_env_id",
    "training_env_maker",
    "wrap_for_training",
]


def env_maker(spec: RunSpec) -> Callable[[], gym.Env]:
    """
    :return: builds the evaluation environment: the task as gymnasium ships it (its own reward
        and termination), whatever variant the run trained on, so scores compare; with the crash
        flag in the observation if the run has it (the policy needs it; it changes nothing else)
    """
    env_id = resolve_env_id(spec.task.id)
    return lambda: _with_crash_flag(spec, _with_raw_actions(spec, gym.make(env_id, **spec.task.env_kwargs)))


def _with_raw_actions(spec: RunSpec, env: gym.Env) -> gym.Env:
    # evaluations too: the policy's action is clipped to the bounds before the task sees it, as SB3 does
    return UnclippedActions(env) if spec.recipe.sampled_actions else env


def _with_crash_flag(spec: RunSpec, env: gym.Env) -> gym.Env:
    if not spec.task.crash_flag:
        return env
    from sb3_sail.experiments.lunar_lander import CrashFlag

    return CrashFlag(env)


@dataclass(frozen=True)
class TaskSpaces:
    """
    What a run needs to know of its task before it trains, read from one environment.

    :param env_id: the id gymnasium made (``None``: an environment without a spec)
    :param observation_space: the policy's observations (the crash flag included, the absorbing indicator not)
    :param action_space: the policy's actions (``UnclippedActions``' wider space under ``sampled_actions``)
    :param real_action_space: the task's own action space, its real bounds
    """

    env_id: str | None
    observation_space: gym.Space
    action_space: gym.Space
    real_action_space: gym.Space


def task_spaces(spec: RunSpec) -> TaskSpaces:
    """
    Make the run's evaluation environment once (and its training variant's, where it has one), and read its spaces.

    :raises ValueError: with gymnasium's message, for an id this gymnasium does not register or
        an environment whose dependency is missing
    """
    try:
        if spec.task.variant != "default":  # the variant trains on an environment of its own
            gym.make(training_env_id(spec), **spec.task.env_kwargs).close()
        with env_maker(spec)() as env:
            return TaskSpaces(
                env.spec.id if env.spec is not None else None,
                env.observation_space,
                env.action_space,
                env.unwrapped.action_space,
            )
    except gym.error.Error as error:
        raise ValueError(f"cannot make {spec.task.id}: {error}") from error


def training_env_id(spec: RunSpec) -> str:
    """:return: the id of the environment the run trains on (its LunarLander variant)"""
    if spec.task.variant == "default":
        return resolve_env_id(spec.task.id)
    from sb3_sail.experiments.lunar_lander import variant_id

    return variant_id(spec.task.variant)


def wrap_for_training(spec: RunSpec, env: gym.Env) -> gym.Env:
    """
    :return: ``env`` with the run's crash flag, then its absorbing states (their indicator
        comes last)
    """
    # the reward wrapper gives the reward the sampled actions (sampled_actions) and clips them for the environment
    env = _with_crash_flag(spec, env)
    if not spec.reward.absorbing:
        return env
    # off-policy: the replay buffer stores the absorbing transitions (DAC); on-policy: the episode plays them out
    if spec.off_policy:
        return AbsorbingIndicatorWrapper(env)
    return AbsorbingStateWrapper(env, absorbing_state=spec.reward.kwargs.get("absorbing_state", "zeros"))


def training_env_maker(spec: RunSpec) -> Callable[[], gym.Env]:
    """
    :return: a maker of the environment a run trains on (its variant, with the crash flag and absorbing states if it
        uses them)
    """
    env_id = training_env_id(spec)
    return lambda: wrap_for_training(spec, gym.make(env_id, **spec.task.env_kwargs))


def on_evaluation_env(spec: RunSpec, policy: Policy) -> Policy:
    return (lambda obs: policy(ordinary_observation(obs))) if spec.reward.absorbing else policy
