import warnings

import gymnasium as gym
import numpy as np
import pytest

from sb3_sail import Demonstrations, load_demos


@pytest.fixture
def demos() -> Demonstrations:
    obs = np.arange(60 * 4, dtype=np.float32).reshape(60, 4)
    acts = (np.arange(60) % 2).astype(np.int64)
    return Demonstrations.from_arrays(
        obs, acts, [25, 20, 15], terminal=[True, False, True], returns=[1.0, 2.0, 3.0], metadata={"env_id": "CartPole-v1"}
    )


def test_the_expert_return_is_the_recorded_evaluation_else_the_mean_return(demos):
    assert demos.expert_return == 2.0
    evaluated = Demonstrations.from_arrays(demos.obs, demos.acts, [60], returns=[1.0], metadata={"expert_return_mean": 7.5})
    assert evaluated.expert_return == 7.5  # the demonstrator's evaluation over many episodes, not these few
    assert Demonstrations.from_arrays(demos.obs, demos.acts, [60]).expert_return is None


def test_npz_round_trip_keeps_boundaries_and_metadata(demos, tmp_path):
    path = tmp_path / "d.npz"
    demos.save(path)
    loaded = load_demos(path)
    np.testing.assert_array_equal(loaded.obs, demos.obs)
    np.testing.assert_array_equal(loaded.acts, demos.acts)
    np.testing.assert_array_equal(loaded.lengths, [25, 20, 15])
    np.testing.assert_array_equal(loaded.terminal, [True, False, True])
    np.testing.assert_array_equal(loaded.returns, [1.0, 2.0, 3.0])
    assert loaded.metadata == {"env_id": "CartPole-v1"}


def test_npz_with_object_array_is_refused(tmp_path):
    path = tmp_path / "evil.npz"
    np.savez(path, obs=np.array([object()], dtype=object), acts=np.zeros(1))
    with pytest.raises(ValueError, match="plain arrays"):
        load_demos(path)


def test_npz_missing_key(tmp_path):
    path = tmp_path / "d.npz"
    np.savez(path, obs=np.zeros((3, 2)))
    with pytest.raises(ValueError, match="acts"):
        load_demos(path)


def test_take_first_trajectories(demos):
    first = demos.take(2)
    assert first.n_trajectories == 2 and len(first) == 45
    np.testing.assert_array_equal(first.obs, demos.obs[:45])
    np.testing.assert_array_equal(first.terminal, [True, False])
    with pytest.raises(ValueError, match="there are 3"):
        demos.take(4)


def test_subsample_every_k_from_random_offset_per_trajectory(demos):
    sub = demos.subsample(every=4, seed=3)
    assert sub.metadata["subsample_every"] == 4
    for (obs, _), (full_obs, _) in zip(sub.trajectories(), demos.trajectories(), strict=False):
        rows = [int(np.flatnonzero((full_obs == o).all(axis=1))[0]) for o in obs]
        offset = rows[0]
        assert 0 <= offset < 4
        assert rows == list(range(offset, len(full_obs), 4))
    offsets = {tuple(demos.subsample(every=4, seed=s).obs[0]) for s in range(20)}
    assert len(offsets) > 1  # the offset is random, not always 0
    np.testing.assert_array_equal(demos.subsample(4, seed=3).obs, sub.obs)  # and seeded


def test_from_imitation_trajectories():
    types = pytest.importorskip("imitation.data.types")
    trajs = [
        types.TrajectoryWithRew(obs=np.zeros((6, 2)), acts=np.ones((5, 1)), infos=None, terminal=True, rews=np.ones(5)),
        types.TrajectoryWithRew(obs=np.ones((4, 2)), acts=np.zeros((3, 1)), infos=None, terminal=False, rews=np.ones(3)),
    ]
    demos = load_demos(trajs)
    np.testing.assert_array_equal(demos.lengths, [5, 3])
    np.testing.assert_array_equal(demos.terminal, [True, False])
    np.testing.assert_array_equal(demos.returns, [5.0, 3.0])
    assert demos.obs.shape == (8, 2)

    from imitation.data import rollout

    transitions = rollout.flatten_trajectories(trajs)
    flat = load_demos(transitions)
    np.testing.assert_array_equal(flat.lengths, [5, 3])
    np.testing.assert_array_equal(flat.acts, demos.acts)


def test_validate_accepts_matching_spaces(demos):
    env = gym.make("CartPole-v1")
    demos.validate(env.observation_space, env.action_space)


# One test per way demonstrations can be wrong.
def test_empty():
    with pytest.raises(ValueError, match="empty"):
        Demonstrations.from_arrays(np.zeros((0, 4)), np.zeros(0))


def test_lengths_do_not_add_up():
    with pytest.raises(ValueError, match="lengths sum to 5 but there are 6 pairs"):
        Demonstrations.from_arrays(np.zeros((6, 4)), np.zeros(6), [2, 3])


def test_wrong_observation_shape():
    env = gym.make("CartPole-v1")
    bad = Demonstrations.from_arrays(np.zeros((5, 3)), np.zeros(5, dtype=int))
    with pytest.raises(ValueError, match=r"shape \(3,\).*shape \(4,\)"):
        bad.validate(env.observation_space, env.action_space)


