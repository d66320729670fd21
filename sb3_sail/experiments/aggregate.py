"""
Aggregate statistics of expert-normalised final returns, as ``rliable`` computes them
(Agarwal et al., 2021, "Deep Reinforcement Learning at the Edge of the Statistical Precipice"):
the interquartile mean (IQM), median, mean and optimality gap, with 95% stratified bootstrap
confidence intervals over runs (seeds), strata being the tasks.

Computed from the rows of a report's ``results.csv`` (:data:`~sb3_sail.experiments.study.RESULTS_COLUMNS`):
the score of a run is ``(final_mean - random_mean) / (expert_mean - random_mean)``, a task is a
``(task, variant)`` pair. Where every task of a method has as many runs, rliable gets its runs x
tasks matrix and computes everything itself; where tasks have different numbers of seeds (5 on
Hopper, 3 elsewhere), it gets one array per task (its ``StratifiedIndependentBootstrap``), the
IQM pools every run as rliable's does, and the median, mean and optimality gap are taken over
the tasks' means, so a task with more seeds does not weigh more.
Needs the ``stats`` extra (``pip install "sb3-sail[stats]"``).
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Iterator, Mapping, Sequence
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from sb3_sail.experiments.spec import task_label
from sb3_sail.scores import normalised_score as _score

__all__ = [
    "METRICS",
    "Interval",
    "Scores",
    "episode_error",
    "import_rliable",
    "interval_estimates",
    "normalised_score",
    "plot_intervals",
    "score_sets",
]

#: rliable's aggregate metrics, in the order of its figures
METRICS = ("Median", "IQM", "Mean", "Optimality gap")
#: bootstrap replications (rliable's default is 50,000: a report of 30 task-method pairs would take minutes)
REPS = 10_000


def import_rliable() -> tuple[Any, Any]:
    """:return: rliable's ``library`` and ``metrics`` modules; an ``ImportError`` naming the extra without them"""
    try:
        from rliable import library, metrics
    except ImportError as error:
        raise ImportError(f'IQM and bootstrap intervals need rliable: pip install "sb3-sail[stats]" ({error})') from error
    return library, metrics


def normalised_score(row: Mapping[str, Any]) -> float | None:
    """:return: the expert-normalised final return of a ``results.csv`` row; ``None`` without the expert's return"""
    if row["expert_mean"] in ("", None):
        return None
    return _score(float(row["final_mean"]), float(row["expert_mean"]), float(row["random_mean"]))


@dataclass(frozen=True)
class Scores:
    """One method's normalised final returns: ``per_task[j][i]`` is seed ``seeds[j][i]`` on task ``tasks[j]``."""

    tasks: tuple[str, ...]
    seeds: tuple[tuple[int, ...], ...]
    per_task: tuple[np.ndarray, ...]

    @property
    def rectangular(self) -> bool:
        """Every task has as many runs: rliable's runs x tasks matrix."""
        return len({len(a) for a in self.per_task}) == 1

    def rliable_input(self) -> np.ndarray | list[np.ndarray]:
        """:return: the runs x tasks matrix when :attr:`rectangular`, else one array of runs per task"""
        return np.stack(self.per_task, axis=1) if self.rectangular else list(self.per_task)


def _method_key(row: Mapping[str, Any], several_algos: bool, several_budgets: bool = False) -> str:
    key = f"{row['method']} ({row['algo']})" if several_algos else str(row["method"])
    return f"{key} ({int(row['total_steps']):,} steps)" if several_budgets else key


def episode_error(row: Mapping[str, Any]) -> float | None:
    """
    :return: the standard error of a ``results.csv`` row's score from its final evaluation's
        episodes, ``final_std / sqrt(episodes) / (expert - random)``; ``None`` without a score.
        The episodes are the row's ``final_episodes``, else the runner's default, which studies
        written before that column used.
    """
    score = normalised_score(row)
    if score is None or not np.isfinite(score):
        return None
    from sb3_sail.experiments.spec import RunSettings

    default: Any = RunSettings.final_episodes
    episodes = row.get("final_episodes") or default
    scale = float(row["expert_mean"]) - float(row["random_mean"])
    return float(row["final_std"]) / float(np.sqrt(float(episodes))) / scale


def score_sets(
    rows: Sequence[Mapping[str, Any]],
    per_task: bool = False,
    value: Callable[[Mapping[str, Any]], float | None] | None = None,
) -> dict[str, dict[str, Scores]]:
    """
    :param rows: ``results.csv`` rows (BC's too: its ``algo`` is ``bc``, and the method names it)
    :param per_task: one set per task instead of one over all of a method's tasks
    :return: ``{group: {method: scores}}``; the group is ``"all tasks"`` or, with ``per_task``,
        the task. A method is keyed ``"method (algo)"`` when the rows hold several on-policy or
        off-policy algorithms, and ``"method (N steps)"`` (after the algorithm) when they hold
        runs of several budgets, which are not seeds of one another. Rows without a score (the
        expert's return unknown) are left out.
    :param value: what each run gives instead of its score, laid out as the scores are (the
        same runs): :func:`episode_error`, say
    """
    scored = [(row, score) for row in rows if (score := normalised_score(row)) is not None and np.isfinite(score)]
    if value is not None:
        scored = [(row, float(value(row))) for row, _ in scored]  # type: ignore[arg-type]
    several_algos = len({row["algo"] for row, _ in scored if row["algo"] != "bc"}) > 1
    several_budgets = len({int(row["total_steps"]) for row, _ in scored if row["algo"] != "bc"}) > 1
    by_group: dict[str, dict[str, dict[str, dict[int, float]]]] = {}
    for row, score in scored:
        task = task_label(str(row["task"]), str(row["variant"]))
        group = task if per_task else "all tasks"
        key = _method_key(row, several_algos, several_budgets and row["algo"] != "bc")
        cell = by_group.setdefault(group, {}).setdefault(key, {}).setdefault(task, {})
        cell[int(row["seed"])] = score
    out: dict[str, dict[str, Scores]] = {}
    for group, by_method in by_group.items():
        for method, by_task in by_method.items():
            cells = [sorted(by_task[task].items()) for task in sorted(by_task)]
            out.setdefault(group, {})[method] = Scores(
                tasks=tuple(sorted(by_task)),
                seeds=tuple(tuple(seed for seed, _ in cell) for cell in cells),
                per_task=tuple(np.array([score for _, score in cell]) for cell in cells),
            )
    return out


