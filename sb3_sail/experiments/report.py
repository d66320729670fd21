"""
A benchmark's report: tables in the paper's form, training curves (its Fig. 2) and return
histograms (its Fig. 3a), from the ``result.json`` files of :mod:`sb3_sail.experiments.runner`.

Every number is the environment's own return. Per task and method the table gives:

- best seed: the seed whose best-checkpoint policy scored highest over its final evaluation
  episodes (the paper's "best policy of the seeds", 50 deterministic runs), mean ± std over
  those episodes; the same seed's final policy beside it, labelled;
- mean over seeds (first, the headline): the mean ± std across seeds of each seed's evaluation
  mean, since the best of several seeds flatters;
- normalised: ``(R - R_random) / (R_expert - R_random)`` of the mean over seeds of the final
  policy, with the expert's return from the demonstrations' metadata and a uniform random
  policy's.
"""

from __future__ import annotations

import csv
import io
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from sb3_sail.data import SHIPPED_PREFIX, shipped_demos
from sb3_sail.experiments.aggregate import (
    METRICS,
    REPS,
    Interval,
    Scores,
    import_rliable,
    in_order,
    interval_estimates,
    plot_intervals,
    score_sets,
)
from sb3_sail.experiments.checkpoint import atomic_json, atomic_text, read_json
from sb3_sail.experiments.spec import METHOD_LABELS as RUN_METHOD_LABELS
from sb3_sail.experiments.spec import RunSpec

__all__ = [
    "PAPER_RESULTS",
    "MethodSummary",
    "load_results",
    "markdown_table",
    "plot_curves",
    "plot_histograms",
    "summarize",
    "training_episodes",
    "variant_table",
    "write_report",
]

#: The paper's Table 1 and Table 2 (default LunarLander): best of 5 seeds, 50 deterministic runs.
PAPER_RESULTS: dict[str, dict[str, tuple[float, float]]] = {
    "Hopper": {
        "bc": (312.3, 34.5),
        "red": (1056.5, 0.5),
        "gail": (3826.5, 3.2),
        "gail-b": (3810.5, 8.1),
        "sail": (3824.7, 6.6),
        "sail-b": (3811.6, 3.8),
        "expert": (3777.8, 3.8),
    },
    "Reacher": {
        "bc": (-8.8, 3.3),
        "red": (-9.1, 4.1),
        "gail": (-9.1, 4.4),
        "gail-b": (-8.3, 2.5),
        "sail": (-7.5, 2.7),
        "sail-b": (-7.4, 2.5),
        "expert": (-3.7, 1.4),
    },
    "HalfCheetah": {
        "bc": (1892.0, 206.9),
        "red": (-0.2, 0.7),
        "gail": (4604.7, 77.6),
        "gail-b": (4510.0, 68.0),
        "sail": (4747.5, 43.4),
        "sail-b": (4632.2, 59.1),
        "expert": (4159.8, 93.1),
    },
    "Walker2d": {
        "bc": (248.2, 117.8),
        "red": (2372.8, 8.8),
        "gail": (5295.4, 44.1),
        "gail-b": (5388.1, 161.2),
        "sail": (5293.0, 590.9),
        "sail-b": (5438.6, 18.4),
        "expert": (5505.8, 81.4),
    },
    "Ant": {
        "bc": (1752.0, 434.8),
        "red": (1005.5, 8.6),
        "gail": (1013.3, 16.0),
        "gail-b": (3413.1, 744.7),
        "sail": (3330.4, 729.4),
        "sail-b": (4176.3, 203.1),
        "expert": (4821.0, 107.4),
    },
    "Humanoid": {
        "bc": (539.4, 185.7),
        "red": (6012.0, 434.9),
        "gail": (8781.2, 3112.6),
        "gail-b": (10132.5, 1859.3),
        "sail": (9292.8, 3190.0),
        "sail-b": (10589.6, 52.2),
        "expert": (10413.1, 47.0),
    },
    "LunarLander": {
        "bc": (100.38, 130.91),
        "red": (13.75, 53.43),
        "gail": (258.30, 28.98),
        "gail-b": (250.53, 67.07),
        "sail": (257.02, 20.66),
        "sail-b": (262.97, 18.11),
        "gail+as": (271.46, 11.90),
        "gail-b+as": (269.97, 16.48),
        "sail+as": (274.89, 12.82),
        "sail-b+as": (270.33, 15.86),
        "expert": (253.58, 31.27),
    },
    "LunarLander-goal-terminal": {
        "gail": (-7.16, 31.64),
        "gail-b": (4.16, 107.37),
        "sail": (261.07, 35.66),
        "sail-b": (252.07, 67.22),
        "gail+as": (110.22, 119.25),
        "gail-b+as": (186.02, 98.27),
        "sail+as": (254.58, 25.40),
        "sail-b+as": (258.30, 20.75),
        "expert": (253.58, 31.27),
    },
    # Table 2 of the paper; its appendix table swaps GAIL's and GAIL-b's no-terminal numbers.
    "LunarLander-no-terminal": {
        "bc": (100.38, 130.91),
        "red": (-39.33, 24.39),
        "gail": (169.73, 80.84),
        "gail-b": (-69.33, 79.76),
        "sail": (237.96, 49.70),
        "sail-b": (256.83, 20.99),
        "expert": (253.58, 31.27),
    },
}