def test_wrong_action_shape():
    env = gym.make("Pendulum-v1")
    bad = Demonstrations.from_arrays(np.zeros((5, 3)), np.zeros((5, 2)), metadata={"env_id": "Pendulum-v1"})
    # the message names the demonstrations, the field, both shapes and the space
    with pytest.raises(
        ValueError,
        match=r"^The demonstrations \(Pendulum-v1, 1 trajectory, 5 pairs\): actions have shape \(2,\) per pair, "
        r"but the action space has shape \(1,\) \(Box\(-2.0, 2.0, \(1,\), float32\)\)\.$",
    ):
        bad.validate(env.observation_space, env.action_space)


def test_actions_mostly_outside_the_bounds_warn_and_are_kept(pendulum_env):
    """Demonstrations in other units read as actions always at the bound: say so."""
    rng = np.random.default_rng(0)
    acts = rng.normal(size=(200, 1)) * 50 + 10
    demos = Demonstrations.from_arrays(rng.normal(size=(200, 3)), acts)
    with pytest.warns(UserWarning, match=r"9\d% of the pairs have an action outside the action space's bounds"):
        demos.validate(pendulum_env.observation_space, pendulum_env.action_space)
    np.testing.assert_array_equal(demos.acts, acts)  # clipped where used, never in place
    a_few = Demonstrations.from_arrays(np.zeros((100, 3)), np.r_[np.full((4, 1), 2.5), np.zeros((96, 1))])
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        a_few.validate(pendulum_env.observation_space, pendulum_env.action_space)  # 4%: no warning


def test_clip_actions_gives_what_the_environment_executed(pendulum_env):
    demos = Demonstrations.from_arrays(np.zeros((3, 3)), np.array([[-5.0], [1.0], [2.5]]))
    clipped = demos.clip_actions(pendulum_env.action_space)
    np.testing.assert_array_equal(clipped.acts, [[-2.0], [1.0], [2.0]])
    np.testing.assert_array_equal(demos.acts, [[-5.0], [1.0], [2.5]])  # a copy, not in place
    assert clipped.metadata["actions_clipped"] and clipped.acts.dtype == demos.acts.dtype
    with pytest.raises(TypeError, match="Box"):
        demos.clip_actions(gym.spaces.Discrete(2))


def test_non_numeric_dtype():
    env = gym.make("CartPole-v1")
    bad = Demonstrations.from_arrays(np.full((5, 4), "a"), np.zeros(5, dtype=int))
    with pytest.raises(ValueError, match="real numbers"):
        bad.validate(env.observation_space, env.action_space)


def test_nan_observation_names_its_place():
    env = gym.make("CartPole-v1")
    obs = np.zeros((10, 4))
    obs[7, 2] = np.nan
    bad = Demonstrations.from_arrays(obs, np.zeros(10, dtype=int), [5, 5])
    with pytest.raises(ValueError, match=r"NaN, inf or a value beyond float32.s range at pair 7 \(trajectory 1, step 2\)"):
        bad.validate(env.observation_space, env.action_space)


def test_inf_action():
    env = gym.make("Pendulum-v1")
    acts = np.zeros((5, 1))
    acts[3] = np.inf
    with pytest.raises(ValueError, match=r"actions contain NaN, inf or a value beyond float32.s range at pair 3"):
        Demonstrations.from_arrays(np.zeros((5, 3)), acts).validate(env.observation_space, env.action_space)


def test_discrete_action_out_of_range():
    env = gym.make("CartPole-v1")
    bad = Demonstrations.from_arrays(np.zeros((5, 4)), np.array([0, 1, 2, 0, 1]))
    with pytest.raises(ValueError, match=r"action 2 at pair 2 .* outside the action space's range \[0, 1\]"):
        bad.validate(env.observation_space, env.action_space)


def test_discrete_action_not_integer():
    env = gym.make("CartPole-v1")
    bad = Demonstrations.from_arrays(np.zeros((5, 4)), np.array([0, 1, 0.5, 0, 1]))
    with pytest.raises(ValueError, match="not an integer"):
        bad.validate(env.observation_space, env.action_space)


def test_values_beyond_float32_are_refused(pendulum_env):
    from sb3_sail import Demonstrations

    obs = np.zeros((4, 3))
    obs[2, 1] = 1e300  # finite in float64, inf for the reward networks
    demos = Demonstrations.from_arrays(obs, np.zeros((4, 1)), [4])
    with pytest.raises(ValueError, match="beyond float32's range at pair 2"):
        demos.validate(pendulum_env.observation_space, pendulum_env.action_space)


