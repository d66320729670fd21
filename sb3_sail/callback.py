"""``SAILCallback``: trains the discriminator of a reward wrapper from the agent's rollouts."""

from __future__ import annotations

from typing import TYPE_CHECKING

import gymnasium as gym
import numpy as np
import torch as th
from stable_baselines3.common.callbacks import BaseCallback
from stable_baselines3.common.off_policy_algorithm import OffPolicyAlgorithm
from stable_baselines3.common.on_policy_algorithm import OnPolicyAlgorithm
from stable_baselines3.common.utils import obs_as_tensor
from stable_baselines3.common.vec_env import (
    DummyVecEnv,
    SubprocVecEnv,
    VecCheckNan,
    VecEnv,
    VecEnvWrapper,
    VecExtractDictObs,
    VecFrameStack,
    VecNormalize,
    VecTransposeImage,
)

from sb3_sail.pairs import PairBuffer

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


# VecEnv wrappers that pass each step's rewards through unchanged
_REWARD_TRANSPARENT = (VecCheckNan, VecExtractDictObs, VecFrameStack, VecTransposeImage)


def _rewards_pass_through(venv: VecEnv, wrapper: SAILWrapper | VecSAILWrapper) -> bool:
    """:return: whether every reward ``wrapper`` returns reaches the algorithm unchanged, one per environment step"""
    while isinstance(venv, VecEnvWrapper):
        if venv is wrapper:
            return True
        if not (isinstance(venv, _REWARD_TRANSPARENT) or (isinstance(venv, VecNormalize) and not venv.norm_reward)):
            return False
        venv = venv.venv
    return isinstance(venv, DummyVecEnv) and len(venv.envs) == 1 and venv.envs[0] is wrapper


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

    With ``batch_rewards`` (the default), where the algorithm collects its rollouts as SB3's
    ``OnPolicyAlgorithm`` does (PPO, A2C, TRPO) and nothing between the wrapper and the
    algorithm changes rewards (``VecNormalize`` with ``norm_reward=False`` or SB3's observation
    wrappers may sit there), the wrapper's steps return 0 during a rollout and this callback
    rewards the whole rollout at its end, in one batch: it adds the learned rewards to the
    rollout buffer (which keeps SB3's bootstrap of truncated episodes) and computes the returns
    and advantages again. The rewards are those a step-by-step reward would give, with the same
    discriminator, at a fraction of the cost; other callbacks see 0 in ``locals["rewards"]``.
    Elsewhere each step is rewarded as it happens; :attr:`batches_rewards` says which applies.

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
    :param batch_rewards: reward each rollout in one batch at its end where that is exact (see above)
    :param verbose: 1 prints each update's statistics
    """

    def __init__(
        self,
        wrapper: SAILWrapper | VecSAILWrapper,
        train_freq: int = 3,
        batch_size: int | None = None,
        epochs: int = 1,
        rollouts: int | None = None,
        batch_rewards: bool = True,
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
        self.batch_rewards = batch_rewards
        #: whether this training run rewards each rollout in one batch (known once training starts)
        self.batches_rewards = False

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
            self.batches_rewards = (
                self.batch_rewards
                and isinstance(self.model, OnPolicyAlgorithm)
                # an algorithm with its own rollout loop may not keep the locals this relies on
                and type(self.model).collect_rollouts is OnPolicyAlgorithm.collect_rollouts
                and _rewards_pass_through(self.training_env, self.wrapper)
            )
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
        if self.batches_rewards:
            self.wrapper.deferred = PairBuffer()
            self.wrapper.deferred.enabled = True

    def _on_step(self) -> bool:
        return True

    def _on_training_end(self) -> None:
        self.wrapper.pairs.enabled = False
        self.wrapper.deferred = None

    def _reward_rollout(self) -> dict[str, np.ndarray] | None:
        """Add the rollout's learned rewards to the rollout buffer and compute its returns and advantages again."""
        deferred, self.wrapper.deferred = self.wrapper.deferred, None
        if deferred is None or len(deferred) == 0:
            return None
        obs, acts = deferred.take()
        model = self.model
        assert isinstance(model, OnPolicyAlgorithm)
        buffer = model.rollout_buffer
        if len(obs) != buffer.rewards.size:
            raise RuntimeError(
                f"The reward wrapper served {len(obs)} pairs in a rollout of {buffer.rewards.size} steps; "
                "something steps it outside the rollout. Pass batch_rewards=False to the callback."
            )
        parts = self.reward_model.components(obs, acts)
        # Pairs come one step of every environment at a time, as the buffer's rows.
        buffer.rewards += parts["reward"].reshape(buffer.rewards.shape)
        with th.no_grad():
            last_values = model.policy.predict_values(obs_as_tensor(model._last_obs, model.device))  # type: ignore[arg-type]
        buffer.compute_returns_and_advantage(last_values=last_values, dones=model._last_episode_starts)  # type: ignore[arg-type]
        return parts

    def _on_rollout_end(self) -> None:
        batch = self._reward_rollout() if self.batches_rewards else None
        obs, acts = self.wrapper.pairs.since_mark()
        if len(obs) == 0:
            return
        self.reward_model.n_rollouts += 1
        self._rollout_size = len(obs)
        parts = self.reward_model.components(obs, acts) if batch is None else batch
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
