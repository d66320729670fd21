import dataclasses

import gymnasium as gym
import numpy as np
import pytest
import torch as th
from sb3_contrib import TRPO
from stable_baselines3 import A2C, PPO, SAC
from stable_baselines3.common.env_util import make_vec_env
from stable_baselines3.common.evaluation import evaluate_policy
from stable_baselines3.common.vec_env import VecNormalize

from sb3_sail import AbsorbingStateWrapper, BCRegularizer, Demonstrations, pretrain_policy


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
    with pytest.raises(
        ValueError, match="observations have shape \\(4,\\) per pair, but the observation space has shape \\(3,\\)"
    ):
        pretrain_policy(PPO("MlpPolicy", pendulum_env), cartpole_demos)
    with pytest.raises(ValueError, match="actor-critic policy"):
        pretrain_policy(SAC("MlpPolicy", pendulum_env), random_box_demos)
    with pytest.raises(ValueError, match="gradient_steps >= 0"):
        pretrain_policy(PPO("MlpPolicy", pendulum_env), random_box_demos, gradient_steps=-1)


def test_demonstration_actions_are_checked_against_the_models_action_space(cartpole_demos, random_box_demos):
    """Actions of the wrong shape, or floats for a Discrete env, once cloned silently to chance level."""
    two_dims = PPO("MlpPolicy", gym.make("MountainCarContinuous-v0"))  # (1,) actions: demos with (2,)
    wide = Demonstrations.from_arrays(np.zeros((120, 2), np.float32), np.zeros((120, 2), np.float32), random_box_demos.lengths)
    with pytest.raises(ValueError, match="actions have shape \\(2,\\) per pair, but the action space has shape \\(1,\\)"):
        pretrain_policy(two_dims, wide)
    cartpole = PPO("MlpPolicy", gym.make("CartPole-v1"))
    floats = dataclasses.replace(cartpole_demos, acts=cartpole_demos.acts * 0.9)
    with pytest.raises(ValueError, match="is not an integer, as the action space Discrete\\(2\\) needs"):
        pretrain_policy(cartpole, floats)
    pairs = dataclasses.replace(cartpole_demos, acts=np.stack([cartpole_demos.acts] * 2, axis=1))
    with pytest.raises(ValueError, match="takes one integer"):
        pretrain_policy(cartpole, pairs)
    out_of_range = dataclasses.replace(cartpole_demos, acts=np.where(cartpole_demos.acts == 1, 3, 0))
    with pytest.raises(ValueError, match="outside the action space's range \\[0, 1\\]"):
        BCRegularizer(out_of_range).init_callback(cartpole)  # at the start, not at the first fit


def test_one_extra_feature_is_padded_only_for_an_absorbing_state_wrapper(random_box_demos):
    """TimeFeatureWrapper adds a feature too, and it is 1 at the start, not 0: no guessing."""
    from sb3_contrib.common.wrappers import TimeFeatureWrapper

    model = PPO("MlpPolicy", TimeFeatureWrapper(gym.make("Pendulum-v1")))
    with pytest.raises(
        ValueError, match="observations have shape \\(3,\\) per pair, but the observation space has shape \\(4,\\)"
    ):
        pretrain_policy(model, random_box_demos)
