import gymnasium as gym
import numpy as np
import pytest

from sb3_sail import UnclippedActions


class Recorder(gym.Wrapper):
    """Keeps the actions that reach the environment."""

    def __init__(self, env):
        super().__init__(env)
        self.received = []

    def step(self, action):
        self.received.append(np.array(action))
        return self.env.step(action)


def test_environment_gets_the_action_clipped_and_wrappers_above_see_it_as_sampled():
    inner = Recorder(gym.make("Pendulum-v1"))
    env = UnclippedActions(inner)
    env.reset(seed=0)
    assert env.action_space.contains(np.array([5.0], dtype=np.float32))  # SB3 leaves it as sampled
    assert np.isfinite(env.action_space.low).all()  # SB3 refuses infinite bounds
    env.step(np.array([5.0]))
    env.step(np.array([-0.5]))
    assert [float(a[0]) for a in inner.received] == [2.0, -0.5]


def test_discrete_actions_are_refused():
    with pytest.raises(TypeError, match="Box"):
        UnclippedActions(gym.make("CartPole-v1"))
