import gymnasium as gym
import numpy as np
import pytest

from sb3_sail.experiments.corridor import CORRIDOR_ID, CRASH, LEFT, RIGHT, Corridor, corridor_expert


def test_the_expert_reaches_the_goal_and_only_the_goal_and_a_crash_end_an_episode():
    env = gym.make(CORRIDOR_ID)
    obs, _ = env.reset(seed=0)
    assert obs.argmax() == 0 and obs.sum() == 1
    outcomes = [env.step(corridor_expert(obs))[1:] for _ in range(6)]
    assert [terminated for _, terminated, *_ in outcomes] == [False] * 5 + [True]
    assert outcomes[-1] == (1.0, True, False, {"outcome": "goal"})
    env.reset(seed=0)
    obs, *_ = env.step(LEFT)  # the wall at 0
    assert obs.argmax() == 0
    assert env.step(CRASH)[1:3] == (-1.0, True)


def test_walking_on_ends_at_the_time_limit():
    env = gym.make(CORRIDOR_ID)
    env.reset(seed=0)
    for step in range(1, 61):
        _, reward, terminated, truncated, _ = env.step(RIGHT if step % 2 else LEFT)
        assert reward == 0.0 and not terminated
    assert truncated


def test_length_is_checked():
    assert Corridor(length=3).observation_space.shape == (4,)
    with pytest.raises(ValueError, match="length >= 1"):
        Corridor(length=0)
    assert np.array_equal(Corridor(2).reset()[0], [1, 0, 0])
