import gymnasium as gym
import numpy as np
import pytest
from stable_baselines3.common.callbacks import BaseCallback
from stable_baselines3.common.vec_env import unwrap_vec_wrapper

from sb3_sail import VecSAILWrapper
from sb3_sail.experiments.actions import UnclippedActions
from sb3_sail.experiments.runner import train
from sb3_sail.experiments.spec import RunSpec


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


class LargestAction(BaseCallback):
    """The largest |action| the reward wrapper was given."""

    def __init__(self):
        super().__init__()
        self.largest = 0.0

    def _on_step(self) -> bool:
        wrapper = unwrap_vec_wrapper(self.training_env, VecSAILWrapper)
        self.largest = max(self.largest, float(np.abs(wrapper._actions).max()))
        return True


@pytest.mark.parametrize("raw", [False, True])
def test_the_reward_sees_the_sampled_action_only_with_raw_actions(raw, pendulum_demos, tmp_path):
    demos_file = tmp_path / "pendulum.npz"
    pendulum_demos.save(demos_file)
    spec = RunSpec.for_task(
        "Pendulum-v1",
        "gail",
        demos=str(demos_file),
        raw_actions=raw,
        n_trajectories=2,
        subsample=5,
        total_steps=1024,
        n_envs=2,
        eval_every=1024,
        eval_episodes=1,
        final_episodes=2,
        bc_init=0,
        algo_kwargs={"policy_kwargs": {"log_std_init": 1.5}},  # std 4.5 against Pendulum's bound of 2
    )
    seen = LargestAction()
    result = train(spec, tmp_path / "run", callback=seen)
    assert (seen.largest > 2.0) == raw
    assert np.isfinite(result["final"]["returns"]).all()


def test_raw_actions_are_refused_where_no_on_policy_reward_samples_them():
    with pytest.raises(ValueError, match="squashes"):
        RunSpec.for_task("Pendulum-v1", "gail", demos="x.npz", algo="sac", raw_actions=True)
    with pytest.raises(ValueError, match="BC"):
        RunSpec.for_task("Pendulum-v1", "bc", demos="x.npz", raw_actions=True)
