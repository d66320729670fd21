"""
The recommended setup: what the reward wrappers and :class:`~sb3_sail.SAILCallback` do unless
told otherwise, decided here once for every entry point (the plug-in, ``sb3-sail train``, the
zoo file, the examples).

Three pieces go beyond the paper; each was measured (the guide's "The recipe" gives the numbers):

- a **cloned start**: before the first rollout of an on-policy run, the policy's mean action is
  fitted to the demonstrations (:func:`~sb3_sail.pretrain_policy`), on gymnasium's MuJoCo tasks
  and LunarLander;
- a **pull** back to the demonstrations after each policy update (:class:`~sb3_sail.BCRegularizer`)
  wherever there is a cloned start, fading to none on the MuJoCo tasks;
- **sampled actions**: on those tasks, where the reward has a support term, it sees the Box actions
  the policy sampled, unclipped, and the expert's as the environment executed them (clipped to the
  bounds), as the paper's OpenAI baselines code did.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import gymnasium as gym
from gymnasium import spaces

from sb3_sail.compat import resolve_env_id
from sb3_sail.rewards.methods import REWARD_METHODS

__all__ = [
    "EXPERT_ACTIONS",
    "OFF_POLICY_GRAD_PENALTY",
    "Recipe",
    "is_lunar_lander",
    "is_mujoco_task",
    "replay_reward_kwargs",
]

#: the discriminator's gradient penalty off-policy, where it steps as often as the critic (DAC's; the
#: guide's "Off-policy" gives what was measured)
OFF_POLICY_GRAD_PENALTY = 10.0

#: how the reward sees the expert's Box actions when it sees the agent's as sampled: as the environment
#: executed them (clipped to the bounds) or as the file recorded them
EXPERT_ACTIONS = ("executed", "recorded")


def _entry_point(env_id: str | None) -> str:
    """:return: where ``env_id``'s class lives, or its newest registered version's (a ``-v5`` id on gymnasium 0.29)"""
    if not env_id:
        return ""
    try:
        entry_point = gym.spec(resolve_env_id(env_id)).entry_point
    except gym.error.VersionNotFound:
        entry_point = _entry_point(env_id.rsplit("-v", 1)[0])
    except gym.error.Error:
        return ""
    return entry_point if isinstance(entry_point, str) else ""


def is_mujoco_task(env_id: str | None) -> bool:
    """:return: whether ``env_id`` is registered as one of gymnasium's MuJoCo tasks (``False``: ``None``, an unknown id)"""
    return _entry_point(env_id).startswith("gymnasium.envs.mujoco")


def is_lunar_lander(env_id: str | None) -> bool:
    """:return: whether ``env_id`` is gymnasium's LunarLander (any version, or a variant registered on its class)"""
    return _entry_point(env_id).startswith("gymnasium.envs.box2d.lunar_lander") or bool(
        env_id and env_id.startswith("LunarLander")
    )


