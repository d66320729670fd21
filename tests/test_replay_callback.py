import gymnasium as gym
import numpy as np
import pytest
from conftest import FAST_RED
from stable_baselines3 import PPO, SAC, TD3
from stable_baselines3.common.evaluation import evaluate_policy
from stable_baselines3.common.monitor import Monitor

from sb3_sail import AbsorbingIndicatorWrapper, SAILReplayBuffer, SAILReplayCallback, SAILReward


def sac(env, **kwargs):
    return SAC("MlpPolicy", env, seed=0, replay_buffer_class=SAILReplayBuffer, **kwargs)


@pytest.fixture
def reward(pendulum_env, pendulum_demos):
    space = pendulum_env.observation_space, pendulum_env.action_space
    return SAILReward(*space, pendulum_demos, "sail-b", red_kwargs=FAST_RED, seed=0)


def test_discriminator_trains_on_batches_of_the_stated_size_on_its_schedule(pendulum_env, reward, monkeypatch):
    sizes = []
    train = reward.train_discriminator
    monkeypatch.setattr(reward, "train_discriminator", lambda obs, acts: sizes.append(len(obs)) or train(obs, acts))
    model = sac(pendulum_env, learning_starts=10_000)  # the policy does not train: only the schedule matters
    callback = SAILReplayCallback(reward, train_freq=20, gradient_steps=3, batch_size=48, learning_starts=100)
    model.learn(300, callback=callback)
    assert model.replay_buffer.reward_model is reward
    # steps 120, 140, ..., 300 (after learning_starts, as SB3's own training): 10 updates of 3
    # steps, each on 48 pairs of the buffer, never one
    assert sizes == [48] * 30
    assert reward.n_disc_updates == 30


def test_the_schedule_resumes_where_it_stopped(pendulum_env, pendulum_demos, reward, tmp_path):
    def run(steps, model=None):
        model = model or sac(pendulum_env, learning_starts=50, gradient_steps=1)
        model.learn(steps, callback=SAILReplayCallback(model_reward[0], train_freq=25), reset_num_timesteps=False)
        return model

    model_reward = [reward]
    model = run(200)
    model.save(tmp_path / "model.zip")
    model.save_replay_buffer(tmp_path / "buffer.pkl")
    reward.save(tmp_path / "reward.pt")
    resumed = SAC.load(tmp_path / "model.zip", env=pendulum_env)
    resumed.load_replay_buffer(tmp_path / "buffer.pkl")
    model_reward[0] = SAILReward.load(tmp_path / "reward.pt")
    run(200, resumed)
    assert resumed.num_timesteps == 400 and resumed.replay_buffer.size() == 400
    assert resumed.replay_buffer.reward_model is model_reward[0]  # attached again
    # updates at steps 75, 100, ..., 400, across the stop at 200
    assert model_reward[0].n_disc_updates == 14


def test_sac_imitates_a_pendulum_swing_up_from_the_learned_reward(pendulum_demos):
    # measured: -132.6 after 5000 steps (expert -180, random about -1200; 4000 steps: -659); small
    # networks because SAC's update per step is what this test's time goes to
    env = gym.make("Pendulum-v1")
    demos = pendulum_demos.subsample(5, seed=0)
    reward = SAILReward(env.observation_space, env.action_space, demos, "sail-b", red_kwargs=FAST_RED, seed=0)
    model = sac(env, learning_rate=1e-3, policy_kwargs={"net_arch": [64, 64]})
    model.learn(5000, callback=SAILReplayCallback(reward))
    mean, _ = evaluate_policy(model, Monitor(gym.make("Pendulum-v1")), n_eval_episodes=10)
    # on the environment's own reward, never shown to the agent: -500 is 0.7 of the way from a
    # random policy (about -1200) to the expert
    assert mean > -500, mean


def test_refuses_what_it_cannot_train(pendulum_env, pendulum_demos, reward, cartpole_demos):
    with pytest.raises(ValueError, match="on-policy"):
        PPO("MlpPolicy", pendulum_env, n_steps=64).learn(64, callback=SAILReplayCallback(reward))
    with pytest.raises(ValueError, match="replay_buffer_class=SAILReplayBuffer"):
        TD3("MlpPolicy", pendulum_env, learning_starts=1000).learn(10, callback=SAILReplayCallback(reward))
    absorbing_env = AbsorbingIndicatorWrapper(pendulum_env)
    with pytest.raises(ValueError, match="shape"):
        sac(absorbing_env).learn(10, callback=SAILReplayCallback(reward))
    with pytest.raises(ValueError, match="absorbing"):
        sac(pendulum_env, replay_buffer_kwargs={"absorbing": True}).learn(10, callback=SAILReplayCallback(reward))
    last = SAILReward(
        absorbing_env.observation_space,
        absorbing_env.action_space,
        pendulum_demos,
        "gail",
        absorbing=True,
        absorbing_state="last",
        max_episode_steps=200,
        seed=0,
    )
    with pytest.raises(ValueError, match="absorbing_state='last'"):
        sac(absorbing_env, replay_buffer_kwargs={"absorbing": True}).learn(10, callback=SAILReplayCallback(last))
    with pytest.raises(ValueError, match="batch_size"):
        SAILReplayCallback(reward, batch_size=0)
    with pytest.raises(TypeError, match="SAILReward"):
        SAILReplayCallback(object())  # type: ignore[arg-type]


def test_a_reward_without_discriminator_is_only_relabelled(pendulum_env, pendulum_demos):
    space = pendulum_env.observation_space, pendulum_env.action_space
    red = SAILReward(*space, pendulum_demos, "red", red_kwargs=FAST_RED, seed=0)
    model = sac(pendulum_env, learning_starts=50, gradient_steps=1)
    model.learn(100, callback=SAILReplayCallback(red))
    assert red.n_disc_updates == 0
    batch = model.replay_buffer.sample(16)
    assert np.all((batch.rewards.numpy() >= 0) & (batch.rewards.numpy() <= 1))


def test_sb3_contrib_tqc_and_several_environments_train_unchanged(pendulum_demos, reward):
    from sb3_contrib import TQC
    from stable_baselines3.common.env_util import make_vec_env

    venv = make_vec_env("Pendulum-v1", n_envs=2, seed=0)
    model = TQC("MlpPolicy", venv, learning_starts=100, seed=0, replay_buffer_class=SAILReplayBuffer)
    model.learn(300, callback=SAILReplayCallback(reward, batch_size=32))
    # 2 environments: steps of 2 transitions, updates after learning_starts (num_timesteps 102 ... 300)
    assert reward.n_disc_updates == 100
    assert model.replay_buffer.reward_model is reward
