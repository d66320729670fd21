import gymnasium as gym
import numpy as np
import pytest
from conftest import FAST_RED, cartpole_expert
from stable_baselines3 import PPO
from stable_baselines3.common.env_util import make_vec_env

from sb3_sail import (
    AbsorbingStateWrapper,
    Demonstrations,
    SAILReward,
    SAILWrapper,
    VecSAILWrapper,
    pad_absorbing,
)
from sb3_sail.absorbing import TERMINAL_OBS_KEY, is_absorbing, unpad_absorbing


def test_observation_gets_the_indicator():
    env = AbsorbingStateWrapper(gym.make("CartPole-v1"))
    assert env.observation_space.shape == (5,) and env.max_episode_steps == 500
    obs, _ = env.reset(seed=0)
    assert obs.shape == (5,) and obs[-1] == 0 and env.observation_space.contains(obs)


def test_episode_goes_on_in_the_absorbing_state_after_a_termination():
    env = AbsorbingStateWrapper(gym.make("CartPole-v1"))
    env.reset(seed=0)
    steps, rewards, observations = 0, [], []
    while True:
        obs, reward, terminated, truncated, info = env.step(0)  # always left: the pole falls
        steps += 1
        observations.append(obs)
        rewards.append(reward)
        if steps == 1 or TERMINAL_OBS_KEY in info:
            fell_at = steps
        assert not terminated
        if truncated:
            break
    assert steps == 500  # the time limit
    assert 5 < fell_at < 30
    absorbed = np.array(observations[fell_at - 1 :])
    assert (absorbed == np.array([0, 0, 0, 0, 1], dtype=np.float32)).all()
    assert not is_absorbing(np.array(observations[: fell_at - 1])).any()
    assert rewards[fell_at:] == [0.0] * (500 - fell_at)


def test_truncation_without_termination_is_unchanged():
    env = AbsorbingStateWrapper(gym.make("CartPole-v1"))
    obs, _ = env.reset(seed=0)
    for step in range(1, 501):  # noqa: B007 - the last step is checked after the loop
        obs, _, terminated, truncated, _ = env.step(cartpole_expert(obs[:4]))
        assert obs[-1] == 0 and not terminated
        if truncated:
            break
    assert step == 500


def test_refuses_environments_where_it_does_not_apply():
    pytest.importorskip("Box2D")
    from sb3_sail.experiments.lunar_lander import variant_id

    with pytest.raises(ValueError, match="no-terminal variant"):
        AbsorbingStateWrapper(gym.make(variant_id("no-terminal")))
    AbsorbingStateWrapper(gym.make(variant_id("goal-terminal")))  # has a terminal state: fine
    with pytest.raises(ValueError, match="time limit"):
        AbsorbingStateWrapper(gym.make("CartPole-v1", max_episode_steps=None).unwrapped)


def test_padding_of_expert_trajectories():
    obs = np.arange(24, dtype=np.float32).reshape(12, 2)
    demos = Demonstrations.from_arrays(obs, np.ones(12, dtype=np.int64), lengths=[4, 8], terminal=[True, False])
    padded = pad_absorbing(demos, max_episode_steps=10, action_space=gym.spaces.Discrete(2))
    assert padded.lengths.tolist() == [10, 8] and padded.obs.shape == (18, 3)
    np.testing.assert_array_equal(padded.obs[:4], np.c_[obs[:4], np.zeros(4)])
    np.testing.assert_array_equal(padded.obs[4:10], np.tile([0, 0, 1], (6, 1)))
    np.testing.assert_array_equal(padded.obs[10:], np.c_[obs[4:], np.zeros(8)])  # truncated: no padding
    assert padded.metadata["absorbing_padding"] == 10
    with pytest.raises(ValueError, match="longer than the time limit"):
        pad_absorbing(demos, max_episode_steps=5, action_space=gym.spaces.Discrete(2))


def test_reward_ignores_the_action_in_the_absorbing_state_and_round_trips(cartpole_demos, tmp_path):
    env = AbsorbingStateWrapper(gym.make("CartPole-v1"))
    failing = Demonstrations.from_arrays(cartpole_demos.obs[:20], cartpole_demos.acts[:20], lengths=[20], terminal=[True])
    model = SAILReward(
        env.observation_space,
        env.action_space,
        failing,
        "sail-b",
        absorbing=True,
        max_episode_steps=500,
        red_kwargs=FAST_RED,
        seed=0,
    )
    assert len(model.expert_demos) == 500  # 20 pairs + 480 absorbing ones
    absorbing = np.tile(np.array([0, 0, 0, 0, 1], dtype=np.float32), (2, 1))
    r = model(absorbing, np.array([0, 1]))
    assert r[0] == r[1]
    ordinary = np.c_[cartpole_demos.obs[:20], np.zeros(20)].astype(np.float32)
    # sigma is calibrated on the expert's ordinary pairs, not on the 480 identical padding ones
    assert np.median(model.components(ordinary, cartpole_demos.acts[:20])["r_red"]) > 0.5
    logits = model.components(ordinary[[0, 0]], np.array([0, 1]))["logits"]
    assert logits[0] != logits[1]  # elsewhere the action counts
    model.save(tmp_path / "r.pt")
    again = SAILReward.load(tmp_path / "r.pt")
    assert again.absorbing and len(again.expert_demos) == 500
    np.testing.assert_allclose(again(absorbing, np.array([0, 1])), r)
    with pytest.raises(ValueError, match="needs max_episode_steps"):
        SAILReward(env.observation_space, env.action_space, failing, "gail", absorbing=True)


