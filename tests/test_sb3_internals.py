"""What sb3-sail relies on in Stable-Baselines3 beyond its public API: these fail first when SB3 changes it."""

import gymnasium as gym
import numpy as np
from stable_baselines3 import PPO
from stable_baselines3.common.buffers import ReplayBuffer, RolloutBuffer
from stable_baselines3.common.callbacks import BaseCallback
from stable_baselines3.common.on_policy_algorithm import OnPolicyAlgorithm

from sb3_sail.sb3_internals import last_episode_starts, last_observations, set_last_observations


class AtRolloutEnd(BaseCallback):
    def _on_step(self) -> bool:
        return True

    def _on_rollout_end(self) -> None:
        self.actions = self.model.rollout_buffer.actions.copy()
        self.obs, self.starts = last_observations(self.model), last_episode_starts(self.model)


def test_an_on_policy_rollout_keeps_the_sampled_actions_and_the_next_observations():
    # the policy's std (e^1.5) reaches far past Pendulum's bound of 2
    model = PPO("MlpPolicy", gym.make("Pendulum-v1"), n_steps=64, batch_size=64, policy_kwargs={"log_std_init": 1.5}, seed=0)
    probe = AtRolloutEnd()
    model.learn(64, callback=probe)
    assert isinstance(model.rollout_buffer, RolloutBuffer) and probe.actions.shape == (64, 1, 1)
    assert np.abs(probe.actions).max() > 2.0  # as sampled, before SB3 clipped them for the environment
    assert probe.obs.shape == (1, 3) and probe.starts.shape == (1,)
    set_last_observations(model, probe.obs * 0)
    assert np.all(last_observations(model) == 0)


def test_the_collect_rollouts_and_sampling_that_sb3_sail_hooks_are_where_it_expects_them():
    # the callback rewards rollouts in one batch only under SB3's own collect_rollouts; the replay
    # buffer relabels rewards in _get_samples
    assert callable(OnPolicyAlgorithm.collect_rollouts)
    assert "batch_inds" in ReplayBuffer._get_samples.__code__.co_varnames
