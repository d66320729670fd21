import numpy as np
import pytest

from sb3_sail.experiments.aggregate import METRICS, interval_estimates, normalised_score, plot_intervals, score_matrices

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
    matrices = score_matrices(FIXTURE)["all tasks"]
    assert matrices["sail-b"].tasks == ("A-v4", "LunarLander-no-terminal") and matrices["sail-b"].seeds == (0, 1, 2)
    np.testing.assert_allclose(matrices["gail"].scores[:, 1], [0.25, 0.525, 0.675])
    per_task = score_matrices(FIXTURE, per_task=True)
    assert set(per_task) == {"A-v4", "LunarLander-no-terminal"} and per_task["A-v4"]["gail"].scores.shape == (3, 1)


def test_a_seed_missing_on_one_task_leaves_that_seed_out_and_says_so():
    rows = [*FIXTURE, _row("A-v4", "sail-b", 3, 99.0)]
    matrix = score_matrices(rows)["all tasks"]["sail-b"]
    assert matrix.seeds == (0, 1, 2) and matrix.left_out == ("A-v4 seed 3",)
    mixed = score_matrices([*FIXTURE, _row("A-v4", "sail-b", 0, 50.0, algo="sac")])["all tasks"]
    assert "sail-b (sac)" in mixed and "sail-b (trpo)" in mixed  # two algorithms are not pooled


def test_intervals_equal_rliables_on_the_same_scores():
    matrices = score_matrices(FIXTURE)["all tasks"]
    ours = interval_estimates(matrices, reps=2000, seed=3)
    scores = {m: matrices[m].scores for m in matrices}

    def aggregates(x):
        return np.array([metrics.aggregate_median(x), metrics.aggregate_iqm(x), metrics.aggregate_mean(x),
                         metrics.aggregate_optimality_gap(x)])  # fmt: skip

    np.random.seed(3)  # rliable's bootstrap draws from numpy's global generator
    points, intervals = library.get_interval_estimates(scores, aggregates, reps=2000)
    for method in matrices:
        for i, name in enumerate(METRICS):
            assert ours[method][name].point == pytest.approx(points[method][i])
            assert (ours[method][name].low, ours[method][name].high) == pytest.approx(tuple(intervals[method][:, i]))
    assert ours["sail-b"]["IQM"].low < ours["sail-b"]["IQM"].point < ours["sail-b"]["IQM"].high
    # the same report made twice prints the same intervals, and the caller's generator is left alone
    np.random.seed(7)
    expected_draw = np.random.rand()
    np.random.seed(7)
    assert interval_estimates(matrices, reps=2000, seed=3) == ours
    assert np.random.rand() == expected_draw
    with pytest.raises(ValueError, match="unknown metrics"):
        interval_estimates(matrices, names=("IQR",))


def test_the_aggregate_figure_is_written(tmp_path):
    estimates = interval_estimates(score_matrices(FIXTURE)["all tasks"], reps=200)
    path = plot_intervals(estimates, tmp_path / "aggregate.png", order=["gail", "sail-b"])
    assert path.stat().st_size > 5000