def test_minari_dataset_round_trip(tmp_path, monkeypatch):
    minari = pytest.importorskip("minari")
    pytest.importorskip("h5py")
    from minari.data_collector.episode_buffer import EpisodeBuffer

    monkeypatch.setenv("MINARI_DATASETS_PATH", str(tmp_path))
    env = gym.make("CartPole-v1", max_episode_steps=30)
    buffers, expected = [], []
    for episode in range(3):
        obs, _ = env.reset(seed=episode)
        steps = {"observations": [obs], "actions": [], "rewards": [], "terminations": [], "truncations": []}
        done = False
        while not done:
            action = 0 if episode == 0 else int(obs[2] > 0)  # the first episode falls, the others reach the limit
            obs, reward, terminated, truncated, _ = env.step(action)
            for key, value in zip(
                ("observations", "actions", "rewards", "terminations", "truncations"),
                (obs, action, reward, terminated, truncated),
                strict=True,
            ):
                steps[key].append(value)
            done = terminated or truncated
        buffers.append(EpisodeBuffer(id=episode, **steps))
        expected.append((len(steps["actions"]), steps["terminations"][-1]))
    dataset = minari.create_dataset_from_buffers("cartpole/sb3-sail-test-v0", buffers, env=env, algorithm_name="scripted")

    for source in (dataset, list(minari.load_dataset("cartpole/sb3-sail-test-v0").iterate_episodes())):
        demos = load_demos(source, env.observation_space, env.action_space)
        assert [(int(n), bool(t)) for n, t in zip(demos.lengths, demos.terminal, strict=True)] == expected
        np.testing.assert_array_equal(demos.obs[: expected[0][0]], np.asarray(buffers[0].observations[:-1]))
        assert demos.returns.tolist() == [float(n) for n, _ in expected]  # CartPole pays 1 per step
    assert any(not t for _, t in expected) and any(t for _, t in expected)  # truncated and terminated both seen


@pytest.mark.parametrize(("bad", "message"), [(np.nan, "NaN or inf: trajectory 1 has nan"), (np.inf, "trajectory 1 has inf")])
def test_returns_that_are_not_finite_are_refused(demos, tmp_path, bad, message):
    with pytest.raises(ValueError, match=message):
        Demonstrations.from_arrays(demos.obs, demos.acts, demos.lengths, returns=[1.0, bad, 3.0])
    path = tmp_path / "d.npz"
    np.savez(path, obs=demos.obs, acts=demos.acts, lengths=demos.lengths, returns=np.array([1.0, bad, 3.0]))
    with pytest.raises(ValueError, match=f"d.npz: returns contain NaN or inf: .*{message[-18:]}"):
        load_demos(path)


def test_returns_that_are_not_numbers_and_metadata_that_is_not_an_object_are_one_line_errors(demos, tmp_path):
    path = tmp_path / "d.npz"
    arrays = dict(obs=demos.obs, acts=demos.acts, lengths=demos.lengths)
    np.savez(path, **arrays, returns=np.array(["1", "2", "3"]))
    with pytest.raises(ValueError, match=r"d\.npz: returns must be real numbers"):
        load_demos(path)
    np.savez(path, **arrays, metadata=np.array("[1, 2]"))
    with pytest.raises(ValueError, match=r"d\.npz: metadata must be a JSON object, got list"):
        load_demos(path)
    np.savez(path, **arrays, metadata=np.array("{not json"))
    with pytest.raises(ValueError, match=r"d\.npz: metadata is not JSON"):
        load_demos(path)
    np.savez(path, **arrays, metadata=np.array('{"expert_return_mean": NaN}'))
    with pytest.raises(ValueError, match=r"metadata\['expert_return_mean'\] must be a finite number, got nan"):
        load_demos(path)
    np.savez(path, **arrays, metadata=np.array('{"expert_return_mean": 12.5}'))  # its std is optional
    assert load_demos(path).expert_return == 12.5


def test_demonstrations_of_another_task_are_named(demos):
    from sb3_sail.demos.demonstrations import check_demos_task

    check_demos_task(demos, "CartPole-v0")  # another version of the same task
    lander = Demonstrations.from_arrays(demos.obs, demos.acts, demos.lengths, metadata={"env_id": "LunarLander-v2"})
    check_demos_task(lander, "LunarLanderNoTerminal-v0")  # a variant of it
    with pytest.warns(UserWarning, match=r"recorded on CartPole-v1, but are used on Acrobot-v1"):
        check_demos_task(demos, "Acrobot-v1")
    with pytest.raises(ValueError, match=r"recorded on CartPole-v1, but are used on Acrobot-v1"):
        check_demos_task(demos, "Acrobot-v1", refuse=True)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        check_demos_task(Demonstrations.from_arrays(demos.obs, demos.acts, demos.lengths), "Acrobot-v1")  # no env_id


def test_out_of_bounds_actions_are_counted_against_the_real_bounds(pendulum_env):
    from sb3_sail import UnclippedActions

    rng = np.random.default_rng(0)
    demos = Demonstrations.from_arrays(rng.normal(size=(50, 3)), rng.uniform(-200, 200, (50, 1)), [50])
    wide = UnclippedActions(pendulum_env).action_space
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        demos.validate(pendulum_env.observation_space, wide)  # float32's range: nothing is outside it
    with pytest.warns(UserWarning, match=r"outside the action space.s bounds \(Box\(-2.0, 2.0.*sees these as recorded"):
        demos.validate(pendulum_env.observation_space, wide, real_bounds=pendulum_env.action_space)
