import gymnasium as gym
import numpy as np
import pytest
import torch as th
from conftest import FAST_RED

from sb3_sail import METHODS, SAILReward
from sb3_sail.rewards.methods import get_method
from sb3_sail.rewards.model import combine


@pytest.fixture(params=METHODS)
def method(request):
    return request.param


def make(method, demos, env, seed=0):
    red_kwargs = FAST_RED if get_method(method).uses_support else None
    return SAILReward(env.observation_space, env.action_space, demos, method=method, red_kwargs=red_kwargs, seed=seed)


def test_each_method_equals_its_formula():
    rng = np.random.default_rng(0)
    logits = th.as_tensor(rng.normal(0, 3, size=1000))
    r_red = th.as_tensor(rng.uniform(size=1000))
    d_agent = 1.0 / (1.0 + np.exp(logits.numpy()))  # the paper's D: probability of the agent
    expected = {
        "gail": -np.log(d_agent),
        "gail-b": 1.0 - d_agent,
        "red": r_red.numpy(),
        "sail": r_red.numpy() * -np.log(d_agent),
        "sail-b": r_red.numpy() * (1.0 - d_agent),
        "gail-s": 1.0 - 2.0 * d_agent,
        "sail-s": r_red.numpy() * (1.0 - d_agent) - d_agent,
    }
    for name in METHODS:
        np.testing.assert_allclose(combine(name, logits, r_red).numpy(), expected[name], rtol=1e-6, atol=1e-9)


def test_bounded_methods_stay_in_their_intervals_and_all_are_finite():
    logits = th.tensor([-1e4, -100.0, -1.0, 0.0, 1.0, 100.0, 1e4, -3e38, 3e38])
    r_red = th.linspace(0, 1, len(logits))
    for name in METHODS:
        out = combine(name, logits, r_red)
        assert th.isfinite(out).all(), name
        signed = name in ("gail-s", "sail-s")
        assert (out >= (-1 if signed else 0)).all(), name
        if get_method(name).adversarial != "-log D":  # every term but GAIL's is bounded
            assert (out <= 1).all(), name


def test_signed_methods_charge_agent_like_pairs_and_pay_expert_like_ones():
    # what makes them differ from the paper's: a pair the discriminator attributes to the agent costs
    logits = th.tensor([-4.0, 0.0, 4.0])
    gail_s = combine("gail-s", logits, None)
    assert gail_s[0] < -0.9 and gail_s[1] == 0 and gail_s[2] > 0.9 and th.allclose(gail_s[0], -gail_s[2])
    # on the expert's support SAIL-s is GAIL-s; off it, it pays nothing and still charges what looks like the agent
    assert th.allclose(combine("sail-s", logits, th.ones(3)), gail_s)
    off = combine("sail-s", logits, th.zeros(3))
    assert off[0] < -0.9 and off[2] > -0.1 and (off <= 0).all()
    assert (combine("sail-s", logits, th.full((3,), 0.5)) < gail_s).all()


def test_unknown_method():
    with pytest.raises(ValueError, match="expected one of red, gail, gail-b, sail, sail-b, gail-s, sail-s"):
        combine("bc", None, None)


def test_model_reward_matches_its_components(method, random_box_demos, pendulum_env):
    model = make(method, random_box_demos, pendulum_env)
    rng = np.random.default_rng(1)
    obs, acts = rng.normal(size=(50, 3)), rng.uniform(-2, 2, size=(50, 1))
    model.train_discriminator(obs, acts)
    parts = model.components(obs, acts)
    expected = combine(
        method,
        th.as_tensor(parts.get("logits")) if "logits" in parts else None,
        th.as_tensor(parts.get("r_red")) if "r_red" in parts else None,
    )
    np.testing.assert_allclose(parts["reward"], expected.numpy(), rtol=1e-6)
    assert parts["reward"].shape == (50,) and parts["reward"].dtype == np.float32


def test_finite_for_extreme_inputs(method, random_box_demos, pendulum_env):
    model = make(method, random_box_demos, pendulum_env)
    obs = np.array([[3e38, -3e38, 1e30], [0, 0, 0], [-1e20, 5, 1e-30]], dtype=np.float32)
    acts = np.array([[1e30], [-3e38], [0]], dtype=np.float32)
    out = model(obs, acts)
    assert np.isfinite(out).all()


