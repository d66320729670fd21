"""``SAILReplayCallback``: trains the discriminator of an off-policy algorithm's learned reward from its replay buffer."""

from __future__ import annotations

import numpy as np
from stable_baselines3.common.callbacks import BaseCallback
from stable_baselines3.common.off_policy_algorithm import OffPolicyAlgorithm

from sb3_sail.replay_buffer import SAILReplayBuffer
from sb3_sail.reward import SAILReward

__all__ = ["SAILReplayCallback"]


class SAILReplayCallback(BaseCallback):
    """
    Attach a reward model to the algorithm's :class:`~sb3_sail.SAILReplayBuffer` and, every
    ``train_freq`` environment steps, take ``gradient_steps`` discriminator steps, each on
    ``batch_size`` pairs sampled from the replay buffer against as many expert pairs.

    The defaults are Discriminator-Actor-Critic's schedule (Kostrikov et al., 2019, and the
    ValueDICE code that re-implements it): one discriminator step per environment step, as many
    as the actor-critic's with SAC's default ``train_freq=1, gradient_steps=1``, on uniform
    samples of the whole buffer, starting with the algorithm's ``learning_starts``. DAC also
    regularised its discriminator with a gradient penalty: make the reward model with
    ``disc_kwargs={"grad_penalty": 10.0}`` (without it, on Hopper, the discriminator separated
    the agent's pairs from the expert's within 3k steps and the reward was ~0 everywhere).

    Logged under ``sail/``: ``reward_mean`` and ``r_red_mean`` (learned reward and its support
    term on the latest sampled batch), and
    after each update ``disc_loss``, ``disc_acc_agent``, ``disc_acc_expert``, ``disc_entropy``,
    ``disc_updates``. The schedule follows ``model.num_timesteps``, so a resumed run keeps it.

    :param reward_model: the learned reward; a method without a discriminator (``"red"``) is
        only relabelled, never trained
    :param train_freq: environment steps (per environment) between discriminator updates
    :param gradient_steps: discriminator steps per update
    :param batch_size: agent pairs per discriminator step, sampled from the replay buffer
    :param recent: sample the agent's pairs from the latest ``recent`` steps only; ``None``:
        the whole buffer, as DAC
    :param learning_starts: steps before the first update; ``None``: the algorithm's ``learning_starts``
    :param verbose: 1 prints each update's statistics
    """

    model: OffPolicyAlgorithm

    def __init__(
        self,
        reward_model: SAILReward,
        train_freq: int = 1,
        gradient_steps: int = 1,
        batch_size: int = 256,
        recent: int | None = None,
        learning_starts: int | None = None,
        verbose: int = 0,
    ) -> None:
        super().__init__(verbose)
        if not isinstance(reward_model, SAILReward):
            raise TypeError(f"reward_model must be a SAILReward, got {type(reward_model).__name__}.")
        for name, value in (("train_freq", train_freq), ("gradient_steps", gradient_steps), ("batch_size", batch_size)):
            if not isinstance(value, int) or value < 1:
                raise ValueError(f"{name} must be a positive integer, got {value!r}.")
        if recent is not None and recent < 1:
            raise ValueError(f"recent must be a positive integer or None, got {recent!r}.")
        if learning_starts is not None and learning_starts < 0:
            raise ValueError(f"learning_starts must be >= 0 or None, got {learning_starts!r}.")
        self.reward_model = reward_model
        self.train_freq, self.gradient_steps, self.batch_size = train_freq, gradient_steps, batch_size
        self.recent, self.learning_starts = recent, learning_starts

    def _init_callback(self) -> None:
        if not isinstance(self.model, OffPolicyAlgorithm):
            raise ValueError(
                f"SAILReplayCallback relabels an off-policy algorithm's replay buffer; {type(self.model).__name__} "
                "is on-policy: wrap its environment in SAILWrapper / VecSAILWrapper and use their callback."
            )
        buffer = self.model.replay_buffer
        if not isinstance(buffer, SAILReplayBuffer):
            raise ValueError(
                f"{type(self.model).__name__}'s replay buffer is a {type(buffer).__name__}: make the model with "
                "replay_buffer_class=SAILReplayBuffer, so its rewards are the learned reward of each batch."
            )
        expected = self.reward_model.observation_space.shape
        if buffer.obs_shape != expected:
            hint = " (absorbing states add one feature: wrap the env in AbsorbingIndicatorWrapper)" if buffer.absorbing else ""
            raise ValueError(
                f"The reward model was made for observations of shape {expected}, the buffer stores {buffer.obs_shape}{hint}."
            )
        if buffer.absorbing != self.reward_model.absorbing:
            raise ValueError(
                f"The replay buffer has absorbing={buffer.absorbing}, the reward model "
                f"absorbing={self.reward_model.absorbing}: both or neither."
            )
        if self.reward_model.absorbing and self.reward_model.absorbing_state != "zeros":
            raise ValueError(
                "The replay buffer's absorbing state is [0, ..., 0, 1] (absorbing_state='zeros', DAC's); "
                f"the reward model has absorbing_state={self.reward_model.absorbing_state!r} (on-policy only)."
            )
        buffer.reward_model = self.reward_model

    @property
    def _starts(self) -> int:
        return self.model.learning_starts if self.learning_starts is None else self.learning_starts

    def _on_step(self) -> bool:
        if not self.reward_model.uses_discriminator:
            return True
        steps = self.model.num_timesteps // self.model.n_envs
        buffer = self.model.replay_buffer
        assert isinstance(buffer, SAILReplayBuffer)
        # after learning_starts, as SB3 trains the actor-critic
        if steps % self.train_freq != 0 or self.model.num_timesteps <= self._starts or buffer.size() == 0:
            return True
        totals: dict[str, float] = {}
        for _ in range(self.gradient_steps):
            obs, acts = buffer.sample_pairs(self.batch_size, self.recent)
            for key, value in self.reward_model.train_discriminator(obs, acts).items():
                totals[key] = totals.get(key, 0.0) + value / self.gradient_steps
        for key, value in totals.items():
            self.logger.record(f"sail/{key}", value)
        self.logger.record("sail/disc_updates", self.reward_model.n_disc_updates)
        if np.isfinite(buffer.last_reward_mean):
            self.logger.record("sail/reward_mean", buffer.last_reward_mean)
        if np.isfinite(buffer.last_r_red_mean):
            self.logger.record("sail/r_red_mean", buffer.last_r_red_mean)
        if self.verbose >= 1:
            print(
                f"sail: discriminator update {self.reward_model.n_disc_updates}: "
                + ", ".join(f"{k}={v:.3f}" for k, v in totals.items())
            )
        return True
