"""The environments of a run: the one it trains on (its variant and wrappers) and the one it is evaluated on."""

from __future__ import annotations

from collections.abc import Callable

import gymnasium as gym

from sb3_sail.absorbing import AbsorbingIndicatorWrapper, AbsorbingStateWrapper, ordinary_observation
from sb3_sail.compat import resolve_env_id
from sb3_sail.envs.actions import UnclippedActions
from sb3_sail.experiments.evaluation import Policy
from sb3_sail.experiments.spec import RunSpec

__all__ = ["env_maker", "on_evaluation_env", "training_env_id", "training_env_maker", "wrap_for_training"]


def env_maker(spec: RunSpec) -> Callable[[], gym.Env]:
    """
    :return: builds the evaluation environment: the task as gymnasium ships it (its own reward
        and termination), whatever variant the run trained on, so scores compare; with the crash
        flag in the observation if the run has it (the policy needs it; it changes nothing else)
    """
    env_id = resolve_env_id(spec.task)
    return lambda: _with_crash_flag(spec, _with_raw_actions(spec, gym.make(env_id, **spec.env_kwargs)))


def _with_raw_actions(spec: RunSpec, env: gym.Env) -> gym.Env:
    # evaluations too: the policy's action is clipped to the bounds before the task sees it, as SB3 does
    return UnclippedActions(env) if spec.sampled_actions else env


def _with_crash_flag(spec: RunSpec, env: gym.Env) -> gym.Env:
    if not spec.crash_flag:
        return env
    from sb3_sail.experiments.lunar_lander import CrashFlag

    return CrashFlag(env)


def check_environment(spec: RunSpec) -> None:
    """
    Make the run's environment once.

    :raises ValueError: with gymnasium's message, for an id this gymnasium does not register or
        an environment whose dependency is missing
    """
    try:
        gym.make(training_env_id(spec), **spec.env_kwargs).close()
    except gym.error.Error as error:
        raise ValueError(f"cannot make {spec.task}: {error}") from error


def training_env_id(spec: RunSpec) -> str:
    """:return: the id of the environment the run trains on (its LunarLander variant)"""
    if spec.variant == "default":
        return resolve_env_id(spec.task)
    from sb3_sail.experiments.lunar_lander import variant_id

    return variant_id(spec.variant)


def wrap_for_training(spec: RunSpec, env: gym.Env) -> gym.Env:
    """
    :return: ``env`` with the run's crash flag, then its absorbing states (their indicator
        comes last)
    """
    # the reward wrapper gives the reward the sampled actions (sampled_actions) and clips them for the environment
    env = _with_crash_flag(spec, env)
    if not spec.absorbing:
        return env
    # off-policy: the replay buffer stores the absorbing transitions (DAC); on-policy: the episode plays them out
    if spec.off_policy:
        return AbsorbingIndicatorWrapper(env)
    return AbsorbingStateWrapper(env, absorbing_state=spec.reward_kwargs.get("absorbing_state", "zeros"))


def training_env_maker(spec: RunSpec) -> Callable[[], gym.Env]:
    """
    :return: a maker of the environment a run trains on (its variant, with the crash flag and absorbing states if it
        uses them)
    """
    env_id = training_env_id(spec)
    return lambda: wrap_for_training(spec, gym.make(env_id, **spec.env_kwargs))


def on_evaluation_env(spec: RunSpec, policy: Policy) -> Policy:
    return (lambda obs: policy(ordinary_observation(obs))) if spec.absorbing else policy
