"""The expert-normalised score, the one every report, table and warning of the package gives."""

from __future__ import annotations

import math

__all__ = ["normalised_score"]


def normalised_score(value: float, expert: float | None, random: float | None) -> float:
    """
    :param value: a return
    :param expert: the demonstrations' return (``None``: unknown)
    :param random: a random policy's return (``None``: unknown)
    :return: ``(value - random) / (expert - random)``; NaN where either return is unknown or not
        finite, or the demonstrations are no better than a random policy (no scale to score on)
    """
    if expert is None or random is None:
        return math.nan
    expert, random, value = float(expert), float(random), float(value)
    if not (math.isfinite(expert) and math.isfinite(random) and expert > random):
        return math.nan
    return (value - random) / (expert - random)
