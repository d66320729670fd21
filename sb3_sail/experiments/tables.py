"""
The report's tables in the paper's form, from ``results.csv`` rows (:mod:`~sb3_sail.experiments.study`).

Every number is the environment's own return. Per task and method:

- mean over seeds (the headline): the mean ± std across seeds of each seed's evaluation mean,
  final policy and best checkpoint, each labelled;
- normalised: ``(R - R_random) / (R_expert - R_random)`` of the mean over seeds of the final policy;
- best seed: the seed whose best checkpoint scored highest (the paper's "best policy of the
  seeds"), mean ± std over its evaluation episodes, with the same seed's final policy beside it.

Runs are pooled as seeds of one method only where their task, variant, method, algorithm and
budget agree; a method run with several algorithms or budgets gets one row each.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from sb3_sail.experiments.aggregate import Interval
from sb3_sail.experiments.study import METHOD_LABELS, METHOD_ORDER, algo_label, method_rank, row_label
from sb3_sail.scores import normalised_score

__all__ = [
    "METHOD_LABELS",
    "METHOD_ORDER",
    "PAPER_RESULTS",
    "MethodSummary",
    "group_key",
    "markdown_table",
    "method_rank",
    "seed_table",
    "summarize",
]

#: The paper's Table 1 and Table 2 (LunarLander's variants): best of 5 seeds, 50 deterministic runs.
PAPER_RESULTS: dict[str, dict[str, tuple[float, float]]] = {
    "Hopper": {"bc": (312.3, 34.5), "red": (1056.5, 0.5), "gail": (3826.5, 3.2), "gail-b": (3810.5, 8.1),
               "sail": (3824.7, 6.6), "sail-b": (3811.6, 3.8), "expert": (3777.8, 3.8)},
    "Reacher": {"bc": (-8.8, 3.3), "red": (-9.1, 4.1), "gail": (-9.1, 4.4), "gail-b": (-8.3, 2.5),
                "sail": (-7.5, 2.7), "sail-b": (-7.4, 2.5), "expert": (-3.7, 1.4)},
    "HalfCheetah": {"bc": (1892.0, 206.9), "red": (-0.2, 0.7), "gail": (4604.7, 77.6), "gail-b": (4510.0, 68.0),
                    "sail": (4747.5, 43.4), "sail-b": (4632.2, 59.1), "expert": (4159.8, 93.1)},
    "Walker2d": {"bc": (248.2, 117.8), "red": (2372.8, 8.8), "gail": (5295.4, 44.1), "gail-b": (5388.1, 161.2),
                 "sail": (5293.0, 590.9), "sail-b": (5438.6, 18.4), "expert": (5505.8, 81.4)},
    "Ant": {"bc": (1752.0, 434.8), "red": (1005.5, 8.6), "gail": (1013.3, 16.0), "gail-b": (3413.1, 744.7),
            "sail": (3330.4, 729.4), "sail-b": (4176.3, 203.1), "expert": (4821.0, 107.4)},
    "Humanoid": {"bc": (539.4, 185.7), "red": (6012.0, 434.9), "gail": (8781.2, 3112.6), "gail-b": (10132.5, 1859.3),
                 "sail": (9292.8, 3190.0), "sail-b": (10589.6, 52.2), "expert": (10413.1, 47.0)},
    "LunarLander": {"bc": (100.38, 130.91), "red": (13.75, 53.43), "gail": (258.30, 28.98), "gail-b": (250.53, 67.07),
                    "sail": (257.02, 20.66), "sail-b": (262.97, 18.11), "gail+as": (271.46, 11.90),
                    "gail-b+as": (269.97, 16.48), "sail+as": (274.89, 12.82), "sail-b+as": (270.33, 15.86),
                    "expert": (253.58, 31.27)},
    "LunarLander-goal-terminal": {"gail": (-7.16, 31.64), "gail-b": (4.16, 107.37), "sail": (261.07, 35.66),
                                  "sail-b": (252.07, 67.22), "gail+as": (110.22, 119.25), "gail-b+as": (186.02, 98.27),
                                  "sail+as": (254.58, 25.40), "sail-b+as": (258.30, 20.75), "expert": (253.58, 31.27)},
    # Table 2 of the paper; its appendix table swaps GAIL's and GAIL-b's no-terminal numbers.
    "LunarLander-no-terminal": {"bc": (100.38, 130.91), "red": (-39.33, 24.39), "gail": (169.73, 80.84),
                                "gail-b": (-69.33, 79.76), "sail": (237.96, 49.70), "sail-b": (256.83, 20.99),
                                "expert": (253.58, 31.27)},
}  # fmt: skip


def paper_key(task: str) -> str:
    """:return: the key of :data:`PAPER_RESULTS` for a task label (``Hopper-v4`` -> ``Hopper``)"""
    name, _, rest = task.partition("-v")
    variant = rest.partition("-")[2]
    return f"{name}-{variant}" if variant else name


@dataclass(frozen=True)
class MethodSummary:
    """
    The numbers of one method on one task over its seeds (see the module docstring).

    :param method: the ``results.csv`` method (``+as`` with absorbing states)
    :param label: its name in tables, with the algorithm or budget where the task has several
    """

    task: str
    method: str
    label: str
    algo: str
    steps: int
    seeds: list[int]
    best_seed: int
    best: tuple[float, float]
    best_seed_final: tuple[float, float]
    seeds_best: tuple[float, float]
    seeds_final: tuple[float, float]
    finals: list[float]
    normalized: float
    normalized_seeds: list[float]
    expert: float | None
    random: float
    #: the seeds whose collapse monitor reported during training
    collapsed: list[int] = field(default_factory=list)

    def as_dict(self) -> dict[str, Any]:
        return dict(self.__dict__)


def group_key(row: Mapping[str, Any]) -> tuple[str, str, str, int]:
    """:return: what a table pools a ``results.csv`` row's run by, as seeds of one method: task, method, algorithm, budget"""
    return row_label(row), str(row["method"]), str(row["algo"]), int(row["total_steps"])


