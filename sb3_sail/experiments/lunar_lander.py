"""
LunarLander's terminal variants of the paper's section 4.2 and its appendix, as gymnasium
wrappers and registered ids.

gymnasium's ``LunarLander.step`` ends an episode (``terminated=True``) when

1. the lander's body touches the ground or the lander leaves the view (``game_over`` or
   ``|x| >= 1``), with reward -100, or
2. the lander's body comes to rest (Box2D puts it to sleep: ``not lander.awake``), with
   reward +100 (this check comes second, so a crashed lander at rest also gets +100);

``TimeLimit`` truncates at 1000 steps. The variants change only ``terminated``; rewards,
dynamics and the time limit are untouched:

- ``default``: as gymnasium ships it;
- ``no-terminal`` (:class:`NoTerminal`): ``terminated`` is always False, so crashing, flying
  out of view and coming to rest no longer end the episode; every episode runs to the time
  limit (the simulation goes on after a crash);
- ``goal-terminal`` (:class:`GoalTerminal`): ``terminated`` is True only for a successful
  landing at the goal: at rest, not crashed, and the lander's ``x`` between the two flags
  (``helipad_x1 <= x <= helipad_x2``); everything else runs to the time limit. (Leg contact is
  not required: once Box2D puts the lander to sleep, its legs can report no contact.)

gymnasium's observation has no feature that tells a crashed lander from one that landed: a
lander that falls onto its body and lies still looks like one at rest on its legs, which matters
on the variants where a crash no longer ends the episode. :class:`CrashFlag` adds that feature.

Registered ids (``sb3_sail.experiments.lunar_lander:`` imports this module first, so they also work in
``SubprocVecEnv`` workers)::

    gym.make("sb3_sail.experiments.lunar_lander:LunarLanderNoTerminal-v0")
    gym.make("sb3_sail.experiments.lunar_lander:LunarLanderGoalTerminal-v0")
"""

from __future__ import annotations

import dataclasses
from typing import Any, SupportsFloat

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from sb3_sail.compat import lunar_lander_id
from sb3_sail.demos.demonstrations import Demonstrations
from sb3_sail.experiments.spec import VARIANTS

__all__ = ["VARIANTS", "CrashFlag", "GoalTerminal", "NoTerminal", "add_crash_flag", "is_goal_landing", "variant_id"]

_IDS = {"no-terminal": "LunarLanderNoTerminal-v0", "goal-terminal": "LunarLanderGoalTerminal-v0"}
#: ``info`` key with what gymnasium's LunarLander said before a variant changed it
ENV_TERMINATED_KEY = "env_terminated"


def is_goal_landing(env: gym.Env) -> bool:
    """:return: whether the (unwrapped) LunarLander is at rest, uncrashed and between the flags"""
    lander: Any = env.unwrapped  # gymnasium's LunarLander: its Box2D bodies and flags
    return (
        not lander.lander.awake and not lander.game_over and lander.helipad_x1 <= lander.lander.position.x <= lander.helipad_x2
    )


class NoTerminal(gym.Wrapper):
    """
    LunarLander without terminal states: ``terminated`` is always False; truncation by the
    time limit is the only end of an episode. ``info["env_terminated"]`` keeps what the
    environment said.

    :param env: a LunarLander environment
    """

    has_terminal_states = False

    def step(self, action: Any) -> tuple[Any, SupportsFloat, bool, bool, dict[str, Any]]:
        obs, reward, terminated, truncated, info = self.env.step(action)
        info[ENV_TERMINATED_KEY] = terminated
        return obs, reward, False, truncated, info


class GoalTerminal(gym.Wrapper):
    """
    LunarLander whose only terminal state is a successful landing at the goal
    (:func:`is_goal_landing`); crashing and flying out of view run on to the time limit.
    ``info["env_terminated"]`` keeps what the environment said.

    :param env: a LunarLander environment
    """

    def step(self, action: Any) -> tuple[Any, SupportsFloat, bool, bool, dict[str, Any]]:
        obs, reward, terminated, truncated, info = self.env.step(action)
        info[ENV_TERMINATED_KEY] = terminated
        return obs, reward, bool(terminated and is_goal_landing(self.env)), truncated, info


class CrashFlag(gym.ObservationWrapper):
    """
    Append a crash indicator to LunarLander's observation: 1.0 from the step at which the
    lander's body touched the ground (gymnasium's ``game_over``) to the end of the episode, 0.0
    before. Rewards, termination and dynamics are untouched. On the default environment the
    crash ends the episode, so only the last observation can carry 1.0; on the variants the
    episode goes on, and the flag tells the crashed lander from one that landed.

    Flying out of view needs no flag: the position is in the observation.

    :param env: a LunarLander environment, or a wrapper of one (a variant)
    """

    def __init__(self, env: gym.Env) -> None:
        from gymnasium.envs.box2d.lunar_lander import LunarLander

        if not isinstance(env.unwrapped, LunarLander):
            raise ValueError(f"CrashFlag is for LunarLander, got {env.unwrapped!r}.")
        super().__init__(env)
        self._lander: Any = env.unwrapped  # gymnasium's LunarLander, whose game_over is the crash
        box = env.observation_space
        assert isinstance(box, spaces.Box)
        self.observation_space = spaces.Box(
            np.append(box.low, 0.0).astype(np.float32), np.append(box.high, 1.0).astype(np.float32), dtype=np.float32
        )

    def observation(self, observation: np.ndarray) -> np.ndarray:
        return np.append(np.asarray(observation, dtype=np.float32), np.float32(self._lander.game_over))


def add_crash_flag(demos: Demonstrations) -> Demonstrations:
    """
    :param demos: LunarLander demonstrations recorded without :class:`CrashFlag` on the default
        environment, where a crash ends the episode, so no pair comes after one
    :return: the same pairs with the crash indicator (0.0) appended to each observation
    """
    if demos.obs.ndim != 2:
        raise ValueError(f"Expected flat LunarLander observations, got shape {demos.obs.shape[1:]}.")
    flag = np.zeros((len(demos), 1), dtype=demos.obs.dtype)
    return dataclasses.replace(demos, obs=np.concatenate([demos.obs, flag], axis=1))


def _make(wrapper: type[gym.Wrapper], **kwargs: Any) -> gym.Env:
    # gym.make puts TimeLimit (from the registration) around the wrapper.
    from gymnasium.envs.box2d.lunar_lander import LunarLander

    return wrapper(LunarLander(**kwargs))


def make_no_terminal(**kwargs: Any) -> gym.Env:
    return _make(NoTerminal, **kwargs)


def make_goal_terminal(**kwargs: Any) -> gym.Env:
    return _make(GoalTerminal, **kwargs)


def variant_id(variant: str) -> str:
    """:return: the gymnasium id of a variant (``default``: the installed LunarLander version)"""
    if variant not in VARIANTS:
        raise ValueError(f"Unknown LunarLander variant {variant!r}; expected one of {', '.join(VARIANTS)}.")
    return lunar_lander_id() if variant == "default" else f"sb3_sail.experiments.lunar_lander:{_IDS[variant]}"


for _name, _entry in (("LunarLanderNoTerminal-v0", make_no_terminal), ("LunarLanderGoalTerminal-v0", make_goal_terminal)):
    if _name not in gym.envs.registry:
        gym.register(_name, entry_point=_entry, max_episode_steps=1000)
