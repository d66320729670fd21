import gymnasium as gym
import numpy as np
import pytest
from conftest import cartpole_expert

from sb3_sail.demos.rollouts import collect_demos


def test_records_every_pair_return_and_metadata():
    env = gym.make("CartPole-v1")
    demos = collect_demos(env, cartpole_expert, n_episodes=2, seed=0)
    assert demos.n_trajectories == 2 and len(demos) == demos.lengths.sum()
    np.testing.assert_array_equal(demos.returns, demos.lengths)  # CartPole pays 1 per step
    assert demos.metadata["env_id"] == "CartPole-v1" and demos.metadata["seed"] == 0
    assert demos.metadata["return_mean"] == pytest.approx(np.mean(demos.returns))
    # Replaying the recorded actions from the same seed reproduces the recorded observations.
    obs, _ = env.reset(seed=0)
    for o, a in zip(*next(demos.trajectories()), strict=False):
        np.testing.assert_array_equal(o, obs)
        obs, *_ = env.step(int(a))


def test_terminal_flag_distinguishes_termination_from_time_limit():
    env = gym.make("CartPole-v1")
    expert = collect_demos(env, cartpole_expert, n_episodes=1, seed=0)
    falls = collect_demos(env, lambda obs: 0, n_episodes=1, seed=0)
    assert expert.lengths[0] == 500 and not expert.terminal[0]  # truncated by the time limit
    assert falls.terminal[0]


def test_sb3_model_as_policy():
    from stable_baselines3 import PPO

    model = PPO("MlpPolicy", "CartPole-v1", policy_kwargs={"net_arch": [8]}, seed=0)
    demos = collect_demos(gym.make("CartPole-v1"), model, n_episodes=1, seed=0)
    assert demos.acts.dtype.kind == "i"


def test_lunar_lander_heuristic_lands(lunar_demos):
    assert lunar_demos.metadata["return_mean"] > 200