@dataclass(frozen=True)
class Interval:
    """A point estimate and its 95% confidence interval."""

    point: float
    low: float
    high: float

    def __str__(self) -> str:
        return f"{self.point:.2f} [{self.low:.2f}, {self.high:.2f}]"


@contextmanager
def _numpy_seed(seed: int) -> Iterator[None]:
    """rliable's bootstrap draws from numpy's global generator (its ``random_state`` does not reach it)."""
    state = np.random.get_state()
    np.random.seed(seed)
    try:
        yield
    finally:
        np.random.set_state(state)


def _ragged_metrics() -> dict[str, Callable[..., float]]:
    """The metrics on one array of runs per task (tasks with different numbers of seeds)."""
    from scipy.stats import trim_mean

    def task_means(per_task: tuple[np.ndarray, ...]) -> np.ndarray:
        return np.array([a.mean() for a in per_task])

    return {
        "Median": lambda *per_task: float(np.median(task_means(per_task))),
        "IQM": lambda *per_task: float(trim_mean(np.concatenate(per_task), proportiontocut=0.25)),
        "Mean": lambda *per_task: float(np.mean(task_means(per_task))),
        "Optimality gap": lambda *per_task: 1.0 - float(np.mean([np.minimum(a, 1.0).mean() for a in per_task])),
    }


def interval_estimates(
    sets: Mapping[str, Scores], reps: int = REPS, seed: int = 0, names: Sequence[str] = METRICS
) -> dict[str, dict[str, Interval]]:
    """
    :param sets: ``{method: scores}`` (one group of :func:`score_sets`)
    :param reps: bootstrap replications
    :param seed: seeds the bootstrap, so a report made again prints the same intervals
    :param names: which of :data:`METRICS`
    :return: ``{method: {metric: interval}}``, from ``rliable.library.get_interval_estimates``
        (percentile intervals, runs resampled within each task)
    """
    library, metrics = import_rliable()
    on_matrix = {
        "Median": metrics.aggregate_median,
        "IQM": metrics.aggregate_iqm,
        "Mean": metrics.aggregate_mean,
        "Optimality gap": metrics.aggregate_optimality_gap,
    }
    unknown = set(names) - set(on_matrix)
    if unknown:
        raise ValueError(f"names: unknown metrics {sorted(unknown)}, expected some of {METRICS}.")
    ragged = _ragged_metrics()

    def aggregates(*scores: np.ndarray) -> np.ndarray:
        if len(scores) == 1 and scores[0].ndim == 2:  # a runs x tasks matrix
            return np.array([on_matrix[name](scores[0]) for name in names])
        return np.array([ragged[name](*scores) for name in names])

    out = {}
    for method, scores in sets.items():
        with _numpy_seed(seed):  # each method's intervals as if computed alone
            points, intervals = library.get_interval_estimates({method: scores.rliable_input()}, aggregates, reps=reps)
        out[method] = {
            name: Interval(float(points[method][i]), float(intervals[method][0, i]), float(intervals[method][1, i]))
            for i, name in enumerate(names)
        }
    return out


def in_order(methods: Iterable[str], order: Sequence[str]) -> list[str]:
    """:return: ``methods``, those of ``order`` first in its order, the others after them, sorted"""
    methods = list(methods)
    return [m for m in order if m in methods] + sorted(m for m in methods if m not in order)


def plot_intervals(
    estimates: Mapping[str, Mapping[str, Interval]],
    path: str | Path,
    order: Sequence[str] = (),
    labels: Mapping[str, str] | None = None,
) -> Path:
    """
    rliable's figure of the aggregate metrics: a point and its interval per method and metric.

    :param estimates: :func:`interval_estimates`
    :param order: methods from the top (the others follow, sorted)
    :param labels: the name shown for each method (default: its key)
    :return: ``path``
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from rliable import plot_utils

    methods = in_order(estimates, order)
    name = {m: (labels or {}).get(m, m) for m in methods}
    points = {name[m]: np.array([estimates[m][k].point for k in METRICS]) for m in methods}
    intervals = {name[m]: np.array([[estimates[m][k].low, estimates[m][k].high] for k in METRICS]).T for m in methods}
    row_height = 0.45
    fig, _ = plot_utils.plot_interval_estimates(
        points,
        intervals,
        metric_names=list(METRICS),
        algorithms=[name[m] for m in methods[::-1]],
        row_height=row_height,
        # below the tick labels (about 0.5 in), whatever the number of rows
        xlabel_y_coordinate=-0.55 / (row_height * len(methods)),
        xlabel="expert-normalised final return",
    )
    path = Path(path)
    fig.savefig(path, dpi=110, bbox_inches="tight")
    plt.close(fig)
    return path