METHOD_LABELS = dict(RUN_METHOD_LABELS)
METHOD_LABELS.update({f"{m}+as": f"{label} + AS" for m, label in list(METHOD_LABELS.items()) if m != "bc"})
#: Methods in the paper's order, then with absorbing states
METHOD_ORDER = tuple(METHOD_LABELS)


def labels(result: dict[str, Any]) -> tuple[str, str]:
    """:return: the task label (with its LunarLander variant) and method label (``+as``) of a result"""
    spec = RunSpec.from_dict(result["spec"])
    return spec.task_label, spec.method_label


def _task_key(task: str) -> str:
    return task.split("-v")[0]


def load_results(root: str | Path) -> list[dict[str, Any]]:
    """
    :return: the results of every finished run under ``root`` (``**/result.json``), sorted by path, each with its
        ``folder``
    """
    return [{**read_json(path), "folder": str(path.parent)} for path in sorted(Path(root).glob("**/result.json"))]


@dataclass(frozen=True)
class MethodSummary:
    """The numbers of one method on one task over its seeds (see the module docstring)."""

    task: str
    method: str
    seeds: list[int]
    best_seed: int
    best: tuple[float, float]
    best_seed_final: tuple[float, float]
    seeds_best: tuple[float, float]
    seeds_final: tuple[float, float]
    normalized: float
    steps: int

    def as_dict(self) -> dict[str, Any]:
        return dict(self.__dict__)


def summarize(results: Sequence[dict[str, Any]]) -> dict[str, dict[str, MethodSummary]]:
    """:return: ``{task: {method: MethodSummary}}`` over the seeds found in ``results``"""
    groups: dict[tuple[str, str], list[dict[str, Any]]] = {}
    for result in results:
        groups.setdefault(labels(result), []).append(result)
    out: dict[str, dict[str, MethodSummary]] = {}
    for (task, method), runs in sorted(groups.items()):
        runs = sorted(runs, key=lambda r: r["spec"]["seed"])
        best_means = np.array([r["best"]["mean"] for r in runs])
        final_means = np.array([r["final"]["mean"] for r in runs])
        top = runs[int(np.argmax(best_means))]
        expert = _expert_mean(runs)
        random = float(np.mean([r["random"]["mean"] for r in runs]))
        out.setdefault(task, {})[method] = MethodSummary(
            task=task,
            method=method,
            seeds=[r["spec"]["seed"] for r in runs],
            best_seed=top["spec"]["seed"],
            best=(top["best"]["mean"], top["best"]["std"]),
            best_seed_final=(top["final"]["mean"], top["final"]["std"]),
            seeds_best=(float(best_means.mean()), float(best_means.std())),
            seeds_final=(float(final_means.mean()), float(final_means.std())),
            normalized=(float(final_means.mean()) - random) / (expert - random)
            if np.isfinite(expert) and expert != random
            else float("nan"),
            steps=int(top["spec"]["total_steps"]) if method != "bc" else 0,
        )
    return out


def _expert_mean(runs: Sequence[dict[str, Any]]) -> float:
    """:return: the expert's mean return over ``runs``, NaN where a run's demonstrations had none"""
    means = [r["expert"]["mean"] for r in runs]
    return float("nan") if any(m is None for m in means) else float(np.mean(means))


