import gymnasium as gym
import numpy as np
import pytest
import torch as th
from conftest import cartpole_expert
from stable_baselines3 import PPO, SAC
from stable_baselines3.common.env_util import make_vec_env
from stable_baselines3.common.logger import configure
from stable_baselines3.common.vec_env import VecNormalize

from sb3_sail import BCRegularizer, pretrain_policy


class PaysTheOtherAction(gym.Wrapper):
    """CartPole that charges 1 for the action the expert would take: RL drives the clone away."""

    def reset(self, **kwargs):
        self.obs, info = self.env.reset(**kwargs)
        return self.obs, info

    def step(self, action):
        reward = -float(int(action) == cartpole_expert(self.obs))
        self.obs, _, terminated, truncated, info = self.env.step(action)
        return self.obs, reward, terminated, truncated, info


def agreement(model, demos) -> float:
    return float((model.predict(demos.obs, deterministic=True)[0] == demos.acts.reshape(-1)).mean())


def cloned_ppo(demos) -> PPO:
    model = PPO("MlpPolicy", PaysTheOtherAction(gym.make("CartPole-v1")), n_steps=256, learning_rate=1e-3, seed=0)
    pretrain_policy(model, demos, gradient_steps=1000)
    return model


def test_the_pull_keeps_a_cloned_policy_on_the_expert_where_the_reward_drives_it_off(cartpole_demos):
    alone = cloned_ppo(cartpole_demos)
    start = agreement(alone, cartpole_demos)
    alone.learn(4096)
    held = cloned_ppo(cartpole_demos)
    held.learn(4096, callback=BCRegularizer(cartpole_demos, gradient_steps=50))
    assert start > 0.9
    assert agreement(alone, cartpole_demos) < 0.85 and agreement(held, cartpole_demos) > 0.9  # 0.77 and 0.94-0.97


def test_first_rollout_is_left_alone_and_the_rate_decays_to_zero(cartpole_demos, tmp_path):
    model = cloned_ppo(cartpole_demos)
    model.set_logger(configure(str(tmp_path), ["csv"]))
    weights = [p.detach().clone() for p in model.policy.parameters()]
    regularizer = BCRegularizer(cartpole_demos, learning_rate=1e-3, decay_steps=512)
    model.learn(256, callback=regularizer)  # one rollout, one update: no cloning step yet
    model2 = cloned_ppo(cartpole_demos)
    model2.learn(256)
    assert all(th.equal(a, b) for a, b in zip(model.policy.parameters(), model2.policy.parameters(), strict=True))
    assert not all(th.equal(a, b) for a, b in zip(model.policy.parameters(), weights, strict=True))  # PPO did update
    assert regularizer.current_learning_rate() == pytest.approx(5e-4)  # 256 of 512 steps
    model.learn(768, callback=regularizer, reset_num_timesteps=False)
    assert regularizer.current_learning_rate() == 0.0
    log = (tmp_path / "progress.csv").read_text().splitlines()
    header = log[0].split(",")
    rates = [row.split(",")[header.index("sail/bc_learning_rate")] for row in log[1:]]
    assert [float(r) for r in rates if r] == [pytest.approx(5e-4)]  # at 256 steps; at 512 and 768 it is 0, skipped


def test_box_policy_mean_moves_and_its_log_std_does_not(pendulum_env, random_box_demos):
    model = PPO("MlpPolicy", pendulum_env, n_steps=64, seed=0)
    regularizer = BCRegularizer(random_box_demos, gradient_steps=50)
    regularizer.init_callback(model)
    log_std, before = model.policy.log_std.detach().clone(), regularizer.cloner.loss()
    regularizer.cloner.fit(50)
    assert regularizer.cloner.loss() < before
    assert th.equal(model.policy.log_std, log_std)  # exploration is the algorithm's to set


def test_bad_input_is_refused(cartpole_demos, pendulum_env, random_box_demos):
    with pytest.raises(ValueError, match="gradient_steps >= 1"):
        BCRegularizer(cartpole_demos, gradient_steps=0)
    with pytest.raises(ValueError, match="decay_steps >= 1"):
        BCRegularizer(cartpole_demos, decay_steps=0)
    with pytest.raises(ValueError, match="BCRegularizer needs an actor-critic policy"):
        SAC("MlpPolicy", pendulum_env).learn(10, callback=BCRegularizer(random_box_demos))
    with pytest.raises(ValueError, match="shape \\(4,\\), the policy's \\(3,\\)"):
        PPO("MlpPolicy", pendulum_env).learn(10, callback=BCRegularizer(cartpole_demos))


def test_observations_follow_vec_normalize_statistics_as_they_move(cartpole_demos):
    env = VecNormalize(make_vec_env("CartPole-v1", n_envs=1, seed=0), norm_reward=False)
    regularizer = BCRegularizer(cartpole_demos)
    regularizer.init_callback(PPO("MlpPolicy", env, seed=0))
    first = regularizer.cloner._observations().clone()
    env.obs_rms.mean = env.obs_rms.mean + 1.0  # training moved the statistics
    np.testing.assert_allclose(regularizer.cloner._observations().numpy(), env.normalize_obs(cartpole_demos.obs), atol=1e-5)
    assert not th.allclose(first, regularizer.cloner._observations())