def test_save_load_round_trip_gives_identical_rewards_and_training(method, random_box_demos, pendulum_env, tmp_path):
    model = make(method, random_box_demos, pendulum_env)
    rng = np.random.default_rng(2)
    obs, acts = rng.normal(size=(64, 3)), rng.uniform(-2, 2, size=(64, 1))
    model.train_discriminator(obs, acts, batch_size=16)
    model.save(tmp_path / "reward.pt")
    loaded = SAILReward.load(tmp_path / "reward.pt")
    np.testing.assert_array_equal(loaded(obs, acts), model(obs, acts))
    assert loaded.sigma == model.sigma and loaded.method == method
    # Resuming continues exactly where the saved model was (optimizer and RNG state included).
    model.train_discriminator(obs, acts, batch_size=16)
    loaded.train_discriminator(obs, acts, batch_size=16)
    np.testing.assert_array_equal(loaded(obs, acts), model(obs, acts))


def test_load_refuses_other_files(tmp_path):
    th.save({"weights": th.zeros(2)}, tmp_path / "other.pt")
    with pytest.raises(ValueError, match="not an sb3-sail reward model"):
        SAILReward.load(tmp_path / "other.pt")


def test_seed_makes_models_identical(random_box_demos, pendulum_env):
    a, b = make("sail-b", random_box_demos, pendulum_env, seed=3), make("sail-b", random_box_demos, pendulum_env, seed=3)
    obs, acts = random_box_demos.obs, random_box_demos.acts
    np.testing.assert_array_equal(a(obs, acts), b(obs, acts))


def test_discrete_actions_and_validation(cartpole_demos):
    env = gym.make("CartPole-v1")
    model = SAILReward(env.observation_space, env.action_space, cartpole_demos.take(2), red_kwargs=FAST_RED, seed=0)
    assert model(cartpole_demos.obs[:5], cartpole_demos.acts[:5]).shape == (5,)
    with pytest.raises(ValueError, match="observation space has shape"):
        SAILReward(gym.make("Pendulum-v1").observation_space, env.action_space, cartpole_demos)


def test_gail_has_no_support_estimator(random_box_demos, pendulum_env):
    model = make("gail", random_box_demos, pendulum_env)
    assert model.red is None and model.sigma is None and model.uses_discriminator
    red = make("red", random_box_demos, pendulum_env)
    assert red.disc is None and red.train_discriminator(random_box_demos.obs, random_box_demos.acts) == {}


def test_non_finite_agent_pairs_are_kept_out_of_the_update(random_box_demos, pendulum_env):
    model = make("sail-b", random_box_demos, pendulum_env)
    rng = np.random.default_rng(0)
    obs, acts = rng.normal(size=(64, 3)), rng.uniform(-2, 2, size=(64, 1))
    obs[3, 0], obs[7, 1], obs[9, 2] = np.inf, np.nan, 1e39  # 1e39: finite in float64, inf in float32
    stats = model.train_discriminator(obs, acts)
    assert stats["disc_nonfinite_pairs"] == 2.0  # the inf and the NaN; 1e39 is clipped to float32's range
    assert stats["disc_outlier_pairs"] == 1.0  # ... and then too large to trust
    assert th.isfinite(model.disc.obs_norm.mean).all() and th.isfinite(model.disc.obs_norm.var).all()
    clean = rng.normal(size=(16, 3))
    assert np.isfinite(model(clean, rng.uniform(-2, 2, size=(16, 1)))).all()
    assert np.isfinite(model(np.full((1, 3), 1e39), np.zeros((1, 1)))).all()  # finite input, finite reward
    assert model.train_discriminator(np.full((2, 3), np.nan), acts[:2]) == {
        "disc_nonfinite_pairs": 2.0,
        "disc_outlier_pairs": 0.0,
    }