def test_trains_with_an_on_policy_algorithm(cartpole_demos):
    env = SAILWrapper(gym.make("CartPole-v1"), cartpole_demos.take(2), method="gail", absorbing=True, seed=0)
    assert env.observation_space.shape == (5,) and env.reward_model.absorbing
    model = PPO("MlpPolicy", env, n_steps=256, batch_size=64, policy_kwargs={"net_arch": [8]}, seed=0)
    model.learn(512, callback=env.callback(train_freq=1))
    assert env.reward_model.n_disc_updates == 2

    venv = VecSAILWrapper(
        make_vec_env("CartPole-v1", n_envs=2, wrapper_class=AbsorbingStateWrapper),
        cartpole_demos.take(2),
        method="gail",
        absorbing=True,
    )
    assert venv.reward_model.max_episode_steps == 500
    PPO("MlpPolicy", venv, n_steps=64, batch_size=64, policy_kwargs={"net_arch": [8]}).learn(
        128, callback=venv.callback(train_freq=1)
    )
    with pytest.raises(ValueError, match="wrapper_class=AbsorbingStateWrapper"):
        VecSAILWrapper(make_vec_env("CartPole-v1", n_envs=2), cartpole_demos, absorbing=True)


def test_padding_once_adds_one_absorbing_pair_per_terminated_trajectory():
    obs = np.arange(28, dtype=np.float32).reshape(14, 2)
    demos = Demonstrations.from_arrays(obs, np.ones(14, dtype=np.int64), lengths=[4, 8, 2], terminal=[True, False, True])
    padded = pad_absorbing(demos, max_episode_steps=10, action_space=gym.spaces.Discrete(2), once=True)
    assert padded.lengths.tolist() == [5, 8, 3] and padded.metadata["absorbing_padding"] == "once"
    np.testing.assert_array_equal(padded.obs[4], [0, 0, 1])
    assert is_absorbing(padded.obs).sum() == 2
    # a trajectory that reached the time limit was truncated there: nothing to pad
    full = Demonstrations.from_arrays(obs[:10], np.ones(10, dtype=np.int64), lengths=[10], terminal=[True])
    assert pad_absorbing(full, 10, gym.spaces.Discrete(2), once=True).lengths.tolist() == [10]


def test_absorbing_pairs_once_on_both_sides(cartpole_demos, tmp_path):
    env = AbsorbingStateWrapper(gym.make("CartPole-v1"))
    failing = Demonstrations.from_arrays(cartpole_demos.obs[:20], cartpole_demos.acts[:20], lengths=[20], terminal=[True])
    kwargs = {"absorbing": True, "max_episode_steps": 500, "red_kwargs": FAST_RED, "seed": 0}
    model = SAILReward(env.observation_space, env.action_space, failing, "sail-b", absorbing_pairs="once", **kwargs)
    assert len(model.expert_demos) == 21 and not model.records_each_absorbing_pair
    model.save(tmp_path / "r.pt")
    assert SAILReward.load(tmp_path / "r.pt").absorbing_pairs == "once"
    with pytest.raises(ValueError, match="Unknown absorbing_pairs 'twice'"):
        SAILReward(env.observation_space, env.action_space, failing, "sail-b", absorbing_pairs="twice", **kwargs)

    # The agent's side: a wrapper records every ordinary pair and the first absorbing pair of
    # each episode, though the episode runs on to the time limit in the absorbing state.
    wrapped = SAILWrapper(
        gym.make("CartPole-v1", max_episode_steps=30), failing, method="gail", absorbing=True, absorbing_pairs="once", seed=0
    )
    wrapped.start_recording()
    obs, _ = wrapped.reset(seed=0)
    steps, ordinary = 0, 0
    for _ in range(60):  # two episodes of 30 steps; CartPole pushed one way falls well before that
        ordinary += not is_absorbing(obs)
        obs, _, terminated, truncated, _ = wrapped.step(0)
        steps += 1
        if terminated or truncated:
            obs, _ = wrapped.reset()
    recorded, _ = wrapped.pairs.take()
    assert steps == 60 and is_absorbing(recorded).sum() == 2 and len(recorded) == ordinary + 2