def _labels(keys: Sequence[tuple[str, str, str, int]]) -> dict[tuple[str, str, str, int], str]:
    """A method's label, with its algorithm and budget where one task has the method with several of them."""
    out = {}
    for key in keys:
        task, method, algo, steps = key
        same = [k for k in keys if k[:2] == (task, method)]
        label = METHOD_LABELS.get(method, method)
        if len({k[2] for k in same}) > 1:
            label += f" ({algo_label(algo)})"
        if len({k[3] for k in same if k[2] == algo}) > 1:
            label += f" ({steps:,} steps)"
        out[key] = label
    return out


def normalise(value: float, expert: float | None, random: float) -> float:
    """:return: :func:`sb3_sail.scores.normalised_score`"""
    return normalised_score(value, expert, random)


def summarize(rows: Sequence[Mapping[str, Any]]) -> dict[str, dict[str, MethodSummary]]:
    """:return: ``{task label: {method label: MethodSummary}}``, methods in the paper's order"""
    groups: dict[tuple[str, str, str, int], list[Mapping[str, Any]]] = {}
    for row in rows:
        groups.setdefault(group_key(row), []).append(row)
    keys = sorted(groups, key=lambda k: (k[0], method_rank(k[1]), k[2], k[3]))
    names = _labels(keys)
    out: dict[str, dict[str, MethodSummary]] = {}
    for key in keys:
        runs = sorted(groups[key], key=lambda r: int(r["seed"]))
        best_means = np.array([r["best_mean"] for r in runs], dtype=float)
        finals = np.array([r["final_mean"] for r in runs], dtype=float)
        top = runs[int(np.argmax(best_means))]
        experts = [r["expert_mean"] for r in runs]
        expert = None if any(e is None for e in experts) else float(np.mean(experts))
        random = float(np.mean([r["random_mean"] for r in runs]))
        scores = [normalise(float(r["final_mean"]), r["expert_mean"], float(r["random_mean"])) for r in runs]
        out.setdefault(key[0], {})[names[key]] = MethodSummary(
            task=key[0],
            method=key[1],
            label=names[key],
            algo=key[2],
            steps=key[3],
            seeds=[int(r["seed"]) for r in runs],
            best_seed=int(top["seed"]),
            best=(float(top["best_mean"]), float(top["best_std"])),
            best_seed_final=(float(top["final_mean"]), float(top["final_std"])),
            seeds_best=(float(best_means.mean()), float(best_means.std())),
            seeds_final=(float(finals.mean()), float(finals.std())),
            finals=[float(f) for f in finals],
            # each run scored on its own expert and random returns, as sb3-sail status and the IQM score it
            normalized=float(np.mean(scores)),
            normalized_seeds=scores,
            expert=expert,
            random=random,
            collapsed=[int(r["seed"]) for r in runs if r.get("collapse")],
        )
    return out