def _pm(pair: tuple[float | None, float | None]) -> str:
    return "unknown" if pair[0] is None or pair[1] is None else f"{pair[0]:.1f} ± {pair[1]:.1f}"


def markdown_table(
    task: str,
    summaries: dict[str, MethodSummary],
    results: Sequence[dict[str, Any]],
    iqm: Mapping[str, Interval] | None = None,
) -> str:
    """
    :param iqm: per method, the IQM of the normalised final returns over seeds and its 95%
        interval (:mod:`~sb3_sail.experiments.aggregate`); without it, no such column
    :return: the Markdown table of one task, methods in the paper's order, with the expert and the paper's numbers
    """
    runs = [r for r in results if labels(r)[0] == task]
    episodes = runs[0]["spec"]["final_episodes"] if runs else 50
    paper = PAPER_RESULTS.get(_task_key(task), {})
    iqm_head, iqm_rule = (" IQM, normalised [95% CI] |", "---|") if iqm is not None else ("", "")
    lines = [
        f"| method | mean over seeds, final policy ({episodes} runs each) | normalised |{iqm_head} mean over seeds, best "
        f"checkpoint | best seed, best checkpoint | best seed, final policy | seeds | paper (best of 5) |",
        "|---|---|---|" + iqm_rule + "---|---|---|---|---|",
    ]
    for method in METHOD_ORDER:
        if method not in summaries:
            continue
        s = summaries[method]
        paper_cell = _pm(paper[method]) if method in paper else "-"
        iqm_cell = "" if iqm is None else f" {iqm[method] if method in iqm else '-'} |"
        lines.append(
            f"| {METHOD_LABELS[method]} | {_pm(s.seeds_final)} | {s.normalized:.2f} |{iqm_cell} {_pm(s.seeds_best)} "
            f"| {_pm(s.best)} (seed {s.best_seed}) | {_pm(s.best_seed_final)} | {len(s.seeds)} | {paper_cell} |"
        )
    if runs:
        expert, random = runs[0]["expert"], runs[0]["random"]
        paper_expert = _pm(paper["expert"]) if "expert" in paper else "-"
        blank = "" if iqm is None else " |"
        lines.append(
            f"| expert | {_pm((expert['mean'], expert['std']))} "
            f"({expert.get('episodes')} runs) | 1.00 |{blank} | | | | {paper_expert} |"
        )
        lines.append(
            f"| random | {_pm((random['mean'], random['std']))} ({len(random['returns'])} runs) | 0.00 |{blank} | | | | |"
        )
    return "\n".join(lines)


LUNAR_LANDER_VARIANT_COLUMNS = {
    "default": "LunarLander",
    "goal-terminal": "LunarLander-goal-terminal",
    "no-terminal": "LunarLander-no-terminal",
}


def variant_table(summaries: dict[str, dict[str, MethodSummary]], field: str = "best") -> str | None:
    """
    The paper's Table 2 layout: one row per method, one column per LunarLander variant.

    :param summaries: from :func:`summarize`
    :param field: the :class:`MethodSummary` numbers in the cells: ``"best"`` (best seed, best
        checkpoint; next to the paper's) or ``"seeds_best"`` (mean over seeds, best checkpoint)
    :return: the Markdown table, or None with fewer than two variants in ``summaries``
    """
    columns = {v: task for v, task in LUNAR_LANDER_VARIANT_COLUMNS.items() if task in summaries}
    if len(columns) < 2:
        return None
    lines = ["| method | " + " | ".join(columns) + " |", "|---|" + "---|" * len(columns)]
    footnote = False
    for method in METHOD_ORDER:
        if not any(method in summaries[task] for task in columns.values()):
            continue
        cells = []
        for task in columns.values():
            paper = PAPER_RESULTS.get(task, {}).get(method)
            summary, mark = summaries[task].get(method), ""
            if summary is None and method == "bc" and paper is not None and "bc" in summaries.get("LunarLander", {}):
                # BC never steps the environment: a variant's policy is the default's. Shown only
                # where the paper has a BC number (no-terminal), as its Table 2 does.
                summary, mark, footnote = summaries["LunarLander"]["bc"], " †", True
            ours = _pm(getattr(summary, field)) + mark if summary is not None else "-"
            cells.append(ours + (f" · paper {_pm(paper)}" if paper is not None and field == "best" else ""))
        lines.append(f"| {METHOD_LABELS[method]} | " + " | ".join(cells) + " |")
    if footnote:
        lines += ["", "† BC never steps the environment, so its policy is the default variant's."]
    return "\n".join(lines)