@dataclass(frozen=True)
class Recipe:
    """
    The recommended setup of an imitation run. Build it with :meth:`for_task`, which turns off what
    does not apply; each field can be overridden where it is used (the callback's and the
    wrappers' arguments of the same name, ``sb3-sail train --set`` with the same name).

    :param clone_steps: Adam steps of the cloned start (batches of 64); 0: none, as the paper
    :param pull_steps: cloning steps after each policy update (:class:`~sb3_sail.BCRegularizer`); 0: none
    :param pull_fade: environment steps over which the pull's learning rate falls to 0; 0: it stays
    :param sampled_actions: the reward sees the policy's sampled Box actions, unclipped
    :param expert_actions: with ``sampled_actions``, the expert's actions the reward sees and the
        policy clones: ``"executed"`` (clipped to the bounds) or ``"recorded"``
    :param grad_penalty: the discriminator's gradient penalty where :class:`~sb3_sail.SAILReplayCallback`
        makes the reward model (off-policy); on-policy the wrappers' reward has none unless given
    """

    clone_steps: int = 1000
    pull_steps: int = 10
    pull_fade: int = 200_000
    sampled_actions: bool = True
    expert_actions: str = "executed"
    grad_penalty: float = 0.0

    def __post_init__(self) -> None:
        for name in ("clone_steps", "pull_steps", "pull_fade"):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, int) or value < 0:
                raise ValueError(f"{name} must be an integer >= 0, got {value!r}.")
        if not isinstance(self.sampled_actions, bool):
            raise ValueError(f"sampled_actions must be True or False, got {self.sampled_actions!r}.")
        if (
            isinstance(self.grad_penalty, bool)
            or not isinstance(self.grad_penalty, (int, float))
            or not self.grad_penalty >= 0
        ):
            raise ValueError(f"grad_penalty must be a number >= 0, got {self.grad_penalty!r}.")
        if self.expert_actions not in EXPERT_ACTIONS:
            raise ValueError(f"expert_actions must be one of {', '.join(EXPERT_ACTIONS)}, got {self.expert_actions!r}.")

    @classmethod
    def for_task(
        cls,
        env_id: str | None,
        method: str = "sail-b",
        on_policy: bool = True,
        action_space: spaces.Space | None = None,
    ) -> Recipe:
        """
        :param env_id: the task (``None``: unknown, as a task without a MuJoCo setting)
        :param method: the reward's method, or ``"bc"``
        :param on_policy: whether the algorithm is on-policy (off-policy runs start from nothing, DAC's setting)
        :param action_space: the environment's, where known: sampled actions need a ``Box``
        :return: the recipe for that run
        """
        mujoco = is_mujoco_task(env_id)
        adversarial = method != "bc"
        # a cloned start for on-policy adversarial runs (BC is cloning itself) on the tasks where it was
        # measured to help; on a swing-up task (Pendulum) PPO ended at 0.40 of the expert with it and
        # 0.80 without (3 seeds each, the guide's "The recipe")
        clone = cls.clone_steps if adversarial and on_policy and (mujoco or is_lunar_lander(env_id)) else 0
        # and a pull back to it: on the MuJoCo tasks fading, without it the clone fell early on
        # Walker2d's second set (docs/results/robustness); on LunarLander for the whole run, where
        # SAIL-b's updates on a reward that cannot yet tell landing from hovering undid the clone
        # (docs/results/lunar_lander: 245.5 with it, 162.8 without, over 3 seeds)
        pull = cls.pull_steps if clone else 0
        fade = cls.pull_fade if pull and mujoco else 0
        # the reward sees the sampled actions on the MuJoCo tasks where it has a support term (GAIL's
        # discriminator alone did worse with them: CHANGELOG, 0.5.0); off-policy actors squash theirs
        support = method in REWARD_METHODS and REWARD_METHODS[method].uses_support
        box = action_space is None or isinstance(action_space, spaces.Box)
        sampled = mujoco and support and on_policy and box
        penalty = 0.0 if on_policy else OFF_POLICY_GRAD_PENALTY
        return dataclasses.replace(
            cls(), clone_steps=clone, pull_steps=pull, pull_fade=fade, sampled_actions=sampled, grad_penalty=penalty
        )


def replay_reward_kwargs(method: str, reward_kwargs: Mapping[str, Any] | None = None) -> dict[str, Any]:
    """
    The off-policy reward's settings, as :class:`~sb3_sail.SAILReplayCallback` makes its reward model.

    :param method: the reward's method
    :param reward_kwargs: keyword arguments of :class:`~sb3_sail.SAILReward` given by the user, which win
    :return: them over DAC's defaults: one absorbing pair per terminated expert trajectory (the replay
        buffer stores one absorbing step per termination) and the recipe's gradient penalty where the
        method has a discriminator
    """
    out: dict[str, Any] = {"absorbing_pairs": "once", **(reward_kwargs or {})}
    if REWARD_METHODS[method].uses_discriminator:
        penalty = Recipe.for_task(None, method, on_policy=False).grad_penalty
        out["disc_kwargs"] = {"grad_penalty": penalty, **(out.get("disc_kwargs") or {})}
    return out