def _pm(pair: tuple[float | None, float | None]) -> str:
    return "unknown" if pair[0] is None or pair[1] is None else f"{pair[0]:.1f} ± {pair[1]:.1f}"


def markdown_table(summaries: Mapping[str, MethodSummary], iqm: Mapping[str, Interval] | None = None) -> str:
    """
    :param summaries: one task's, from :func:`summarize`
    :param iqm: per method label, the IQM of the normalised final returns over seeds and its 95% interval
        (:mod:`~sb3_sail.experiments.aggregate`); without it, no such column
    :return: the Markdown table of one task, with the expert, a random policy and the paper's numbers
    """
    first = next(iter(summaries.values()))
    paper = PAPER_RESULTS.get(paper_key(first.task), {})
    iqm_head, iqm_rule = (" IQM [95% CI] |", "---|") if iqm is not None else ("", "")
    lines = [
        f"| method | final policy, mean over seeds | normalised |{iqm_head} best checkpoint, mean over seeds "
        "| best seed, best checkpoint | seeds | paper (best of 5) |",
        "|---|---|---|" + iqm_rule + "---|---|---|---|",
    ]
    for label, s in summaries.items():
        paper_cell = _pm(paper[s.method]) if s.method in paper and s.label == METHOD_LABELS.get(s.method) else "-"
        iqm_cell = "" if iqm is None else f" {iqm[label] if label in iqm else '-'} |"
        lines.append(
            f"| {label} | {_pm(s.seeds_final)} | {s.normalized:.2f} |{iqm_cell} {_pm(s.seeds_best)} "
            f"| {_pm(s.best)} (seed {s.best_seed}) | {len(s.seeds)} | {paper_cell} |"
        )
    blank = "" if iqm is None else " |"
    expert = "unknown" if first.expert is None else f"{first.expert:.1f}"
    lines.append(f"| expert | {expert} | 1.00 |{blank} | | | {_pm(paper['expert']) if 'expert' in paper else '-'} |")
    lines.append(f"| random | {first.random:.1f} | 0.00 |{blank} | | | |")
    return "\n".join(lines)


def seed_table(summaries: Mapping[str, Mapping[str, MethodSummary]], threshold: float = 0.9) -> str:
    """
    :return: one row per task and method: each seed's normalised final return, their mean, and how many seeds
        reach ``threshold`` of the expert (left empty where the expert's return is not above a random policy's)
    """
    seeds = sorted({seed for by in summaries.values() for s in by.values() for seed in s.seeds})
    lines = [
        "| task | method | " + " | ".join(f"seed {i}" for i in seeds) + " | normalised, mean | "
        f"seeds at >= {threshold:g} of the expert |",
        "|---|---|" + "---|" * len(seeds) + "---|---|",
    ]
    for task, by_method in summaries.items():
        for label, s in by_method.items():
            by_seed = dict(zip(s.seeds, s.normalized_seeds, strict=True))
            cells = [f"{by_seed[i]:.2f}" + ("†" if i in s.collapsed else "") if i in by_seed else "" for i in seeds]
            reached = sum(n >= threshold for n in s.normalized_seeds)
            count = f"{reached} of {len(s.seeds)}" if s.expert is not None and s.expert > s.random else ""
            lines.append(f"| {task} | {label} | " + " | ".join(cells) + f" | {s.normalized:.2f} | {count} |")
    if any(s.collapsed for by in summaries.values() for s in by.values()):
        lines.append("\n† the run's collapse monitor reported (`sb3-sail status` says what, and when).")
    return "\n".join(lines)
