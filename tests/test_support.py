import gymnasium as gym
import numpy as np
import pytest
import torch as th
from conftest import FAST_RED

from sb3_sail import SupportEstimator, lunar_lander_id
from sb3_sail.demos.rollouts import collect_demos
from sb3_sail.rewards.preprocessing import pair_features


def auc(positive: np.ndarray, negative: np.ndarray) -> float:
    """Probability that a positive scores above a negative (ties count half)."""
    diff = positive[:, None] - negative[None, :]
    return float((diff > 0).mean() + 0.5 * (diff == 0).mean())


def features(env, demos):
    o, a = pair_features(env.observation_space, env.action_space, demos.obs, demos.acts)
    return th.from_numpy(np.concatenate([o, a], 1))


def test_expert_scores_high_and_random_policy_low_on_lunar_lander(lunar_demos):
    env = gym.make(lunar_lander_id())
    train, held_out = lunar_demos.take(6), lunar_demos.select([6, 7])
    th.manual_seed(0)
    red = SupportEstimator(8 + 4, **FAST_RED).fit(features(env, train), seed=0, lengths=train.lengths)
    random_demos = collect_demos(env, lambda obs: env.action_space.sample(), n_episodes=6, seed=1)
    with th.no_grad():
        r_train = red(features(env, train)).numpy()
        r_expert = red(features(env, held_out)).numpy()
        r_random = red(features(env, random_demos)).numpy()
    assert np.median(r_train) > 0.85  # the pairs it was fitted on are "close to 1"
    assert np.median(r_expert) > 0.5  # and so are most expert pairs of unseen episodes
    assert auc(r_train, r_random) > 0.95
    assert auc(r_expert, r_random) > 0.85
    # the calibration pays 75% of unseen expert pairs at least 0.8, so off-support pairs are
    # ranked below, not zeroed (with the full networks: unseen expert 0.97, random policy 0.64)
    assert r_random.mean() < 0.9 * r_expert.mean()


def test_explicit_sigma_is_kept_and_auto_is_positive(random_box_demos, pendulum_env):
    x = features(pendulum_env, random_box_demos)
    fixed = SupportEstimator(4, sigma=2500.0, **FAST_RED).fit(x, seed=0)
    assert float(fixed.sigma) == 2500.0
    auto = SupportEstimator(4, **FAST_RED).fit(x, seed=0)
    assert float(auto.sigma) > 0


def test_predictor_is_frozen_after_fit(random_box_demos, pendulum_env):
    red = SupportEstimator(4, **FAST_RED).fit(features(pendulum_env, random_box_demos), seed=0)
    assert not any(p.requires_grad for p in red.parameters())


def test_fit_is_reproducible(random_box_demos, pendulum_env):
    x = features(pendulum_env, random_box_demos)
    outs = []
    for _ in range(2):
        th.manual_seed(1)
        outs.append(SupportEstimator(4, **FAST_RED).fit(x, seed=0)(x))
    th.testing.assert_close(outs[0], outs[1])


def test_finite_for_extreme_inputs(random_box_demos, pendulum_env):
    red = SupportEstimator(4, **FAST_RED).fit(features(pendulum_env, random_box_demos), seed=0)
    extreme = th.tensor([[3e38, -3e38, 3e38, 1e30], [0.0, 0.0, 0.0, 0.0]])
    out = red(extreme)
    assert th.isfinite(out).all() and (out >= 0).all() and (out <= 1).all()


def test_bad_sigma():
    with pytest.raises(ValueError, match="sigma must be a positive number"):
        SupportEstimator(4, sigma=-1.0)


@pytest.mark.parametrize("setting", [{"epochs": 0}, {"batch_size": 0}, {"learning_rate": 0.0}, {"calibration_folds": 0}])
def test_settings_that_would_leave_the_predictor_untrained_are_refused(setting):
    with pytest.raises(ValueError, match=next(iter(setting))):
        SupportEstimator(4, **setting)


def test_calibration_folds_hold_out_each_trajectory_once(random_box_demos):
    red = SupportEstimator(4, calibration_folds=3, **FAST_RED)
    masks = red._calibration_masks(len(random_box_demos), np.random.default_rng(0), random_box_demos.lengths)
    assert len(masks) == 3
    np.testing.assert_array_equal(np.sum(masks, axis=0), np.ones(len(random_box_demos)))
    group = np.repeat(np.arange(random_box_demos.n_trajectories), random_box_demos.lengths)
    for mask in masks:  # whole trajectories, never part of one
        assert all(mask[group == g].all() or not mask[group == g].any() for g in np.unique(group))


