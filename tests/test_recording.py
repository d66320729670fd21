import gymnasium as gym
import numpy as np
from conftest import FAST_RED
from stable_baselines3 import PPO

from sb3_sail import SAILWrapper


def make_wrapper(random_box_demos):
    return SAILWrapper(gym.make("Pendulum-v1"), random_box_demos, method="sail-b", red_kwargs=FAST_RED, seed=0)


def test_pairs_are_recorded_only_while_a_callback_records(random_box_demos):
    env = make_wrapper(random_box_demos)
    env.reset(seed=0)
    env.step(env.action_space.sample())
    assert len(env.pairs) == 0  # no callback: nothing kept
    env.start_recording()
    for _ in range(3):
        env.step(env.action_space.sample())
    assert len(env.pairs) == 3
    env.stop_recording()
    env.step(env.action_space.sample())
    assert len(env.pairs) == 3


def test_deferred_steps_earn_0_and_hand_their_pairs_over_in_order(random_box_demos):
    env = make_wrapper(random_box_demos)
    obs, _ = env.reset(seed=0)
    env.defer_rewards()
    seen, actions = [], []
    for _ in range(4):
        action = env.action_space.sample()
        seen.append(obs)
        actions.append(action)
        obs, reward, *_ = env.step(action)
        assert reward == 0.0
    deferred = env.take_deferred()
    assert deferred is not None
    np.testing.assert_array_equal(deferred[0], np.array(seen))
    np.testing.assert_array_equal(deferred[1], np.array(actions))
    assert env.take_deferred() is None  # taken once; steps are rewarded again
    assert env.step(env.action_space.sample())[1] != 0.0


def test_the_callback_trains_through_the_wrappers_interface_alone(random_box_demos):
    env = make_wrapper(random_box_demos)
    model = PPO("MlpPolicy", env, n_steps=64, batch_size=64, n_epochs=1, seed=0)
    callback = env.callback(train_freq=1)
    model.learn(128, callback=callback)
    assert env.reward_model.n_disc_updates == 2 and callback.batches_rewards
    assert not env.pairs.enabled and env.take_deferred() is None  # recording stopped with the training run
