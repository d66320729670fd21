"""
Comparing two methods: the difference of their expert-normalised scores and the probability
that one scores above the other, each with a 95% stratified bootstrap interval, as rliable
states comparisons (Agarwal et al., 2021), and how much of the interval comes from the
evaluation episodes rather than the seeds.

A method's scores are given per task: one array of run scores (one per seed) for each task, the
strata of the bootstrap, which resamples the runs of each method within each task independently
(the seeds of two methods share a number, not a run). Across tasks the difference is the mean
over tasks of the difference of the task means, and the probability of improvement the mean over
tasks of ``P(X > Y) + P(X = Y) / 2`` for a run ``X`` of the first method and ``Y`` of the
second, rliable's ``probability_of_improvement``.

A run's score is itself a mean over evaluation episodes, with a standard error of its own; where
those are given, :attr:`Comparison.episode_share` says what part of the difference's variance
they account for, and :meth:`Comparison.seeds_needed` how many seeds a method would need for a
difference of a given size to be told from none.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from sb3_sail.experiments.aggregate import Interval

__all__ = ["Comparison", "compare", "probability_of_improvement"]

#: bootstrap replications of a comparison
REPS = 10_000
#: z of a two-sided 95% interval, and of 80% power
_Z_95, _Z_POWER = 1.959964, 0.841621

PerTask = Sequence[np.ndarray] | np.ndarray


def _per_task(scores: PerTask, name: str) -> list[np.ndarray]:
    one_task = (isinstance(scores, np.ndarray) and scores.ndim == 1) or (
        isinstance(scores, Sequence) and all(np.ndim(s) == 0 for s in scores)
    )
    tasks = [np.asarray(scores, dtype=float)] if one_task else [np.asarray(s, dtype=float) for s in scores]
    if not tasks or any(t.ndim != 1 or len(t) == 0 for t in tasks):
        raise ValueError(f"{name}: one non-empty array of run scores per task, got {scores!r}.")
    if any(not np.isfinite(t).all() for t in tasks):
        raise ValueError(f"{name}: the scores must be finite numbers.")
    return tasks


def probability_of_improvement(x: np.ndarray, y: np.ndarray) -> float:
    """:return: ``P(X > Y) + P(X = Y) / 2`` for ``X`` drawn from ``x`` and ``Y`` from ``y`` (Mann-Whitney's U)"""
    x, y = np.asarray(x, float)[:, None], np.asarray(y, float)[None, :]
    return float(np.mean((x > y) + 0.5 * (x == y)))


@dataclass(frozen=True)
class Comparison:
    """
    The first method against the second (:func:`compare`).

    :param difference: the mean over tasks of (first's mean - second's mean), with its interval
    :param improvement: the probability that a run of the first scores above one of the second
    :param episode_share: the part of the difference's variance that the evaluation episodes
        account for (the rest is the spread over seeds); NaN where the runs' standard errors are unknown
    :param spreads: per task, the standard deviations of the first's and the second's run scores over seeds
    :param seeds: per task, the first's and the second's numbers of runs
    """

    difference: Interval
    improvement: Interval
    episode_share: float
    spreads: tuple[tuple[float, float], ...]
    seeds: tuple[tuple[int, int], ...]

    @property
    def enough_seeds(self) -> bool:
        """:return: whether each method has at least 2 runs on every task (one run has no spread to bootstrap)"""
        return all(min(pair) >= 2 for pair in self.seeds)

    @property
    def resolved(self) -> bool:
        """:return: whether the difference's interval excludes 0 (then, and only then, one method is ahead)"""
        return self.enough_seeds and (self.difference.low > 0 or self.difference.high < 0)

    @property
    def verdict(self) -> str:
        """
        :return: ``"ahead"``, ``"behind"`` (the first against the second), ``"no difference resolved"``,
            or ``"too few seeds"`` where a method has a single run on a task
        """
        if not self.enough_seeds:
            return "too few seeds"
        if self.difference.low > 0:
            return "ahead"
        if self.difference.high < 0:
            return "behind"
        return "no difference resolved"

    def seeds_needed(self, delta: float = 0.05) -> int:
        """
        :param delta: a difference of normalised scores
        :return: the seeds per method and task at which a true difference of ``delta`` would be
            resolved (a 95% interval that excludes 0) 80% of the time, from the spreads measured
            here (a normal approximation; at least 2)
        """
        if not delta > 0:
            raise ValueError(f"delta must be > 0, got {delta}.")
        if not self.enough_seeds:
            raise ValueError("A method with a single run on a task has no spread to estimate the seeds from.")
        n_tasks = len(self.spreads)
        variance = sum(sa**2 + sb**2 for sa, sb in self.spreads) / n_tasks**2  # of the difference, one seed each
        return max(2, math.ceil((_Z_95 + _Z_POWER) ** 2 * variance / delta**2))

    def __str__(self) -> str:
        return f"{self.difference.point:+.3f} [{self.difference.low:+.3f}, {self.difference.high:+.3f}]"


def compare(
    first: PerTask,
    second: PerTask,
    reps: int = REPS,
    seed: int = 0,
    errors_first: PerTask | None = None,
    errors_second: PerTask | None = None,
) -> Comparison:
    """
    Compare two methods' run scores.

    :param first: the first method's run scores, one array per task (or one array: one task)
    :param second: the second's, on the same tasks in the same order
    :param reps: bootstrap replications
    :param seed: seeds the bootstrap, so a report made again prints the same intervals
    :param errors_first: the standard error of each of the first's run scores from its evaluation
        episodes (``std / sqrt(episodes)``, normalised as the score), laid out as ``first``
    :param errors_second: the same for the second
    :return: the :class:`Comparison`
    """
    a, b = _per_task(first, "first"), _per_task(second, "second")
    if len(a) != len(b):
        raise ValueError(f"The methods have scores on {len(a)} and {len(b)} tasks: give both the same tasks.")
    if reps < 1:
        raise ValueError(f"reps must be >= 1, got {reps}.")
    rng = np.random.default_rng(seed)
    differences, improvements = np.zeros(reps), np.zeros(reps)
    for x, y in zip(a, b, strict=True):
        xs = x[rng.integers(0, len(x), (reps, len(x)))]  # each method's runs resampled within the task
        ys = y[rng.integers(0, len(y), (reps, len(y)))]
        differences += xs.mean(axis=1) - ys.mean(axis=1)
        pairs = xs[:, :, None] - ys[:, None, :]
        improvements += ((pairs > 0) + 0.5 * (pairs == 0)).mean(axis=(1, 2))
    differences, improvements = differences / len(a), improvements / len(a)
    point = float(np.mean([x.mean() - y.mean() for x, y in zip(a, b, strict=True)]))
    poi = float(np.mean([probability_of_improvement(x, y) for x, y in zip(a, b, strict=True)]))

    def interval(estimate: float, draws: np.ndarray) -> Interval:
        low, high = np.percentile(draws, [2.5, 97.5])
        return Interval(estimate, float(low), float(high))

    return Comparison(
        difference=interval(point, differences),
        improvement=interval(poi, improvements),
        episode_share=_episode_share(a, b, errors_first, errors_second),
        spreads=tuple((_spread(x), _spread(y)) for x, y in zip(a, b, strict=True)),
        seeds=tuple((len(x), len(y)) for x, y in zip(a, b, strict=True)),
    )


def _spread(scores: np.ndarray) -> float:
    return float(np.std(scores, ddof=1)) if len(scores) > 1 else 0.0


def _episode_share(a: list[np.ndarray], b: list[np.ndarray], errors_a: PerTask | None, errors_b: PerTask | None) -> float:
    """
    The variance of a task's mean over ``n`` runs is ``var(run scores) / n``; of that, the
    episodes give ``mean(se**2) / n`` (a run's score is its seed's value plus its episodes'
    noise). :return: the episodes' part of the sum over tasks and methods, in [0, 1]
    """
    if errors_a is None or errors_b is None:
        return math.nan
    ea, eb = _per_task(errors_a, "errors_first"), _per_task(errors_b, "errors_second")
    if [len(e) for e in ea] != [len(x) for x in a] or [len(e) for e in eb] != [len(y) for y in b]:
        raise ValueError("The standard errors must be laid out as the scores: one per run, per task.")
    total = sum(_spread(x) ** 2 / len(x) + _spread(y) ** 2 / len(y) for x, y in zip(a, b, strict=True))
    episodes = sum(np.mean(e**2) / len(e) for e in ea + eb)
    if not total > 0:
        return math.nan
    return float(min(1.0, episodes / total))


def method_pairs(methods: Sequence[str], baseline: str | None, order: Sequence[str]) -> list[tuple[str, str]]:
    """
    :param methods: the methods of a study (keys of :func:`~sb3_sail.experiments.aggregate.score_sets`)
    :param baseline: compare every method with this one; ``None``: every pair
    :param order: the methods' order (the paper's, later methods first in each pair)
    :return: ``(first, second)`` pairs
    """
    rank = {m: i for i, m in enumerate(order)}
    ranked = sorted(methods, key=lambda m: (rank.get(m.split(" ")[0], len(rank)), m))
    if baseline is not None:
        if baseline not in methods:
            raise ValueError(f"--baseline {baseline!r} has no runs here; the methods are {', '.join(ranked)}.")
        return [(m, baseline) for m in reversed(ranked) if m != baseline]
    return [(later, earlier) for i, earlier in enumerate(ranked) for later in reversed(ranked[i + 1 :])]
