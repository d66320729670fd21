"""compare: the difference of two methods' scores and P(first > second), with intervals that cover what they claim."""

import math

import numpy as np
import pytest

from sb3_sail.experiments.compare import compare, method_pairs, probability_of_improvement


def test_the_difference_interval_covers_a_known_difference_about_95_percent_of_the_time():
    rng = np.random.default_rng(0)
    covered, resolved, experiments = 0, 0, 300
    for i in range(experiments):
        first = [rng.normal(0.90, 0.05, 8) for _ in range(3)]  # a true difference of 0.05 on each of 3 tasks
        second = [rng.normal(0.85, 0.05, 8) for _ in range(3)]
        result = compare(first, second, reps=1000, seed=i)
        covered += result.difference.low <= 0.05 <= result.difference.high
        resolved += result.verdict == "ahead"
    assert 0.90 <= covered / experiments <= 0.99
    assert resolved / experiments > 0.9  # 8 seeds on 3 tasks tell 0.05 apart at this spread


def test_identical_methods_give_an_interval_around_0_and_no_verdict():
    rng = np.random.default_rng(1)
    inside, even, experiments = 0, 0, 200
    for i in range(experiments):
        first, second = rng.normal(0.9, 0.05, (2, 3, 5))
        result = compare(list(first), list(second), reps=1000, seed=i)
        inside += not result.resolved
        even += result.improvement.low <= 0.5 <= result.improvement.high  # P(first > second): a half
    assert inside / experiments >= 0.9 and even / experiments >= 0.9
    same = compare(np.full(5, 0.9), np.full(5, 0.9), reps=200)
    assert (same.difference.low, same.difference.high) == (0.0, 0.0) and same.improvement.point == 0.5
    assert same.verdict == "no difference resolved"


def test_probability_of_improvement_is_rliables():
    rliable = pytest.importorskip("rliable.metrics")
    rng = np.random.default_rng(2)
    x, y = rng.normal(0.9, 0.1, (6, 4)), rng.normal(0.85, 0.1, (6, 4))  # runs x tasks
    ours = np.mean([probability_of_improvement(x[:, t], y[:, t]) for t in range(4)])
    assert ours == pytest.approx(rliable.probability_of_improvement(x, y))
    assert compare(list(x.T), list(y.T), reps=10).improvement.point == pytest.approx(ours)


def test_the_episodes_share_of_the_interval():
    rng = np.random.default_rng(3)
    first, second = rng.normal(0.9, 0.05, 200), rng.normal(0.8, 0.05, 200)
    # runs that differ only by their episodes' noise: their standard error is the whole spread
    all_episodes = compare(first, second, reps=10, errors_first=np.full(200, 0.05), errors_second=np.full(200, 0.05))
    assert all_episodes.episode_share == pytest.approx(1.0, abs=0.15)
    exact = compare(first, second, reps=10, errors_first=np.zeros(200), errors_second=np.zeros(200))
    assert exact.episode_share == 0.0
    assert math.isnan(compare(first, second, reps=10).episode_share)  # not given
    with pytest.raises(ValueError, match="laid out as the scores"):
        compare(first, second, reps=10, errors_first=np.zeros(3), errors_second=np.zeros(200))


def test_seeds_needed_from_the_measured_spread():
    spread = np.array([-1.0, 1.0]) * 0.05 / np.sqrt(2)  # a standard deviation of exactly 0.05
    result = compare(0.9 + spread, 0.85 + spread, reps=10)
    # (1.96 + 0.84)^2 * (0.05^2 + 0.05^2) / 0.05^2 = 15.7
    assert result.spreads == ((pytest.approx(0.05), pytest.approx(0.05)),) and result.seeds_needed(0.05) == 16
    assert result.seeds_needed(0.1) == 4
    with pytest.raises(ValueError, match="delta must be > 0"):
        result.seeds_needed(0)


def test_a_single_run_a_method_resolves_nothing():
    # one seed each: the bootstrap has no spread, so its interval is a point; no verdict from it
    result = compare(np.array([0.95]), np.array([0.90]), reps=100)
    assert (result.difference.low, result.difference.high) == pytest.approx((0.05, 0.05))
    assert not result.resolved and result.verdict == "too few seeds"
    with pytest.raises(ValueError, match="single run"):
        result.seeds_needed()


def test_bad_input_and_the_pairs_compared():
    with pytest.raises(ValueError, match="on 2 and 1 tasks"):
        compare([np.ones(3), np.ones(3)], [np.ones(3)])
    with pytest.raises(ValueError, match="finite"):
        compare(np.array([1.0, np.nan]), np.ones(2))
    order = ("bc", "gail", "sail-b")
    assert method_pairs(["gail", "sail-b", "bc"], "gail", order) == [("sail-b", "gail"), ("bc", "gail")]
    assert method_pairs(["gail", "sail-b", "bc"], None, order) == [("sail-b", "bc"), ("gail", "bc"), ("sail-b", "gail")]
    with pytest.raises(ValueError, match="--baseline 'red' has no runs here"):
        method_pairs(["gail", "sail-b"], "red", order)
