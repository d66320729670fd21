import numpy as np
import pytest

from sb3_sail.experiments.aggregate import METRICS, interval_estimates, normalised_score, plot_intervals, score_sets

library = pytest.importorskip("rliable.library")
metrics = pytest.importorskip("rliable.metrics")


def _row(task, method, seed, final, variant="default", algo="trpo", expert=100.0, random=0.0):
    return {"task": task, "variant": variant, "method": method, "algo": algo, "seed": seed, "total_steps": 1000,
            "final_mean": final, "final_std": 1.0, "best_mean": final, "best_std": 1.0,
            "expert_mean": expert, "random_mean": random}  # fmt: skip


# two methods on two tasks (one a LunarLander variant), three seeds; task B's random policy is not 0
FIXTURE = [
    *(_row("A-v4", "sail-b", s, f) for s, f in enumerate([90.0, 95.0, 40.0])),
    *(_row("A-v4", "gail", s, f) for s, f in enumerate([70.0, 20.0, 85.0])),
    *(
        _row("LunarLander", "sail-b", s, f, "no-terminal", expert=250.0, random=-150.0)
        for s, f in enumerate([200.0, 10.0, 240.0])
    ),
    *(
        _row("LunarLander", "gail", s, f, "no-terminal", expert=250.0, random=-150.0)
        for s, f in enumerate([-50.0, 60.0, 120.0])
    ),
]


def test_scores_are_normalised_per_run_and_arranged_runs_by_tasks():
    assert normalised_score(FIXTURE[6]) == pytest.approx((200 + 150) / 400)
    assert normalised_score({**FIXTURE[0], "expert_mean": ""}) is None  # demonstrations without returns
    sets = score_sets(FIXTURE)["all tasks"]
    assert sets["sail-b"].tasks == ("A-v4", "LunarLander-no-terminal") and sets["sail-b"].seeds == ((0, 1, 2), (0, 1, 2))
    matrix = sets["gail"].rliable_input()
    assert isinstance(matrix, np.ndarray) and matrix.shape == (3, 2)  # runs x tasks
    np.testing.assert_allclose(matrix[:, 1], [0.25, 0.525, 0.675])
    per_task = score_sets(FIXTURE, per_task=True)
    assert set(per_task) == {"A-v4", "LunarLander-no-terminal"} and per_task["A-v4"]["gail"].rliable_input().shape == (3, 1)
    mixed = score_sets([*FIXTURE, _row("A-v4", "sail-b", 0, 50.0, algo="sac")])["all tasks"]
    assert "sail-b (sac)" in mixed and "sail-b (trpo)" in mixed  # two algorithms are not pooled


def _rliable(scores, aggregates, reps, seed):
    np.random.seed(seed)  # rliable's bootstrap draws from numpy's global generator
    points, intervals = library.get_interval_estimates({"m": scores}, aggregates, reps=reps)
    return points["m"], intervals["m"]


def test_intervals_equal_rliables_on_the_same_scores():
    sets = score_sets(FIXTURE)["all tasks"]
    ours = interval_estimates(sets, reps=2000, seed=3)

    def aggregates(x):
        return np.array([metrics.aggregate_median(x), metrics.aggregate_iqm(x), metrics.aggregate_mean(x),
                         metrics.aggregate_optimality_gap(x)])  # fmt: skip

    for method in sets:
        points, intervals = _rliable(sets[method].rliable_input(), aggregates, 2000, 3)
        for i, name in enumerate(METRICS):
            assert ours[method][name].point == pytest.approx(points[i])
            assert (ours[method][name].low, ours[method][name].high) == pytest.approx(tuple(intervals[:, i]))
    assert ours["sail-b"]["IQM"].low < ours["sail-b"]["IQM"].point < ours["sail-b"]["IQM"].high
    # the same report made twice prints the same intervals, and the caller's generator is left alone
    np.random.seed(7)
    expected_draw = np.random.rand()
    np.random.seed(7)
    assert interval_estimates(sets, reps=2000, seed=3) == ours
    assert np.random.rand() == expected_draw
    with pytest.raises(ValueError, match="unknown metrics"):
        interval_estimates(sets, names=("IQR",))


def test_tasks_with_more_seeds_keep_every_run():
    from scipy.stats import trim_mean

    rows = [*FIXTURE, _row("A-v4", "sail-b", 3, 99.0), _row("A-v4", "sail-b", 4, 10.0)]  # 5 seeds on A, 3 on B
    scores = score_sets(rows)["all tasks"]["sail-b"]
    assert not scores.rectangular and [len(a) for a in scores.rliable_input()] == [5, 3]
    ours = interval_estimates({"sail-b": scores}, reps=1000, seed=0)["sail-b"]
    a, b = np.array([0.9, 0.95, 0.4, 0.99, 0.1]), np.array([350, 160, 390]) / 400
    assert ours["IQM"].point == pytest.approx(trim_mean(np.concatenate([a, b]), 0.25))  # every run pooled
    assert ours["Mean"].point == pytest.approx((a.mean() + b.mean()) / 2)  # tasks weigh the same
    assert ours["Optimality gap"].point == pytest.approx(1 - (a.mean() + b.mean()) / 2)

    def pooled_iqm(*per_task):
        return np.array([trim_mean(np.concatenate(per_task), 0.25)])

    _, intervals = _rliable([a, b], pooled_iqm, 1000, 0)  # rliable's own bootstrap of ragged tasks
    assert (ours["IQM"].low, ours["IQM"].high) == pytest.approx(tuple(intervals[:, 0]))


def test_the_aggregate_figure_is_written(tmp_path):
    estimates = interval_estimates(score_sets(FIXTURE)["all tasks"], reps=200)
    path = plot_intervals(estimates, tmp_path / "aggregate.png", order=["gail", "sail-b"])
    assert path.stat().st_size > 5000
