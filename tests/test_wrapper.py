import gymnasium as gym
import numpy as np
import pytest
from conftest import FAST_RED
from stable_baselines3 import PPO
from stable_baselines3.common.env_util import is_wrapped
from stable_baselines3.common.monitor import Monitor

from sb3_sail import SAILReward, SAILWrapper


@pytest.fixture
def env(cartpole_demos):
    return SAILWrapper(gym.make("CartPole-v1"), cartpole_demos.take(2), red_kwargs=FAST_RED, seed=0)


def test_learned_reward_replaces_env_reward_and_true_one_is_kept(env):
    obs, _ = env.reset(seed=0)
    for _ in range(5):
        action = env.action_space.sample()
        expected = env.reward_model(obs[None], np.array([action]))[0]
        obs, reward, _terminated, _truncated, info = env.step(action)
        assert reward == pytest.approx(float(expected))
        assert info["env_reward"] == 1.0  # CartPole's own reward
        assert reward != 1.0


def test_monitor_sits_below_and_records_the_true_return(env):
    assert is_wrapped(env, Monitor) and isinstance(env.env, Monitor)
    env.reset(seed=0)
    done, learned, steps = False, 0.0, 0
    while not done:
        _, r, term, trunc, info = env.step(env.action_space.sample())
        learned, steps, done = learned + r, steps + 1, term or trunc
    assert info["episode"]["r"] == steps  # CartPole pays 1 per step
    assert info["episode"]["r"] != pytest.approx(learned)


def test_existing_monitor_is_reused(cartpole_demos):
    inner = Monitor(gym.make("CartPole-v1"))
    env = SAILWrapper(inner, cartpole_demos.take(1), red_kwargs=FAST_RED)
    assert env.env is inner


def test_pairs_are_recorded_only_while_a_callback_trains(env):
    model = PPO("MlpPolicy", env, n_steps=64, policy_kwargs={"net_arch": [8]})
    env.reset(seed=0)
    env.step(0)
    assert len(env.pairs) == 0  # no callback: nothing accumulates
    model.learn(64, callback=env.callback(train_freq=10))
    assert len(env.pairs) == 64 and not env.pairs.enabled


def test_sb3_does_not_add_a_monitor_above(env):
    model = PPO("MlpPolicy", env, n_steps=64, policy_kwargs={"net_arch": [8]})
    chain, inner = [], model.get_env().envs[0]
    while isinstance(inner, gym.Wrapper):
        chain.append(type(inner))
        inner = inner.env
    assert chain.index(SAILWrapper) < chain.index(Monitor)
    assert chain.count(Monitor) == 1


def test_pairs_are_recorded_as_the_env_saw_them(env):
    env.start_recording()  # as the callback does when training starts
    obs, _ = env.reset(seed=1)
    seen = []
    for _ in range(4):
        a = env.action_space.sample()
        seen.append((obs, a))
        obs, *_ = env.step(a)
    rec_obs, rec_acts = env.pairs.take()
    np.testing.assert_array_equal(rec_obs, np.stack([o for o, _ in seen]))
    np.testing.assert_array_equal(rec_acts, [a for _, a in seen])


def test_reward_model_can_be_given_instead_of_demos(cartpole_demos):
    model = SAILReward(
        gym.make("CartPole-v1").observation_space,
        gym.make("CartPole-v1").action_space,
        cartpole_demos.take(1),
        red_kwargs=FAST_RED,
    )
    env = SAILWrapper(gym.make("CartPole-v1"), reward_model=model)
    assert env.reward_model is model
    with pytest.raises(ValueError, match="was made for"):
        SAILWrapper(gym.make("Pendulum-v1"), reward_model=model)
    with pytest.raises(ValueError, match="Pass expert_demos"):
        SAILWrapper(gym.make("CartPole-v1"))


def test_step_before_reset(env):
    with pytest.raises(gym.error.ResetNeeded):
        env.step(0)


def test_demos_from_a_file(cartpole_demos, tmp_path):
    cartpole_demos.take(1).save(tmp_path / "cp.npz")
    env = SAILWrapper(gym.make("CartPole-v1"), tmp_path / "cp.npz", method="gail")
    assert env.reward_model.method == "gail" and len(env.reward_model.expert_demos) == cartpole_demos.lengths[0]


def test_reward_model_with_settings_of_its_own_is_refused(cartpole_demos):
    model = SAILReward(
        gym.make("CartPole-v1").observation_space, gym.make("CartPole-v1").action_space, cartpole_demos.take(1), method="gail"
    )
    with pytest.raises(ValueError, match="method='sail' was given with a reward_model of method 'gail'"):
        SAILWrapper(gym.make("CartPole-v1"), method="sail", reward_model=model)
    with pytest.raises(ValueError, match="red_kwargs given with a reward_model"):
        SAILWrapper(gym.make("CartPole-v1"), reward_model=model, red_kwargs={"sigma": 1.0})
    assert SAILWrapper(gym.make("CartPole-v1"), method="gail", reward_model=model).reward_model is model


def test_demonstrations_of_another_task_warn(pendulum_demos):
    import dataclasses

    other = dataclasses.replace(pendulum_demos, metadata={**pendulum_demos.metadata, "env_id": "HalfCheetah-v4"})
    with pytest.warns(UserWarning, match="recorded on HalfCheetah-v4, but are used on Pendulum-v1"):
        SAILWrapper(gym.make("Pendulum-v1"), other, "gail", seed=0)
