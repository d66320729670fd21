"""
``SAILReplayBuffer``: a replay buffer for SB3's off-policy algorithms whose rewards are the
learned reward of each sampled batch, computed when it is sampled.

Scoring rewards when a step is taken, as the on-policy wrappers do, would leave SAC's or TD3's
buffer full of rewards of discriminators long gone. This buffer stores raw transitions
(the observation before ``VecNormalize``, the action, the next observation, done and the
time-limit flag) and relabels every batch with the current reward model, so a sample drawn
after a discriminator update follows that update. The environment's own reward is kept in the
buffer but never reaches the algorithm. The support term ``r_red`` does not change in training
(its estimator is fitted once), so it is computed once per stored transition; only the
discriminator is evaluated on every batch.
"""

from __future__ import annotations

from typing import Any, cast

import numpy as np
from gymnasium import spaces
from stable_baselines3.common.buffers import ReplayBuffer
from stable_baselines3.common.type_aliases import ReplayBufferSamples
from stable_baselines3.common.vec_env import VecNormalize

from sb3_sail.absorbing import absorbing_observation
from sb3_sail.rewards.model import SAILReward

__all__ = ["SAILReplayBuffer"]


class SAILReplayBuffer(ReplayBuffer):
    """
    SB3's ``ReplayBuffer`` with rewards relabelled at sampling time by a
    :class:`~sb3_sail.SAILReward`. Pass the class to the algorithm and the reward model through
    :class:`~sb3_sail.SAILReplayCallback`, which also trains its discriminator::

        model = SAC("MlpPolicy", env, replay_buffer_class=SAILReplayBuffer)
        model.learn(300_000, callback=SAILReplayCallback(reward_model))

    With ``absorbing=True`` (Discriminator-Actor-Critic's absorbing states; the environment
    wrapped in :class:`~sb3_sail.AbsorbingIndicatorWrapper`), a true termination is stored as a
    transition into the absorbing state ``[0, ..., 0, 1]`` that is not done, followed by
    ``absorbing_per_episode`` transitions from the absorbing state to itself with a random
    action, so the critic bootstraps through the absorbing state and learns its learned reward's
    value. A time-limit truncation stays a truncation. The buffer stores one row per step for
    all environments, so with several of them a termination in one adds absorbing
    self-transitions for each.

    :param absorbing: store true terminations as transitions into the absorbing state
    :param absorbing_per_episode: absorbing self-transitions added after each termination
    :param kwargs: SB3's ``ReplayBuffer`` arguments (``optimize_memory_usage`` is not supported:
        it keeps a single array of observations, where the absorbing state replaces the next one)
    """

    reward_model: SAILReward | None

    def __init__(
        self,
        buffer_size: int,
        observation_space: spaces.Space,
        action_space: spaces.Space,
        *args: Any,
        absorbing: bool = False,
        absorbing_per_episode: int = 1,
        **kwargs: Any,
    ) -> None:
        # checked before SB3's buffer reads the spaces, which fails obscurely on a Dict
        if not isinstance(observation_space, spaces.Box):
            flatten = isinstance(observation_space, spaces.Dict)
            hint = " (flatten it with gymnasium.wrappers.FlattenObservation)" if flatten else ""
            raise TypeError(f"SAILReplayBuffer needs a Box observation space, got {observation_space}{hint}.")
        if not isinstance(action_space, (spaces.Box, spaces.Discrete)):
            raise ValueError(f"SAILReplayBuffer needs a Box or Discrete action space, got {action_space}.")
        super().__init__(buffer_size, observation_space, action_space, *args, **kwargs)
        if self.optimize_memory_usage:
            raise ValueError("SAILReplayBuffer does not support optimize_memory_usage=True.")
        if absorbing_per_episode < 1:
            raise ValueError(f"absorbing_per_episode must be >= 1, got {absorbing_per_episode}.")
        if absorbing and len(observation_space.shape) != 1:
            raise ValueError(f"Absorbing states need a flat Box observation space, got {observation_space}.")
        self.absorbing, self.absorbing_per_episode = absorbing, absorbing_per_episode
        self.reward_model = None
        # r_red of each stored transition (NaN: not computed yet) and the reward model it is of
        self._r_red: np.ndarray | None = None
        self._r_red_of: SAILReward | None = None
        self.last_reward_mean = float("nan")
        self.last_r_red_mean = float("nan")  # the support term of the same batch (SAIL, SAIL-b, RED)

    # ------------------------------------------------------------------ the reward
    def env_actions(self, actions: np.ndarray) -> np.ndarray:
        """
        :param actions: actions as stored (SB3's off-policy algorithms store Box actions scaled to ``[-1, 1]``)
        :return: the actions the environment received
        """
        if isinstance(self.action_space, spaces.Box):
            low, high = self.action_space.low, self.action_space.high
            return (low + 0.5 * (actions + 1.0) * (high - low)).astype(np.float32)
        return actions.reshape(len(actions))

    def _reward_model(self) -> SAILReward:
        if self.reward_model is None:
            raise RuntimeError(
                "This SAILReplayBuffer has no reward model: train with its callback, "
                "model.learn(..., callback=SAILReplayCallback(reward_model)), which attaches it."
            )
        return self.reward_model

    def transitions(self, batch_inds: np.ndarray, env_indices: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """:return: raw observations and the environment's actions of the stored transitions ``(batch_inds, env_indices)``"""
        return self.observations[batch_inds, env_indices], self.env_actions(self.actions[batch_inds, env_indices])

    def sample_pairs(self, batch_size: int, recent: int | None = None) -> tuple[np.ndarray, np.ndarray]:
        """
        Sample stored (observation, action) pairs uniformly, for the discriminator.

        :param batch_size: pairs to draw (with replacement)
        :param recent: draw from the latest ``recent`` steps (rows of ``n_envs`` transitions) only;
            ``None``: from the whole buffer
        :return: raw observations and the environment's actions
        """
        stored = self.size()
        if stored == 0:
            raise ValueError("The replay buffer is empty.")
        window = stored if recent is None else min(recent, stored)
        back = np.random.randint(1, window + 1, size=batch_size)  # 1: the latest row
        batch_inds = (self.pos - back) % self.buffer_size
        env_indices = np.random.randint(0, high=self.n_envs, size=batch_size)
        return self.transitions(batch_inds, env_indices)

    def _support(
        self, model: SAILReward, batch_inds: np.ndarray, env_indices: np.ndarray, obs: np.ndarray, acts: np.ndarray
    ) -> np.ndarray:
        """:return: ``r_red`` of the sampled transitions, computed once per stored transition and reward model"""
        if self._r_red is None or self._r_red_of is not model:
            self._r_red = np.full((self.buffer_size, self.n_envs), np.nan, dtype=np.float32)
            self._r_red_of = model
        r_red = self._r_red[batch_inds, env_indices]
        missing = np.isnan(r_red)
        if missing.any():
            r_red[missing] = model.support(obs[missing], acts[missing])
            self._r_red[batch_inds[missing], env_indices[missing]] = r_red[missing]
        return r_red

    def _get_samples(self, batch_inds: np.ndarray, env: VecNormalize | None = None) -> ReplayBufferSamples:
        env_indices = np.random.randint(0, high=self.n_envs, size=(len(batch_inds),))
        obs, acts = self.transitions(batch_inds, env_indices)
        model = self._reward_model()
        # the support estimator is fixed after its fit: only the discriminator's part is new in each batch
        r_red = self._support(model, batch_inds, env_indices, obs, acts) if model.red is not None else None
        parts = model.components(obs, acts, r_red=r_red)
        rewards = parts["reward"].astype(np.float32, copy=False)
        self.last_reward_mean = float(rewards.mean())
        if "r_red" in parts:
            self.last_r_red_mean = float(parts["r_red"].mean())
        # a Box observation space (checked at construction): SB3's normaliser gives arrays, not dicts
        data: tuple[np.ndarray, ...] = (
            cast(np.ndarray, self._normalize_obs(obs, env)),
            self.actions[batch_inds, env_indices, :],
            cast(np.ndarray, self._normalize_obs(self.next_observations[batch_inds, env_indices, :], env)),
            # a truncation is not a termination: the target bootstraps there
            (self.dones[batch_inds, env_indices] * (1 - self.timeouts[batch_inds, env_indices])).reshape(-1, 1),
            # the learned reward is not normalised: VecNormalize's statistics are the environment's reward's
            rewards.reshape(-1, 1).astype(np.float32),
        )
        return ReplayBufferSamples(*(self.to_torch(array) for array in data))

    # ------------------------------------------------------------------ storing
    def _add_row(self, *transitions: Any) -> None:
        """SB3's ``add`` (same arguments), forgetting the support terms of the row it overwrites."""
        if self._r_red is not None:
            self._r_red[self.pos] = np.nan
        super().add(*transitions)

    def add(
        self,
        obs: np.ndarray,
        next_obs: np.ndarray,
        action: np.ndarray,
        reward: np.ndarray,
        done: np.ndarray,
        infos: list[dict[str, Any]],
    ) -> None:
        if not self.absorbing:
            self._add_row(obs, next_obs, action, reward, done, infos)
            return
        done = np.asarray(done, dtype=bool).reshape(self.n_envs)
        truncated = np.array([info.get("TimeLimit.truncated", False) for info in infos], dtype=bool)
        terminal = done & ~truncated
        if not terminal.any():
            self._add_row(obs, next_obs, action, reward, done, infos)
            return
        absorbing = np.tile(absorbing_observation(self.obs_shape[0]), (self.n_envs, 1)).astype(self.observations.dtype)
        next_obs = np.array(next_obs, copy=True)
        next_obs[terminal] = absorbing[terminal]
        self._add_row(obs, next_obs, action, reward, done & ~terminal, infos)
        no_info: list[dict[str, Any]] = [{} for _ in range(self.n_envs)]
        for _ in range(self.absorbing_per_episode):
            self._add_row(absorbing, absorbing, self._random_actions(), np.zeros(self.n_envs), np.zeros(self.n_envs), no_info)

    def _random_actions(self) -> np.ndarray:
        """:return: one random action per environment, as the algorithm stores them"""
        space = self.action_space
        if not isinstance(space, spaces.Discrete):
            return np.random.uniform(-1.0, 1.0, size=(self.n_envs, self.action_dim)).astype(np.float32)
        start = int(space.start)
        return np.random.randint(start, start + int(space.n), size=(self.n_envs, 1))

    # ------------------------------------------------------------------ pickling
    def __getstate__(self) -> dict[str, Any]:
        # save_replay_buffer pickles the buffer; the reward model has its own file (SAILReward.save)
        # and is attached again by the callback when training resumes
        state = self.__dict__.copy()
        state["reward_model"] = None
        state["_r_red"], state["_r_red_of"] = None, None  # recomputed from the attached model
        return state

    def __setstate__(self, state: dict[str, Any]) -> None:
        # a buffer pickled by an earlier version lacks the attributes added since
        self.__dict__.update({"_r_red": None, "_r_red_of": None, "last_r_red_mean": float("nan"), **state})