def _curve_matrix(curves: Sequence[Sequence[Sequence[float]]]) -> tuple[np.ndarray, np.ndarray]:
    """Each seed's ``(step, value, ...)`` points on the first seed's steps (they coincide when the specs do)."""
    steps = np.array([point[0] for point in curves[0]], dtype=float)
    values = [np.interp(steps, [p[0] for p in c], [p[1] for p in c]) for c in curves]
    return steps, np.array(values)


def _figure(n_panels: int, size: tuple[float, float] = (4.5, 3.4)) -> tuple[Any, np.ndarray]:
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError as error:
        raise ImportError('Plots need matplotlib: pip install "sb3-sail[plots]"') from error
    fig, axes = plt.subplots(1, n_panels, figsize=(size[0] * n_panels, size[1]), squeeze=False)
    return fig, axes[0]


def _save(fig: Any, axes: np.ndarray, path: str | Path) -> Path:
    import matplotlib.pyplot as plt

    axes[-1].legend(fontsize=7, loc="best")
    fig.tight_layout()
    path = Path(path)
    fig.savefig(path, dpi=120)
    plt.close(fig)  # a report of many tasks must not keep every figure open
    return path


def plot_curves(results: Sequence[dict[str, Any]], path: str | Path) -> Path:
    """
    Training curves as the paper's Fig. 2: per task, the evaluation return (deterministic, on
    the environment's reward) against environment steps, mean ± std over seeds per method; BC
    (no environment steps) and the expert as horizontal lines.
    """
    tasks = sorted({labels(r)[0] for r in results})
    fig, axes = _figure(len(tasks))
    for ax, task in zip(axes, tasks, strict=False):
        runs = [r for r in results if labels(r)[0] == task]
        for i, method in enumerate(METHOD_ORDER):
            group = [r for r in runs if labels(r)[1] == method]
            if not group:
                continue
            color, style = f"C{i % 10}", "--" if method.endswith("+as") else "-"
            if method == "bc":
                ax.axhline(np.mean([r["final"]["mean"] for r in group]), color=color, ls="--", lw=1, label="BC (final)")
                continue
            steps, values = _curve_matrix([r["curve"] for r in group])
            mean, std = values.mean(axis=0), values.std(axis=0)
            ax.plot(steps, mean, color=color, ls=style, label=f"{METHOD_LABELS[method]} ({len(group)} seeds)")
            ax.fill_between(steps, mean - std, mean + std, color=color, alpha=0.2)
        if runs[0]["expert"]["mean"] is not None:
            ax.axhline(runs[0]["expert"]["mean"], color="k", ls=":", lw=1, label="expert")
        ax.set_title(task)
        ax.set_xlabel("environment steps")
        ax.set_ylabel("return (evaluation)")
        ax.grid(alpha=0.3)
    return _save(fig, axes, path)


def plot_histograms(results: Sequence[dict[str, Any]], path: str | Path) -> Path:
    """
    Histograms of the final evaluation returns of each method's best-seed best policy, one
    panel per task, as the paper's Fig. 3a (crashes show up as a second mode).
    """
    summaries = summarize(results)
    tasks = sorted(summaries)
    fig, axes = _figure(len(tasks))
    for ax, task in zip(axes, tasks, strict=False):
        runs = [r for r in results if labels(r)[0] == task]
        all_returns = [ret for r in runs for ret in r["best"]["returns"]]
        bins = np.linspace(min(all_returns), max(all_returns), 26)
        for i, method in enumerate(METHOD_ORDER):
            if method not in summaries[task]:
                continue
            top = _best_run(runs, summaries[task][method])
            ax.hist(
                top["best"]["returns"], bins=bins, histtype="step", lw=1.5, color=f"C{i % 10}", label=METHOD_LABELS[method]
            )
        if runs[0]["expert"]["mean"] is not None:
            ax.axvline(runs[0]["expert"]["mean"], color="k", ls=":", lw=1, label="expert mean")
        ax.set_title(f"{task}: best policy, {len(top['best']['returns'])} runs")
        ax.set_xlabel("return")
        ax.set_ylabel("episodes")
    return _save(fig, axes, path)