def hopper_inputs(demos):
    from gymnasium import spaces

    obs_space, act_space = spaces.Box(-np.inf, np.inf, (11,), np.float64), spaces.Box(-1.0, 1.0, (3,), np.float32)
    o, a = pair_features(obs_space, act_space, demos.obs, demos.acts)
    return th.from_numpy(np.concatenate([o, a], 1))


def test_default_sigma_is_stable_across_seeds_on_the_same_demonstrations():
    # the shipped Hopper demonstrations as the paper uses them: 4 trajectories, every 20th pair
    from sb3_sail import load_demos

    demos = load_demos("shipped:Hopper-v4").take(4).subsample(every=20, seed=0)
    x = hopper_inputs(demos)
    sigmas = []
    for seed in range(4):
        th.manual_seed(seed)
        sigmas.append(float(SupportEstimator(14).fit(x, seed=seed, lengths=demos.lengths).sigma))
    # measured: 193-275 over seeds 0-5 (1.4x); one 20% split and the median gave 157-830 (5.3x)
    assert max(sigmas) / min(sigmas) < 2.0, sigmas


def test_default_support_pays_unseen_expert_pairs_and_not_random_ones():
    pytest.importorskip("mujoco")
    from sb3_sail import load_demos

    env = gym.make("Hopper-v4")
    full = load_demos("shipped:Hopper-v4")
    demos = full.take(4).subsample(every=20, seed=0)
    th.manual_seed(0)
    red = SupportEstimator(14).fit(hopper_inputs(demos), seed=0, lengths=demos.lengths)
    env.action_space.seed(1)
    random_demos = collect_demos(env, lambda obs: env.action_space.sample(), n_episodes=10, seed=1)
    with th.no_grad():
        unseen = red(hopper_inputs(full.select([4, 5]))).numpy()
        random = red(hopper_inputs(random_demos)).numpy()
    # measured: 0.96 on unseen expert trajectories, 0.14 on a random policy's pairs
    assert unseen.mean() > 0.9
    assert random.mean() < 0.4
    assert auc(unseen, random) > 0.9


def test_noisy_action_bound_keeps_a_sharp_support_paying_near_expert_actions():
    # seed 7's subsample of the shipped Hopper demonstrations: held-out trajectories so alike
    # that the calibration alone gives sigma 1683 (seeds 0-4: 172-442) and unseen expert pairs 0.57
    from sb3_sail import load_demos

    demos = load_demos("shipped:Hopper-v4").take(4).subsample(every=20, seed=7)
    x = hopper_inputs(demos)
    fits = {}
    for bound in (0.5, None):
        th.manual_seed(7)
        fits[bound] = SupportEstimator(14, noisy_action_reward=bound).fit(x, seed=7, lengths=demos.lengths, action_inputs=3)
    bounded, unbounded = fits[0.5], fits[None]
    assert unbounded.calibration == {"held_out_sigma": pytest.approx(float(unbounded.sigma))}
    assert float(unbounded.sigma) > 1000
    assert float(bounded.sigma) == pytest.approx(bounded.calibration["noisy_action_bound"])
    assert float(bounded.sigma) < 0.5 * float(unbounded.sigma)
    # the bound does not touch the fit: same predictor, only sigma differs
    for p, q in zip(bounded.predictor.parameters(), unbounded.predictor.parameters(), strict=True):
        assert th.equal(p, q)
    # the promise, on fresh noise: actions one expert std off still earn about half
    rng = np.random.default_rng(123)
    noisy = x.repeat(10, 1)
    noisy[:, -3:] += th.as_tensor(rng.normal(size=(len(noisy), 3)), dtype=th.float32) * x[:, -3:].std(0)
    with th.no_grad():
        assert 0.4 < float(bounded(noisy).median()) < 0.6
        assert float(unbounded(noisy).median()) < 0.2


def test_noisy_action_bound_leaves_an_ordinary_calibration_alone():
    from sb3_sail import load_demos

    demos = load_demos("shipped:Hopper-v4").take(4).subsample(every=20, seed=0)
    th.manual_seed(0)
    red = SupportEstimator(14).fit(hopper_inputs(demos), seed=0, lengths=demos.lengths, action_inputs=3)
    assert red.calibration["noisy_action_bound"] > 2 * red.calibration["held_out_sigma"]
    assert float(red.sigma) == pytest.approx(red.calibration["held_out_sigma"])


@pytest.mark.parametrize("value", [0.0, 1.0, -0.5, 2])
def test_bad_noisy_action_reward(value):
    with pytest.raises(ValueError, match="noisy_action_reward"):
        SupportEstimator(4, noisy_action_reward=value)
