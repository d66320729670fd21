import gymnasium as gym
import numpy as np
import pytest
import torch as th
from sb3_contrib import TRPO
from stable_baselines3 import A2C, PPO, SAC
from stable_baselines3.common.env_util import make_vec_env
from stable_baselines3.common.evaluation import evaluate_policy
from stable_baselines3.common.vec_env import VecNormalize

from sb3_sail import AbsorbingStateWrapper, Demonstrations, pretrain_policy


def test_cloned_cartpole_policy_balances_and_keeps_its_exploration(cartpole_demos):
    env = VecNormalize(make_vec_env("CartPole-v1", n_envs=1, seed=0), norm_reward=False)
    model = PPO("MlpPolicy", env, seed=0)
    env.training = False  # evaluations must not move the statistics
    before, _ = evaluate_policy(model, env, n_eval_episodes=5, deterministic=True)
    loss = pretrain_policy(model, cartpole_demos, gradient_steps=1500)
    # the running statistics start from the expert's states, the policy is fitted on those inputs
    np.testing.assert_allclose(env.obs_rms.mean, cartpole_demos.obs.mean(axis=0), rtol=1e-5, atol=1e-6)
    after, _ = evaluate_policy(model, env, n_eval_episodes=5, deterministic=True)
    obs = th.as_tensor(env.normalize_obs(cartpole_demos.obs))
    agree = (model.policy.predict(obs.numpy(), deterministic=True)[0] == cartpole_demos.acts.reshape(-1)).mean()
    assert loss < 0.3 and agree > 0.9
    assert after == 500 > before  # the scripted expert balances for the full 500 steps


@pytest.mark.parametrize("algo", [PPO, A2C, TRPO])
def test_box_policy_mean_follows_the_expert_and_log_std_is_untouched(algo, pendulum_env):
    rng = np.random.default_rng(0)
    obs = rng.uniform(-1, 1, size=(300, 3)).astype(np.float32)
    acts = np.clip(obs[:, :1] * 3.0, -2, 2).astype(np.float32)  # some saturate at the bounds
    demos = Demonstrations.from_arrays(obs, acts, [100, 100, 100])
    model = algo("MlpPolicy", pendulum_env, seed=0)
    log_std = model.policy.log_std.detach().clone()
    pretrain_policy(model, demos, gradient_steps=1000)
    mean = model.policy.predict(obs, deterministic=True)[0]
    assert np.abs(mean - acts).mean() < 0.15
    assert th.equal(model.policy.log_std, log_std)


def test_statistics_already_gathered_are_kept(cartpole_demos):
    env = VecNormalize(make_vec_env("CartPole-v1", n_envs=1, seed=0))
    env.reset()
    for _ in range(20):
        env.step(np.array([0]))
    seen = env.obs_rms.mean.copy()
    pretrain_policy(PPO("MlpPolicy", env, seed=0), cartpole_demos, gradient_steps=1)
    np.testing.assert_array_equal(env.obs_rms.mean, seen)


def test_absorbing_indicator_is_added_to_the_expert_states(cartpole_demos):
    env = AbsorbingStateWrapper(gym.make("CartPole-v1"))
    model = PPO("MlpPolicy", env, seed=0)
    assert pretrain_policy(model, cartpole_demos, gradient_steps=500) < 0.4


def test_bad_input_is_refused(cartpole_demos, pendulum_env, random_box_demos):
    with pytest.raises(ValueError, match="shape \\(4,\\), the policy's \\(3,\\)"):
        pretrain_policy(PPO("MlpPolicy", pendulum_env), cartpole_demos)
    with pytest.raises(ValueError, match="actor-critic policy"):
        pretrain_policy(SAC("MlpPolicy", pendulum_env), random_box_demos)
    with pytest.raises(ValueError, match="gradient_steps >= 0"):
        pretrain_policy(PPO("MlpPolicy", pendulum_env), random_box_demos, gradient_steps=-1)