def test_one_huge_finite_observation_does_not_ruin_the_normaliser(random_box_demos, pendulum_env):
    """A physics blow-up (1e30, finite) once must not flatten the reward for good."""
    model = make("gail-b", random_box_demos, pendulum_env)
    rng = np.random.default_rng(0)
    obs, acts = rng.normal(size=(64, 3)), rng.uniform(-2, 2, size=(64, 1))
    obs[5] = 1e30
    assert model.train_discriminator(obs, acts)["disc_outlier_pairs"] == 1.0
    assert float(model.disc.obs_norm.var.sqrt().max()) < 100.0  # 2e27 when the pair got in
    assert model.n_disc_updates == 1
    huge_only = model.train_discriminator(np.full((2, 3), 1e30), acts[:2])
    assert huge_only == {"disc_nonfinite_pairs": 0.0, "disc_outlier_pairs": 2.0} and model.n_disc_updates == 1


def test_a_corrupt_reward_file_is_refused(random_box_demos, pendulum_env, tmp_path):
    model = make("sail-b", random_box_demos, pendulum_env)
    path = tmp_path / "reward.pt"
    model.save(path)
    payload = th.load(path, weights_only=True)
    payload["disc"]["net.0.weight"][0, 0] += 1e-3  # one changed weight, as a flipped bit would
    th.save(payload, path)
    with pytest.raises(ValueError, match="does not match its checksum"):
        SAILReward.load(path)
    path.write_bytes(b"")
    with pytest.raises(ValueError, match=r"reward\.pt: cannot read the reward model"):
        SAILReward.load(path)


def test_support_of_states_alone_ignores_the_action(random_box_demos, pendulum_env, tmp_path):
    space = pendulum_env.observation_space, pendulum_env.action_space
    model = SAILReward(*space, random_box_demos, method="sail-b", red_kwargs=FAST_RED, seed=0, support_inputs="state")
    rng = np.random.default_rng(0)
    obs = rng.normal(size=(20, 3))
    low, high = model.components(obs, np.full((20, 1), -2.0))["r_red"], model.components(obs, np.full((20, 1), 2.0))["r_red"]
    np.testing.assert_allclose(low, high)
    np.testing.assert_allclose(model(obs, np.zeros((20, 1))), model.components(obs, np.zeros((20, 1)))["reward"], rtol=2e-4)
    model.save(tmp_path / "r.pt")
    assert SAILReward.load(tmp_path / "r.pt").support_inputs == "state"
    paper = SAILReward(*space, random_box_demos, method="sail-b", red_kwargs=FAST_RED, seed=0)
    assert not np.allclose(
        paper.components(obs, np.full((20, 1), -2.0))["r_red"], paper.components(obs, np.full((20, 1), 2.0))["r_red"]
    )
    with pytest.raises(ValueError, match="Unknown support_inputs"):
        SAILReward(*space, random_box_demos, method="sail-b", support_inputs="action")


def test_sigma_is_bounded_by_noisy_actions_only_for_continuous_action_supports(random_box_demos, pendulum_env, cartpole_demos):
    space = pendulum_env.observation_space, pendulum_env.action_space
    paper = SAILReward(*space, random_box_demos, method="sail-b", red_kwargs=FAST_RED, seed=0)
    assert set(paper.red.calibration) == {"held_out_sigma", "noisy_action_bound"}
    assert paper.sigma == pytest.approx(min(paper.red.calibration.values()))
    states = SAILReward(*space, random_box_demos, method="sail-b", red_kwargs=FAST_RED, seed=0, support_inputs="state")
    cartpole = gym.make("CartPole-v1")
    cartpole_spaces = cartpole.observation_space, cartpole.action_space
    one_hot = SAILReward(*cartpole_spaces, cartpole_demos.take(3), red_kwargs=FAST_RED, seed=0)
    for model in (states, one_hot):  # no continuous action to move
        assert set(model.red.calibration) == {"held_out_sigma"}
        assert model.sigma == pytest.approx(model.red.calibration["held_out_sigma"])
    off = SAILReward(*space, random_box_demos, method="sail-b", red_kwargs={**FAST_RED, "noisy_action_reward": None}, seed=0)
    assert off.sigma == pytest.approx(paper.red.calibration["held_out_sigma"])


