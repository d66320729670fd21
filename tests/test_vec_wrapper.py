import gymnasium as gym
import numpy as np
import pytest
from conftest import FAST_RED
from stable_baselines3.common.env_util import make_vec_env
from stable_baselines3.common.vec_env import (
    DummyVecEnv,
    SubprocVecEnv,
    VecMonitor,
    VecNormalize,
)

from sb3_sail import SAILCallback, SAILReward, SAILWrapper, VecSAILWrapper


@pytest.fixture
def reward_model(random_box_demos, pendulum_env):
    model = SAILReward(
        pendulum_env.observation_space, pendulum_env.action_space, random_box_demos, red_kwargs=FAST_RED, seed=0
    )
    rng = np.random.default_rng(0)
    model.train_discriminator(rng.normal(size=(64, 3)), rng.uniform(-2, 2, size=(64, 1)))
    return model


def run(venv, n_steps=60, seed=0):
    rng = np.random.default_rng(seed)
    venv.seed(seed)
    venv.reset()
    rewards, infos = [], []
    for _ in range(n_steps):
        _, r, _, i = venv.step(rng.uniform(-3, 3, size=(venv.num_envs, 1)).astype(np.float32))
        rewards.append(r)
        infos.append(i)
    return np.array(rewards), infos


def test_same_rewards_as_single_env_wrapper(reward_model):
    single = DummyVecEnv([lambda: SAILWrapper(gym.make("Pendulum-v1"), reward_model=reward_model) for _ in range(3)])
    vec = VecSAILWrapper(make_vec_env("Pendulum-v1", n_envs=3), reward_model=reward_model)
    r_single, _ = run(single)
    r_vec, infos = run(vec)
    np.testing.assert_allclose(r_vec, r_single, rtol=1e-5, atol=1e-7)
    assert r_vec.dtype == np.float32
    assert all("env_reward" in info for step in infos for info in step)


def test_works_under_subprocvecenv(reward_model):
    dummy = VecSAILWrapper(make_vec_env("Pendulum-v1", n_envs=2), reward_model=reward_model)
    sub = VecSAILWrapper(make_vec_env("Pendulum-v1", n_envs=2, vec_env_cls=SubprocVecEnv), reward_model=reward_model)
    sub.start_recording()
    try:
        r_dummy, _ = run(dummy, 20)
        r_sub, _infos = run(sub, 20)
    finally:
        sub.close()
    np.testing.assert_allclose(r_sub, r_dummy, rtol=1e-5, atol=1e-7)
    assert len(sub.pairs) == 40  # the pairs were kept in the main process


def test_env_reward_kept_and_true_episode_return_logged(reward_model):
    vec = VecSAILWrapper(DummyVecEnv([lambda: gym.make("Pendulum-v1")]), reward_model=reward_model)
    assert isinstance(vec.venv, VecMonitor)  # no Monitor below: one was added
    vec.reset()
    true_total, learned_total = 0.0, 0.0
    for _ in range(200):  # Pendulum's time limit
        _, r, done, info = vec.step(np.zeros((1, 1), dtype=np.float32))
        true_total += info[0]["env_reward"]
        learned_total += r[0]
    assert done[0]
    assert info[0]["episode"]["r"] == pytest.approx(true_total, rel=1e-5)
    assert not np.isclose(true_total, learned_total)


def test_raw_observations_reach_the_reward_under_vecnormalize(reward_model):
    vec = VecSAILWrapper(make_vec_env("Pendulum-v1", n_envs=2), reward_model=reward_model)
    vec.start_recording()
    norm = VecNormalize(vec, norm_obs=True, norm_reward=False)
    norm.seed(0)
    policy_obs = [norm.reset()]
    raw_obs = [norm.get_original_obs()]
    for _ in range(30):
        policy_obs.append(norm.step(np.full((2, 1), 2.0, dtype=np.float32))[0])
        raw_obs.append(norm.get_original_obs())
    seen_obs, _ = vec.pairs.take()
    np.testing.assert_allclose(seen_obs, np.concatenate(raw_obs[:-1]), rtol=1e-6)
    assert not np.allclose(seen_obs, np.concatenate(policy_obs[:-1]), atol=0.1)


def test_refuses_to_sit_above_vecnormalize(reward_model):
    with pytest.raises(ValueError, match="below VecNormalize"):
        VecSAILWrapper(VecNormalize(make_vec_env("Pendulum-v1", n_envs=1)), reward_model=reward_model)


def test_pairs_are_the_previous_obs_and_the_actions(reward_model):
    vec = VecSAILWrapper(make_vec_env("Pendulum-v1", n_envs=2), reward_model=reward_model)
    vec.start_recording()
    obs = vec.reset()
    actions = np.array([[0.5], [-1.0]], dtype=np.float32)
    vec.step(actions)
    seen_obs, seen_acts = vec.pairs.take()
    np.testing.assert_array_equal(seen_obs, obs)
    np.testing.assert_array_equal(seen_acts, actions)