def _episode_rows(result: dict[str, Any]) -> np.ndarray:
    return np.array(result.get("train_episodes") or [], dtype=float).reshape(-1, 3)


def training_episodes(
    results: Sequence[dict[str, Any]], last: float = 0.25
) -> dict[str, dict[str, tuple[float, float, float]]]:
    """
    Survival bias at a glance: per task and method, the training episodes' mean length over
    the last ``last`` of each run (SB3's ``rollout/ep_len_mean``, see
    :class:`~sb3_sail.experiments.evaluation.TrainingEpisodesCallback`), then mean and std over seeds, and
    the mean training return (the training environment's own reward, e.g. the variant's).

    :return: ``{task: {method: (length mean, length std over seeds, return mean)}}`` for the
        methods whose runs recorded training episodes
    """
    groups: dict[tuple[str, str], list[tuple[float, float]]] = {}
    for result in results:
        rows = _episode_rows(result)
        if len(rows):
            tail = rows[rows[:, 0] >= (1 - last) * rows[:, 0].max()]
            groups.setdefault(labels(result), []).append((float(tail[:, 1].mean()), float(tail[:, 2].mean())))
    out: dict[str, dict[str, tuple[float, float, float]]] = {}
    for (task, method), seeds in sorted(groups.items()):
        lengths, returns = np.array(seeds).T
        out.setdefault(task, {})[method] = (float(lengths.mean()), float(lengths.std()), float(returns.mean()))
    return out


def expert_episode_length(result: dict[str, Any]) -> float | None:
    """
    :return: the median length of the expert's episodes in the run's demonstrations file, if it is there and not
        stored subsampled
    """
    from sb3_sail.demos import load_demos
    from sb3_sail.experiments.runner import demos_source

    source = demos_source(result["spec"]["demos"])
    if source.startswith(SHIPPED_PREFIX):
        source = str(shipped_demos(source))
    path = Path(source)
    if not path.exists():
        return None
    demos = load_demos(path)
    if int(demos.metadata.get("subsample_every", 1)) > 1:
        return None
    return float(np.median(demos.lengths))


def plot_episode_lengths(results: Sequence[dict[str, Any]], path: str | Path) -> Path:
    """
    Per task, the training episodes' mean length against environment steps, mean ± std over seeds per method, and
        the expert's median.
    """
    tasks = sorted({labels(r)[0] for r in results if len(_episode_rows(r))})
    fig, axes = _figure(len(tasks))
    for ax, task in zip(axes, tasks, strict=False):
        runs = [r for r in results if labels(r)[0] == task and len(_episode_rows(r))]
        for i, method in enumerate(METHOD_ORDER):
            group = [_episode_rows(r) for r in runs if labels(r)[1] == method]
            if not group:
                continue
            steps, values = _curve_matrix(group)
            mean, std = values.mean(axis=0), values.std(axis=0)
            ax.plot(
                steps,
                mean,
                color=f"C{i % 10}",
                ls="--" if method.endswith("+as") else "-",
                label=f"{METHOD_LABELS[method]} ({len(group)} seeds)",
            )
            ax.fill_between(steps, mean - std, mean + std, color=f"C{i % 10}", alpha=0.2)
        expert = expert_episode_length(runs[0])
        if expert is not None:
            ax.axhline(expert, color="k", ls=":", lw=1, label="expert (median)")
        ax.set_title(f"{task}: training episodes")
        ax.set_xlabel("environment steps")
        ax.set_ylabel("episode length (last 100)")
        ax.grid(alpha=0.3)
    return _save(fig, axes, path)


def _best_run(runs: Sequence[dict[str, Any]], summary: MethodSummary) -> dict[str, Any]:
    return next(r for r in runs if labels(r)[1] == summary.method and r["spec"]["seed"] == summary.best_seed)