@pytest.mark.parametrize("n", [5, 64, 300])
def test_call_gives_the_components_reward_for_a_few_pairs_and_for_a_replay_batch(n, random_box_demos, pendulum_env):
    model = make("sail-b", random_box_demos, pendulum_env)
    rng = np.random.default_rng(2)
    obs, acts = rng.normal(size=(n, 3)), rng.uniform(-2, 2, size=(n, 1))
    model.train_discriminator(obs, acts)
    reward = model(obs, acts)
    assert reward.shape == (n,) and reward.dtype == np.float32
    np.testing.assert_allclose(reward, model.components(obs, acts)["reward"], rtol=2e-4, atol=1e-6)


def test_the_checksum_covers_every_field_not_only_the_tensors(random_box_demos, pendulum_env, tmp_path):
    from sb3_sail.rewards.model import _checksum

    model = make("sail-b", random_box_demos, pendulum_env)
    path = tmp_path / "reward.pt"
    model.save(path)
    payload = th.load(path, weights_only=True)
    payload["method"] = "sail-s"  # one edited setting: the rewards on expert pairs would change silently
    th.save(payload, path)
    with pytest.raises(ValueError, match="does not match its checksum"):
        SAILReward.load(path)
    # a file of an earlier version, its checksum over the tensors only, still loads
    payload["method"] = "sail-b"
    del payload["checksum_all"]
    payload["checksum"] = _checksum(payload, every_field=False)
    th.save(payload, path)
    assert SAILReward.load(path).method == "sail-b"


def test_a_saved_reward_knows_its_task_and_the_experts_return(random_box_demos, pendulum_env, tmp_path):
    import dataclasses
    import warnings

    from sb3_sail import SAILWrapper

    demos = dataclasses.replace(random_box_demos, returns=np.full(random_box_demos.n_trajectories, -150.0))
    demos.metadata.update(env_id="Pendulum-v1", expert_return_mean=-140.0, expert_return_std=5.0)
    model = make("sail-b", demos, pendulum_env)
    model.save(tmp_path / "reward.pt")
    loaded = SAILReward.load(tmp_path / "reward.pt")
    assert loaded.expert_demos.expert_return == -140.0 and loaded.expert_demos.metadata["env_id"] == "Pendulum-v1"
    np.testing.assert_array_equal(loaded.expert_demos.returns, demos.returns)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        SAILWrapper(gym.make("Pendulum-v1"), reward_model=loaded)  # its own task: nothing to say
    loaded.expert_demos.metadata["env_id"] = "HalfCheetah-v4"  # as a reward made for another task of the same shapes
    with pytest.warns(UserWarning, match="were recorded on HalfCheetah-v4, but are used on Pendulum-v1"):
        SAILWrapper(gym.make("Pendulum-v1"), reward_model=loaded)


@pytest.mark.parametrize(
    "settings, message",
    [
        (dict(method="gail", red_kwargs={"sigma": 1.0}), "gail has no support estimator"),
        (dict(method="red", disc_kwargs={"ent_coef": 0.0}), "red has no discriminator"),
        (dict(disc_kwargs={"lr": 0.1}), "Discriminator takes no argument 'lr'"),
        (dict(red_kwargs={"sigmaa": 1.0}), "SupportEstimator takes no argument 'sigmaa'"),
        (dict(support_inputs="action"), "Unknown support_inputs"),
        (dict(absorbing_state="end"), "Unknown absorbing_state"),
        (dict(method="sail-x"), "sail-x"),
    ],
)
def test_settings_are_checked_before_anything_is_built(settings, message, random_box_demos, pendulum_env):
    """What sb3-sail train refuses before a run starts is what the reward model itself would refuse."""
    with pytest.raises(ValueError, match=message):
        SAILReward.check_settings(**settings)
    with pytest.raises(ValueError, match=message):
        SAILReward(pendulum_env.observation_space, pendulum_env.action_space, random_box_demos, **settings)
    SAILReward.check_settings("sail-b", disc_kwargs={"learning_rate": 1e-4}, red_kwargs={"sigma": 1.0})