def test_indicator_wrapper_adds_the_feature_and_leaves_the_episode_alone():
    from sb3_sail import AbsorbingIndicatorWrapper

    env = AbsorbingIndicatorWrapper(gym.make("CartPole-v1"))
    assert env.observation_space.shape == (5,) and env.observation_space.high[-1] == 1.0
    obs, _ = env.reset(seed=0)
    assert obs[-1] == 0.0 and obs.dtype == np.float32
    terminated = truncated = False
    steps = 0
    while not (terminated or truncated):
        obs, _, terminated, truncated, _ = env.step(0)
        steps += 1
        assert obs[-1] == 0.0
    assert terminated and steps < 50  # CartPole falls: the termination is the environment's own
    with pytest.raises(ValueError, match="flat Box"):
        AbsorbingIndicatorWrapper(gym.make("FrozenLake-v1"))


def test_absorbing_state_last_holds_where_each_episode_ended():
    env = AbsorbingStateWrapper(gym.make("CartPole-v1"), absorbing_state="last")
    held = []
    for push in (0, 1):  # left, then right: the pole falls each way
        obs, _ = env.reset(seed=0)
        while True:
            before = obs
            obs, _, _, truncated, info = env.step(push)
            if TERMINAL_OBS_KEY in info:
                # the observation the terminating action was taken in, with the indicator set
                np.testing.assert_array_equal(obs, np.append(before[:-1], 1.0))
                assert env.observation_space.contains(obs)
                held.append(obs)
            elif held and len(held) == push + 1:
                np.testing.assert_array_equal(obs, held[-1])  # held until the time limit
            if truncated:
                break
    assert len(held) == 2 and not np.array_equal(held[0], held[1])  # two ways of ending, two absorbing states
    with pytest.raises(ValueError, match="Unknown absorbing_state 'first'"):
        AbsorbingStateWrapper(gym.make("CartPole-v1"), absorbing_state="first")


def test_padding_with_absorbing_state_last_repeats_each_trajectorys_last_observation():
    obs = np.arange(24, dtype=np.float32).reshape(12, 2)
    demos = Demonstrations.from_arrays(obs, np.ones(12, dtype=np.int64), lengths=[4, 8], terminal=[True, False])
    padded = pad_absorbing(demos, max_episode_steps=10, action_space=gym.spaces.Discrete(2), absorbing_state="last")
    assert padded.lengths.tolist() == [10, 8] and padded.metadata["absorbing_state"] == "last"
    np.testing.assert_array_equal(padded.obs[4:10], np.tile([6, 7, 1], (6, 1)))  # obs[3], the last before the end
    np.testing.assert_array_equal(padded.obs[10:], np.c_[obs[4:], np.zeros(8)])


def test_absorbing_state_last_is_kept_by_the_reward_and_the_wrappers(cartpole_demos, tmp_path):
    failing = Demonstrations.from_arrays(cartpole_demos.obs[:20], cartpole_demos.acts[:20], lengths=[20], terminal=[True])
    kwargs = {"absorbing": True, "absorbing_state": "last", "red_kwargs": FAST_RED}
    wrapped = SAILWrapper(gym.make("CartPole-v1"), failing, "sail-b", **kwargs)
    model = wrapped.reward_model
    assert model.absorbing_state == "last" and wrapped.env.absorbing_state == "last"
    # the expert's padding is its last observation held, not [0, ..., 0, 1]
    np.testing.assert_array_equal(model.expert_demos.obs[20:], np.tile(np.append(failing.obs[19], 1), (480, 1)))
    model.save(tmp_path / "r.pt")
    loaded = SAILReward.load(tmp_path / "r.pt")
    assert loaded.absorbing_state == "last"
    # a reward model given to a wrapper sets its absorbing state; one that differs from the environment's is refused
    assert SAILWrapper(gym.make("CartPole-v1"), reward_model=loaded, absorbing=True).env.absorbing_state == "last"
    with pytest.raises(ValueError, match="absorbing_state='zeros', the reward model absorbing_state='last'"):
        SAILWrapper(AbsorbingStateWrapper(gym.make("CartPole-v1")), reward_model=loaded, absorbing=True)
    venv = make_vec_env("CartPole-v1", n_envs=2, wrapper_class=AbsorbingStateWrapper)
    with pytest.raises(ValueError, match="give both the same"):
        VecSAILWrapper(venv, reward_model=loaded, absorbing=True)
    last = {"absorbing_state": "last"}
    venv = make_vec_env("CartPole-v1", n_envs=2, wrapper_class=AbsorbingStateWrapper, wrapper_kwargs=last)
    assert VecSAILWrapper(venv, reward_model=loaded, absorbing=True).reward_model is loaded


def test_unpadding_gives_back_what_the_expert_did():
    demos = Demonstrations.from_arrays(
        np.arange(10, dtype=np.float32).reshape(5, 2), np.arange(5.0).reshape(5, 1), [2, 3], terminal=[True, False]
    )
    padded = pad_absorbing(demos, 4, gym.spaces.Box(-10, 10, (1,)))
    assert len(padded) == 7
    back = unpad_absorbing(padded)
    np.testing.assert_array_equal(back.obs, demos.obs)
    np.testing.assert_array_equal(back.acts, demos.acts)
    assert back.lengths.tolist() == [2, 3] and back.terminal.tolist() == [True, False]