def goal_rewards(results: Sequence[dict[str, Any]]) -> dict[str, dict[str, list[float]]]:
    """
    The paper's Fig. 3b data: for each LunarLander task label and learned-reward method, the
    mean reward of each action at the expert's goal states, from the reward model snapshot at
    the best seed's best policy (``best/reward.pt``).
    """
    from sb3_sail.demos import load_demos
    from sb3_sail.experiments.goal_states import goal_state_rewards
    from sb3_sail.reward import SAILReward

    out: dict[str, dict[str, list[float]]] = {}
    for task, by_method in summarize(results).items():
        if not task.startswith("LunarLander"):
            continue
        runs = [r for r in results if labels(r)[0] == task]
        for method, summary in by_method.items():
            top = _best_run(runs, summary)
            snapshot = Path(top.get("folder", "")) / "best" / "reward.pt"
            if method == "bc" or not snapshot.exists() or not Path(top["spec"]["demos"]).exists():
                continue  # no reward model, or the demonstrations are elsewhere (report from the repository root)
            demos = load_demos(top["spec"]["demos"])
            out.setdefault(task, {})[method] = goal_state_rewards(SAILReward.load(snapshot), demos).tolist()
    return out


def plot_goal_rewards(data: dict[str, dict[str, list[float]]], path: str | Path) -> Path:
    """Grouped bars, one panel per LunarLander task: the mean learned reward of each action at goal states."""
    from sb3_sail.experiments.goal_states import LUNAR_LANDER_ACTIONS

    fig, axes = _figure(len(data))
    for ax, (task, by_method) in zip(axes, sorted(data.items()), strict=False):
        methods = [m for m in METHOD_ORDER if m in by_method]
        width = 0.8 / len(methods)
        for i, method in enumerate(methods):
            x = np.arange(len(LUNAR_LANDER_ACTIONS)) + (i - (len(methods) - 1) / 2) * width
            ax.bar(x, by_method[method], width, color=f"C{METHOD_ORDER.index(method) % 10}", label=METHOD_LABELS[method])
        ax.set_xticks(np.arange(len(LUNAR_LANDER_ACTIONS)), LUNAR_LANDER_ACTIONS, fontsize=8)
        ax.set_title(f"{task}: learned reward at goal states")
        ax.set_ylabel("mean reward")
    return _save(fig, axes, path)


#: the columns of ``results.csv``, one row per finished run (the project's results-as-data format)
RESULTS_COLUMNS = (
    "task", "variant", "method", "algo", "seed", "total_steps",
    "final_mean", "final_std", "best_mean", "best_std", "expert_mean", "random_mean",
)  # fmt: skip


def results_rows(results: Sequence[dict[str, Any]]) -> list[dict[str, Any]]:
    """
    :return: one row per run for ``results.csv``: ``method`` with ``+as`` for absorbing states,
        ``variant`` ``default`` outside LunarLander, ``total_steps`` 0 for BC (it never steps the
        environment), ``expert_mean`` empty where the demonstrations had no returns
    """
    rows = []
    for result in results:
        spec = RunSpec.from_dict(result["spec"])
        bc = spec.method == "bc"
        rows.append({
            "task": spec.task, "variant": spec.variant, "method": spec.method_label, "algo": "bc" if bc else spec.algo,
            "seed": spec.seed, "total_steps": 0 if bc else spec.total_steps,
            "final_mean": result["final"]["mean"], "final_std": result["final"]["std"],
            "best_mean": result["best"]["mean"], "best_std": result["best"]["std"],
            "expert_mean": "" if result["expert"]["mean"] is None else result["expert"]["mean"],
            "random_mean": result["random"]["mean"],
        })  # fmt: skip
    return sorted(
        rows,
        key=lambda r: (
            r["task"],
            r["variant"],
            METHOD_ORDER.index(r["method"]) if r["method"] in METHOD_ORDER else 99,
            r["seed"],
        ),
    )


def write_results_csv(results: Sequence[dict[str, Any]], path: str | Path) -> Path:
    """Write :func:`results_rows` to ``path`` (atomically)."""
    buffer = io.StringIO()
    writer = csv.DictWriter(buffer, fieldnames=RESULTS_COLUMNS, lineterminator="\n")
    writer.writeheader()
    writer.writerows(results_rows(results))
    path = Path(path)
    atomic_text(path, buffer.getvalue())
    return path


