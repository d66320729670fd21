"""
The report's figures: training curves (the paper's Fig. 2) from ``curves.csv`` rows, and, where
the run folders are at hand, return histograms (its Fig. 3a) and training-episode lengths.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from sb3_sail.data import SHIPPED_PREFIX, shipped_demos
from sb3_sail.experiments.spec import RunSpec, run_settings
from sb3_sail.experiments.study import METHOD_LABELS, METHOD_ORDER, row_label, run_label
from sb3_sail.experiments.tables import MethodSummary

__all__ = [
    "expert_episode_length",
    "figure",
    "plot_curves",
    "plot_episode_lengths",
    "plot_histograms",
    "save_figure",
    "training_episodes",
]


def figure(n_panels: int, size: tuple[float, float] = (4.5, 3.4)) -> tuple[Any, np.ndarray]:
    """:return: a matplotlib figure of ``n_panels`` side by side and its axes; an ``ImportError`` naming the extra"""
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError as error:
        raise ImportError('Plots need matplotlib: pip install "sb3-sail[plots]"') from error
    fig, axes = plt.subplots(1, n_panels, figsize=(size[0] * n_panels, size[1]), squeeze=False)
    return fig, axes[0]


def save_figure(fig: Any, axes: np.ndarray, path: str | Path) -> Path:
    """Save and close ``fig`` (a report of many tasks must not keep every figure open); :return: the path"""
    import matplotlib.pyplot as plt

    axes[-1].legend(fontsize=7, loc="best")
    fig.tight_layout()
    path = Path(path)
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def _on_common_steps(curves: Sequence[np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
    """Each seed's ``(step, value)`` rows on the first seed's steps (they coincide when the specs do)."""
    steps = curves[0][:, 0]
    return steps, np.array([np.interp(steps, c[:, 0], c[:, 1]) for c in curves])


def _band(ax: Any, curves: Sequence[np.ndarray], color: str, style: str, label: str) -> None:
    steps, values = _on_common_steps(curves)
    mean, std = values.mean(axis=0), values.std(axis=0)
    ax.plot(steps, mean, color=color, ls=style, label=label)
    ax.fill_between(steps, mean - std, mean + std, color=color, alpha=0.2)


def plot_curves(
    summaries: Mapping[str, Mapping[str, MethodSummary]], curves: Sequence[Mapping[str, Any]], path: str | Path
) -> Path:
    """
    Per task, the evaluation return (deterministic, on the environment's reward) against
    environment steps, mean ± std over seeds per method; BC (no environment steps) and the
    expert as horizontal lines.

    :param summaries: from :func:`~sb3_sail.experiments.tables.summarize`
    :param curves: ``curves.csv`` rows
    """
    by_run: dict[tuple[Any, ...], list[tuple[int, float]]] = {}
    for row in curves:
        key = (row_label(row), row["method"], row["algo"], int(row["seed"]))
        by_run.setdefault(key, []).append((int(row["step"]), float(row["eval_mean"])))
    fig, axes = figure(len(summaries))
    for ax, (task, by_method) in zip(axes, summaries.items(), strict=True):
        for i, (label, s) in enumerate(by_method.items()):
            color, style = f"C{i % 10}", "--" if s.method.endswith("+as") else "-"
            if s.method == "bc":
                ax.axhline(s.seeds_final[0], color=color, ls="--", lw=1, label=f"{label} (final)")
                continue
            runs = [np.array(sorted(by_run[(task, s.method, s.algo, seed)])) for seed in s.seeds]
            runs = [r for r in runs if len(r)]
            if runs:
                _band(ax, runs, color, style, f"{label} ({len(runs)} seeds)")
        expert = next(iter(by_method.values())).expert
        if expert is not None:
            ax.axhline(expert, color="k", ls=":", lw=1, label="expert")
        ax.set_title(task)
        ax.set_xlabel("environment steps")
        ax.set_ylabel("return (evaluation)")
        ax.grid(alpha=0.3)
    return save_figure(fig, axes, path)


def _run_label(result: Mapping[str, Any]) -> tuple[str, str, int]:
    spec = RunSpec.from_dict(result["spec"], installed=False)
    return run_label(result), spec.method_label, spec.seed


def plot_histograms(
    summaries: Mapping[str, Mapping[str, MethodSummary]], results: Sequence[Mapping[str, Any]], path: str | Path
) -> Path:
    """
    Histograms of the final evaluation returns of each method's best seed's best policy, one
    panel per task, as the paper's Fig. 3a (crashes show up as a second mode). Needs the run folders' results.
    """
    by_run = {_run_label(r): r for r in results}
    fig, axes = figure(len(summaries))
    for ax, (task, by_method) in zip(axes, summaries.items(), strict=True):
        tops = {label: by_run[(task, s.method, s.best_seed)]["best"]["returns"] for label, s in by_method.items()}
        every = [ret for returns in tops.values() for ret in returns]
        bins = np.linspace(min(every), max(every), 26)
        for i, (label, returns) in enumerate(tops.items()):
            ax.hist(returns, bins=bins, histtype="step", lw=1.5, color=f"C{i % 10}", label=label)
        expert = next(iter(by_method.values())).expert
        if expert is not None:
            ax.axvline(expert, color="k", ls=":", lw=1, label="expert mean")
        ax.set_title(f"{task}: best policy, {len(every) // max(len(tops), 1)} runs")
        ax.set_xlabel("return")
        ax.set_ylabel("episodes")
    return save_figure(fig, axes, path)


def _episode_rows(result: Mapping[str, Any]) -> np.ndarray:
    return np.array(result.get("train_episodes") or [], dtype=float).reshape(-1, 3)


def training_episodes(
    results: Sequence[Mapping[str, Any]], last: float = 0.25
) -> dict[str, dict[str, tuple[float, float, float]]]:
    """
    Survival bias at a glance: per task and method, the training episodes' mean length over
    the last ``last`` of each run (SB3's ``rollout/ep_len_mean``), then mean and std over seeds,
    and the mean training return (the training environment's own reward, e.g. the variant's).

    :return: ``{task: {method: (length mean, length std over seeds, return mean)}}`` for the
        methods whose runs recorded training episodes
    """
    groups: dict[tuple[str, str], list[tuple[float, float]]] = {}
    for result in results:
        rows = _episode_rows(result)
        if len(rows):
            tail = rows[rows[:, 0] >= (1 - last) * rows[:, 0].max()]
            task, method, _ = _run_label(result)
            groups.setdefault((task, method), []).append((float(tail[:, 1].mean()), float(tail[:, 2].mean())))
    out: dict[str, dict[str, tuple[float, float, float]]] = {}
    for (task, method), seeds in sorted(groups.items()):
        lengths, returns = np.array(seeds).T
        out.setdefault(task, {})[method] = (float(lengths.mean()), float(lengths.std()), float(returns.mean()))
    return out


def expert_episode_length(result: Mapping[str, Any]) -> float | None:
    """
    :return: the median length of the expert's episodes in the run's demonstrations file, if it is there and not
        stored subsampled
    """
    from sb3_sail.demos.demonstrations import load_demos
    from sb3_sail.experiments.run_demos import demos_source

    source = demos_source(run_settings(result["spec"])["demos"])
    if source.startswith(SHIPPED_PREFIX):
        source = str(shipped_demos(source))
    path = Path(source)
    if not path.exists():
        return None
    demos = load_demos(path)
    if int(demos.metadata.get("subsample_every", 1)) > 1:
        return None
    return float(np.median(demos.lengths))


def plot_episode_lengths(results: Sequence[Mapping[str, Any]], path: str | Path) -> Path:
    """Per task, the training episodes' mean length against environment steps, mean ± std over seeds per method."""
    recorded = [r for r in results if len(_episode_rows(r))]
    tasks = sorted({_run_label(r)[0] for r in recorded})
    fig, axes = figure(len(tasks))
    for ax, task in zip(axes, tasks, strict=True):
        runs = [r for r in recorded if _run_label(r)[0] == task]
        for i, method in enumerate(METHOD_ORDER):
            group = [_episode_rows(r)[:, :2] for r in runs if _run_label(r)[1] == method]
            if group:
                style = "--" if method.endswith("+as") else "-"
                _band(ax, group, f"C{i % 10}", style, f"{METHOD_LABELS[method]} ({len(group)} seeds)")
        expert = expert_episode_length(runs[0])
        if expert is not None:
            ax.axhline(expert, color="k", ls=":", lw=1, label="expert (median)")
        ax.set_title(f"{task}: training episodes")
        ax.set_xlabel("environment steps")
        ax.set_ylabel("episode length (last 100)")
        ax.grid(alpha=0.3)
    return save_figure(fig, axes, path)