@pytest.mark.parametrize("vectorised", [True, False])
def test_outside_training_the_environments_reward_on_request(reward_model, vectorised):
    """An evaluation copy of the wrapper (the zoo's enjoy) prints the task's return; training gets the learned reward."""
    from stable_baselines3 import PPO

    if vectorised:
        venv = VecSAILWrapper(make_vec_env("Pendulum-v1", n_envs=2), reward_model=reward_model, outside_training="env")
        wrapper = venv
    else:
        wrapper = SAILWrapper(gym.make("Pendulum-v1"), reward_model=reward_model, outside_training="env")
        venv = DummyVecEnv([lambda: wrapper])
    rewards, infos = run(venv, n_steps=20)
    np.testing.assert_allclose(rewards, [[info["env_reward"] for info in step] for step in infos], rtol=1e-6)
    served = []

    class Spy(SAILCallback):
        def _on_step(self):
            served.append(self.locals["rewards"].copy())
            return super()._on_step()

    PPO("MlpPolicy", venv, n_steps=32, batch_size=32, seed=0).learn(32, callback=Spy(wrapper, batch_rewards=False))
    env_served = np.array([[info["env_reward"] for info in step] for step in infos])
    assert np.all(np.concatenate(served) >= 0) and np.all(env_served < 0)  # learned (>= 0), not Pendulum's (< 0)
    after, infos = run(venv, n_steps=5)
    np.testing.assert_allclose(after, [[info["env_reward"] for info in step] for step in infos], rtol=1e-6)
    with pytest.raises(ValueError, match="outside_training must be 'learned' or 'env'"):
        VecSAILWrapper(make_vec_env("Pendulum-v1", n_envs=1), reward_model=reward_model, outside_training="true")


def test_under_unclipped_actions_demonstrations_beyond_the_real_bounds_warn_once(pendulum_demos):
    import dataclasses
    import warnings

    from stable_baselines3.common.env_util import make_vec_env

    from sb3_sail import UnclippedActions

    scaled = dataclasses.replace(pendulum_demos, acts=pendulum_demos.acts * 100)
    for below, sampled, actions, message in (
        (UnclippedActions, None, "recorded", "sees these as recorded"),
        (UnclippedActions, None, "executed", "They are clipped to the bounds"),
        (None, True, "executed", "They are clipped to the bounds"),
    ):
        venv = make_vec_env("Pendulum-v1", n_envs=2, seed=0, wrapper_class=below)
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            wrapper = VecSAILWrapper(venv, scaled, "gail", seed=0, sampled_actions=sampled, expert_actions=actions)
        said = [str(w.message) for w in caught if "outside the action space's bounds" in str(w.message)]
        assert len(said) == 1 and "Box(-2.0, 2.0, (1,), float32)" in said[0] and message in said[0]
        seen = np.abs(wrapper.reward_model.expert_demos.acts).max()
        assert seen == (2.0 if actions == "executed" else np.abs(scaled.acts).max())
        # the cloned start learns the same actions
        np.testing.assert_array_equal(wrapper.clone_demos.acts, wrapper.reward_model.expert_demos.acts)


def test_sampled_actions_are_the_recipes_on_mujoco_and_the_reward_models_on_resuming(tmp_path):
    from sb3_sail import load_demos

    hopper = load_demos("shipped:Hopper-v4").take(1)
    venv = VecSAILWrapper(make_vec_env("Hopper-v4", n_envs=1), hopper, red_kwargs=FAST_RED, seed=0)
    assert venv.sampled_from_rollouts and venv.action_space == gym.make("Hopper-v4").action_space
    assert not VecSAILWrapper(make_vec_env("Hopper-v4", n_envs=1), hopper, "gail").sampled_from_rollouts
    venv.reward_model.save(tmp_path / "reward.pt")
    resumed = VecSAILWrapper(make_vec_env("Hopper-v4", n_envs=1), reward_model=SAILReward.load(tmp_path / "reward.pt"))
    assert resumed.sampled_from_rollouts
    with pytest.raises(ValueError, match="made for"):
        VecSAILWrapper(make_vec_env("Hopper-v4", n_envs=1), reward_model=resumed.reward_model, sampled_actions=False)
    with pytest.raises(ValueError, match="needs Box actions"):
        VecSAILWrapper(make_vec_env("CartPole-v1", n_envs=1), reward_model=None, expert_demos=hopper, sampled_actions=True)


def test_demonstrations_of_another_task_warn_through_the_wrapper(pendulum_demos):
    import dataclasses

    from stable_baselines3.common.env_util import make_vec_env

    other = dataclasses.replace(pendulum_demos, metadata={**pendulum_demos.metadata, "env_id": "HalfCheetah-v4"})
    with pytest.warns(UserWarning, match="recorded on HalfCheetah-v4, but are used on Pendulum-v1"):
        VecSAILWrapper(make_vec_env("Pendulum-v1", n_envs=1, seed=0), other, "gail", seed=0)