def write_report(root: str | Path, out: str | Path, title: str = "Benchmark", reps: int = REPS) -> Path:
    """
    Write ``out/README.md`` (one table per task), ``out/curves.png``, ``out/histograms.png``,
    ``out/episode_lengths.png`` (where runs recorded their training episodes), ``out/goal_rewards.png``
    (LunarLander), ``out/aggregate.png`` (IQM, median, mean, optimality gap with their intervals;
    with the ``stats`` extra), ``out/summary.json`` and ``out/results.csv`` (one row per run,
    :data:`RESULTS_COLUMNS`) from the finished runs under ``root``.

    :param reps: bootstrap replications of the confidence intervals
    :return: the Markdown file
    """
    results = load_results(root)
    if not results:
        raise FileNotFoundError(f"No finished runs (result.json) under {root}.")
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    summaries = summarize(results)
    plot_curves(results, out / "curves.png")
    plot_histograms(results, out / "histograms.png")
    expected = _expected_runs(Path(root))
    parts = [
        f"# {title}",
        "",
        f"Made by `sb3-sail report {root}` from {len(results)} finished runs" + (f" of {expected}." if expected else "."),
    ]
    stats = _statistics(results, reps)
    parts += _task_sections(results, summaries, stats[0] if stats else None)
    parts += _aggregate_section(stats[1] if stats else None, out / "aggregate.png", reps)
    parts += _variant_section(summaries)
    parts += ["", "![training curves](curves.png)", "", "![return histograms](histograms.png)", ""]
    parts += _episodes_section(results, out / "episode_lengths.png")
    parts += _goal_section(results, out / "goal_rewards.png")
    path = out / "README.md"
    path.write_text("\n".join(parts))
    atomic_json(out / "summary.json", {task: {m: s.as_dict() for m, s in by.items()} for task, by in summaries.items()})
    write_results_csv(results, out / "results.csv")
    return path


Statistics = tuple[dict[str, dict[str, Interval]], dict[str, Scores]]


def _statistics(results: Sequence[dict[str, Any]], reps: int) -> Statistics | None:
    """:return: per task the IQM of each method, and each method's scores over all tasks; ``None`` without rliable"""
    try:
        import_rliable()
    except ImportError:
        return None
    rows = results_rows(results)
    per_task = {
        task: {method: est["IQM"] for method, est in interval_estimates(sets, reps, names=("IQM",)).items()}
        for task, sets in score_sets(rows, per_task=True).items()
    }
    return per_task, score_sets(rows).get("all tasks", {})


def _aggregate_section(sets: dict[str, Scores] | None, figure: Path, reps: int) -> list[str]:
    if sets is None:
        return ["", '(IQM and bootstrap confidence intervals need rliable: `pip install "sb3-sail[stats]"`.)']
    if not sets:
        return []
    estimates = interval_estimates(sets, reps)
    plot_intervals(estimates, figure, METHOD_ORDER, METHOD_LABELS)
    parts = [
        "",
        "## Across tasks",
        "",
        "Expert-normalised final return, `(final - random) / (expert - random)` per run; point estimates and 95% "
        f"stratified bootstrap confidence intervals over seeds within each task ({reps:,} replications), as rliable "
        "computes them (Agarwal et al., 2021). Optimality gap: how far below the expert, lower is better.",
        "",
        "| method | tasks | runs | " + " | ".join(METRICS) + " |",
        "|---|---|---|" + "---|" * len(METRICS),
    ]
    for method in in_order(estimates, METHOD_ORDER):
        scores = sets[method]
        cells = " | ".join(str(estimates[method][k]) for k in METRICS)
        runs = sum(len(s) for s in scores.seeds)
        parts.append(f"| {METHOD_LABELS.get(method, method)} | {len(scores.tasks)} | {runs} | {cells} |")
    if any(not s.rectangular for s in sets.values()):
        parts += [
            "",
            "Tasks with different numbers of seeds: the IQM pools every run; the median, mean and optimality gap "
            "are over the tasks' means, so a task with more seeds does not weigh more.",
        ]
    return [*parts, "", f"![aggregate metrics]({figure.name})"]


def _task_sections(
    results: Sequence[dict[str, Any]],
    summaries: dict[str, dict[str, MethodSummary]],
    iqm: dict[str, dict[str, Interval]] | None = None,
) -> list[str]:
    parts: list[str] = []
    for task, by_method in summaries.items():
        runs = [r for r in results if labels(r)[0] == task]
        steps = max(s.steps for s in by_method.values())
        spec = runs[0]["spec"]
        parts += [
            "",
            f"## {task}",
            "",
            f"{steps:,} environment steps per run ({spec['algo'].upper()}), {spec['n_trajectories']} expert trajectories"
            + (f" subsampled every {spec['subsample']}" if spec["subsample"] > 1 else " (full)")
            + f" ({runs[0]['demo_pairs']} pairs)"
            + ("; crash flag in the observation (the paper's numbers are without it)" if spec.get("crash_flag") else "")
            + ("; the reward sees the sampled actions, unclipped (raw_actions)" if spec.get("raw_actions") else "")
            + _schedule(spec)
            + "; environment return, deterministic policies.",
            "",
            markdown_table(task, by_method, results, None if iqm is None else iqm.get(task, {})),
        ]
    return parts


