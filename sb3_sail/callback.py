"""``SAILCallback``: trains the discriminator of a reward wrapper from the agent's rollouts."""

from __future__ import annotations

from typing import TYPE_CHECKING

import gymnasium as gym
import numpy as np
from stable_baselines3.common.callbacks import BaseCallback
from stable_baselines3.common.off_policy_algorithm import OffPolicyAlgorithm
from stable_baselines3.common.vec_env import (
    DummyVecEnv,
    SubprocVecEnv,
    VecEnv,
    VecEnvWrapper,
)

if TYPE_CHECKING:  # the wrappers make callbacks; at run time this module needs only their attributes
    from sb3_sail.vec_wrapper import VecSAILWrapper
    from sb3_sail.wrapper import SAILWrapper

__all__ = ["SAILCallback"]


def _contains(venv: VecEnv, wrapper: SAILWrapper | VecSAILWrapper) -> bool:
    while isinstance(venv, VecEnvWrapper):
        if venv is wrapper:
            return True
        venv = venv.venv
    if isinstance(venv, DummyVecEnv):
        for env in venv.envs:
            while isinstance(env, gym.Wrapper):
                if env is wrapper:
                    return True
                env = env.env
    return False


class SAILCallback(BaseCallback):
    """
    Every ``train_freq`` rollouts (the paper's ``n_G``), train the discriminator on the agent
    pairs the wrapper rewarded in the latest ``rollouts`` rollouts, against as many expert
    pairs. By default an update takes one gradient step per rollout since the previous update
    (``train_freq`` steps every ``train_freq`` policy iterations). The paper (its Algorithm 1, and
    OpenAI baselines' GAIL it ran) took one step on the latest rollout only (``rollouts=1``): a
    discriminator that slow let SAIL-b's policy stand still on Hopper for hundreds of thousands of
    steps (``docs/results/mujoco/screening.md``).

    SB3 computes returns and advantages before ``on_rollout_end``, so the updated
    discriminator rewards the *next* rollout; OpenAI baselines' GAIL, which the paper used, has
    the same one-rollout lag.

    Logged under ``sail/`` (written when the algorithm dumps its logs):
    ``reward_mean`` and ``r_red_mean`` (learned reward and support estimate on the last
    rollout's pairs), and after each update ``disc_loss``, ``disc_acc_agent``,
    ``disc_acc_expert``, ``disc_entropy`` and ``disc_updates``.

    :param wrapper: the :class:`~sb3_sail.SAILWrapper` or :class:`~sb3_sail.VecSAILWrapper`
        whose reward is trained; it must be part of the model's environment
    :param train_freq: rollouts between discriminator updates (paper: 3; 5 for Humanoid)
    :param batch_size: agent pairs per gradient step; ``None``: one step per rollout's worth
    :param epochs: passes over the agent pairs per update
    :param rollouts: the latest rollouts an update trains on; ``None`` (default): every rollout
        since the previous update (``train_freq`` of them, so ``train_freq`` gradient steps with
        the default ``batch_size``); 1: the paper's schedule
    :param verbose: 1 prints each update's statistics
    """

    def __init__(
        self,
        wrapper: SAILWrapper | VecSAILWrapper,
        train_freq: int = 3,
        batch_size: int | None = None,
        epochs: int = 1,
        rollouts: int | None = None,
        verbose: int = 0,
    ) -> None:
        super().__init__(verbose)
        if (
            train_freq < 1
            or epochs < 1
            or (batch_size is not None and batch_size < 1)
            or (rollouts is not None and rollouts < 1)
        ):
            raise ValueError(
                f"Need train_freq >= 1, epochs >= 1, batch_size >= 1 or None, rollouts >= 1 or None; "
                f"got {train_freq}, {epochs}, {batch_size}, {rollouts}."
            )
        self.rollouts = rollouts
        self.wrapper = wrapper
        self.reward_model = wrapper.reward_model
        self.train_freq, self.batch_size, self.epochs = train_freq, batch_size, epochs
        self._rollout_size = 0

    def _init_callback(self) -> None:
        if isinstance(self.model, OffPolicyAlgorithm):
            raise ValueError(
                f"SAILCallback trains the discriminator on each rollout of an on-policy algorithm; "
                f"{type(self.model).__name__} is off-policy: its replay buffer would keep rewards of "
                "discriminators long gone, and each of its steps would count as a rollout. Use PPO, A2C "
                "or sb3-contrib's TRPO."
            )
        if _contains(self.training_env, self.wrapper):
            self.wrapper.pairs.enabled = True
            self.wrapper.pairs.needs_callback = False  # it has one: steps served after training are not a mistake
            return
        base = self.training_env
        while isinstance(base, VecEnvWrapper):
            base = base.venv
        if isinstance(base, SubprocVecEnv):
            raise ValueError(
                "This SAILWrapper runs inside SubprocVecEnv's worker processes, where its discriminator "
                "cannot be trained. Wrap the vectorised env instead: VecSAILWrapper(SubprocVecEnv(...), demos)."
            )
        raise ValueError(
            "The callback's wrapper is not part of the model's environment: pass the callback of the "
            "wrapper the model trains on (model = PPO('MlpPolicy', env); model.learn(..., callback=env.callback()))."
        )

    @property
    def n_rollouts(self) -> int:
        """:return: the rollouts the reward model has been trained from or scored, resumed runs included (the ``n_G`` phase)"""
        return self.reward_model.n_rollouts

    def _on_rollout_start(self) -> None:
        self.wrapper.pairs.mark()

    def _on_step(self) -> bool:
        return True

    def _on_training_end(self) -> None:
        self.wrapper.pairs.enabled = False

    def _on_rollout_end(self) -> None:
        obs, acts = self.wrapper.pairs.since_mark()
        if len(obs) == 0:
            return
        self.reward_model.n_rollouts += 1
        self._rollout_size = len(obs)
        parts = self.reward_model.components(obs, acts)
        self.logger.record("sail/reward_mean", float(np.mean(parts["reward"])))
        if "r_red" in parts:
            self.logger.record("sail/r_red_mean", float(np.mean(parts["r_red"])))
        if not self.reward_model.uses_discriminator:  # red: nothing to train
            self.wrapper.pairs.clear()
            return
        if self.reward_model.n_rollouts % self.train_freq != 0:
            if self.rollouts is not None:
                self.wrapper.pairs.keep_last(self.rollouts)  # older pairs will not be used
            return
        pairs = self.wrapper.pairs
        obs, acts = pairs.take() if self.rollouts is None else pairs.since_mark(self.rollouts)
        pairs.clear()
        batch_size = self.batch_size or self._rollout_size
        stats = self.reward_model.train_discriminator(obs, acts, batch_size=batch_size, epochs=self.epochs)
        for key, value in stats.items():
            self.logger.record(f"sail/{key}", value)
        self.logger.record("sail/disc_updates", self.reward_model.n_disc_updates)
        if self.verbose >= 1:
            print(
                f"sail: discriminator update {self.reward_model.n_disc_updates}: "
                + ", ".join(f"{k}={v:.3f}" for k, v in stats.items())
            )