def _schedule(spec: dict[str, Any]) -> str:
    """:return: the two settings where the defaults depart from the paper, as the run had them"""
    if spec.get("algo") in ("sac", "td3"):
        every = spec.get("disc_every", 1)
        steps = (
            "one gradient step per environment step (DAC's schedule)"
            if every == 1
            else f"one gradient step every {every} environment steps"
        )
        return f"; discriminator: {steps}, no cloned start"
    rollouts = spec.get("disc_rollouts", 1)
    steps = "one gradient step (the paper's)" if rollouts == 1 else f"{rollouts} gradient steps"
    cloned = f"; policy cloned first ({spec['bc_init']} steps)" if spec.get("bc_init") else "; no cloned start"
    pulled = f", {spec['bc_reg']} cloning steps after each policy update" if spec.get("bc_reg") else ""
    return f"; discriminator: {steps} every {spec['n_g']} iterations" + cloned + pulled


def _variant_section(summaries: dict[str, dict[str, MethodSummary]]) -> list[str]:
    by_variant = variant_table(summaries)
    if by_variant is None:
        return []
    return [
        "",
        "## LunarLander variants (the paper's Table 2)",
        "",
        "Best seed, best checkpoint, next to the paper's best of 5 seeds; always evaluated on the default environment.",
        "",
        by_variant,
        "",
        "Mean over seeds of the best checkpoints:",
        "",
        variant_table(summaries, "seeds_best") or "",
    ]


def _episodes_section(results: Sequence[dict[str, Any]], figure: Path) -> list[str]:
    episodes = training_episodes(results)
    if not episodes:
        return []
    plot_episode_lengths(results, figure)
    parts = [
        "## Training episodes",
        "",
        "Mean length and return of the training episodes over the last quarter of each run (SB3's `rollout/ep_len_mean`, "
        "`rollout/ep_rew_mean`: the environment the agent trains on, its own reward), mean ± std over seeds. "
        "Episodes much longer than the expert's are the mark of survival bias.",
        "",
        "| task | method | episode length | training return | expert's episode length (median) |",
        "|---|---|---|---|---|",
    ]
    for task, by_method in episodes.items():
        expert = expert_episode_length(next(r for r in results if labels(r)[0] == task))
        for method in (m for m in METHOD_ORDER if m in by_method):
            length, spread, ret = by_method[method]
            parts.append(
                f"| {task} | {METHOD_LABELS[method]} | {length:.0f} ± {spread:.0f} "
                f"| {ret:.1f} | {'-' if expert is None else f'{expert:.0f}'} |"
            )
    return [*parts, "", f"![training episode lengths]({figure.name})", ""]


def _goal_section(results: Sequence[dict[str, Any]], figure: Path) -> list[str]:
    at_goal = goal_rewards(results)
    if not at_goal:
        return []
    from sb3_sail.experiments.goal_states import LUNAR_LANDER_ACTIONS

    plot_goal_rewards(at_goal, figure)
    parts = [
        "## Learned reward at LunarLander's goal states",
        "",
        "Mean learned reward of each action over the expert's goal states (both legs down, expert action no-op), "
        "from each method's reward model at its best seed's best policy (the paper's Fig. 3b).",
        "",
        "| task | method | " + " | ".join(LUNAR_LANDER_ACTIONS) + " |",
        "|---|---|" + "---|" * len(LUNAR_LANDER_ACTIONS),
    ]
    for task, by_method in sorted(at_goal.items()):
        for method in (m for m in METHOD_ORDER if m in by_method):
            parts.append(f"| {task} | {METHOD_LABELS[method]} | " + " | ".join(f"{v:.3f}" for v in by_method[method]) + " |")
    return [*parts, "", f"![learned reward at goal states]({figure.name})", ""]


def _expected_runs(root: Path) -> int | None:
    grid = root / "grid.json"
    return len(read_json(grid)) if grid.exists() else None
