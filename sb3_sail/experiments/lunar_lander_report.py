"""
The LunarLander sections of a report: the paper's Table 2 (one column per variant) and the
learned reward at the expert's goal states (its Fig. 3b).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from sb3_sail.experiments.figures import figure, save_figure
from sb3_sail.experiments.spec import RunSpec
from sb3_sail.experiments.study import run_label
from sb3_sail.experiments.tables import METHOD_LABELS, METHOD_ORDER, PAPER_RESULTS, MethodSummary

__all__ = ["goal_rewards", "goal_section", "plot_goal_rewards", "variant_section", "variant_table"]

VARIANT_COLUMNS = {
    "default": "LunarLander",
    "goal-terminal": "LunarLander-goal-terminal",
    "no-terminal": "LunarLander-no-terminal",
}


def _pm(pair: tuple[float, float]) -> str:
    return f"{pair[0]:.1f} ± {pair[1]:.1f}"


def variant_table(summaries: Mapping[str, Mapping[str, MethodSummary]], field: str = "best") -> str | None:
    """
    The paper's Table 2 layout: one row per method, one column per LunarLander variant.

    :param summaries: from :func:`~sb3_sail.experiments.tables.summarize`
    :param field: the :class:`~sb3_sail.experiments.tables.MethodSummary` numbers in the cells: ``"best"`` (best
        seed, best checkpoint; next to the paper's) or ``"seeds_best"`` (mean over seeds, best checkpoint)
    :return: the Markdown table, or None with fewer than two variants in ``summaries``
    """
    columns = {v: task for v, task in VARIANT_COLUMNS.items() if task in summaries}
    if len(columns) < 2:
        return None
    labels = [m for m in METHOD_LABELS.values() if any(m in summaries[task] for task in columns.values())]
    lines = ["| method | " + " | ".join(columns) + " |", "|---|" + "---|" * len(columns)]
    footnote = False
    for label in labels:
        method = next(m for m, name in METHOD_LABELS.items() if name == label)
        cells = []
        for task in columns.values():
            paper = PAPER_RESULTS.get(task, {}).get(method)
            summary, mark = summaries[task].get(label), ""
            if summary is None and method == "bc" and paper is not None and label in summaries.get("LunarLander", {}):
                # BC never steps the environment: a variant's policy is the default's. Shown only
                # where the paper has a BC number (no-terminal), as its Table 2 does.
                summary, mark, footnote = summaries["LunarLander"][label], " †", True
            ours = _pm(getattr(summary, field)) + mark if summary is not None else "-"
            cells.append(ours + (f" · paper {_pm(paper)}" if paper is not None and field == "best" else ""))
        lines.append(f"| {label} | " + " | ".join(cells) + " |")
    if footnote:
        lines += ["", "† BC never steps the environment, so its policy is the default variant's."]
    return "\n".join(lines)


def variant_section(summaries: Mapping[str, Mapping[str, MethodSummary]]) -> list[str]:
    """:return: the report's lines for the paper's Table 2, none with fewer than two variants"""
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


def goal_rewards(
    summaries: Mapping[str, Mapping[str, MethodSummary]], results: Sequence[Mapping[str, Any]]
) -> dict[str, dict[str, list[float]]]:
    """
    The paper's Fig. 3b data: for each LunarLander task and learned-reward method, the mean
    reward of each action at the expert's goal states, from the reward model snapshot at the
    best seed's best policy (``best/reward.pt`` in its run folder).
    """
    from sb3_sail.demos.demonstrations import load_demos
    from sb3_sail.experiments.goal_states import goal_state_rewards
    from sb3_sail.rewards.model import SAILReward

    by_run = {}
    for result in results:
        spec = RunSpec.from_dict(result["spec"], installed=False)
        by_run[(run_label(result), spec.method_label, spec.seed)] = result
    out: dict[str, dict[str, list[float]]] = {}
    for task, by_method in summaries.items():
        if not task.startswith("LunarLander"):
            continue
        for s in by_method.values():
            top = by_run.get((task, s.method, s.best_seed))
            if top is None or s.method == "bc":
                continue
            snapshot = Path(top.get("folder", "")) / "best" / "reward.pt"
            if not snapshot.exists() or not Path(top["spec"]["demos"]).exists():
                continue  # no reward model, or the demonstrations are elsewhere (report from the repository root)
            demos = load_demos(top["spec"]["demos"])
            out.setdefault(task, {})[s.method] = goal_state_rewards(SAILReward.load(snapshot), demos).tolist()
    return out


def plot_goal_rewards(data: Mapping[str, Mapping[str, Sequence[float]]], path: str | Path) -> Path:
    """Grouped bars, one panel per LunarLander task: the mean learned reward of each action at goal states."""
    from sb3_sail.experiments.goal_states import LUNAR_LANDER_ACTIONS

    fig, axes = figure(len(data))
    for ax, (task, by_method) in zip(axes, sorted(data.items()), strict=True):
        methods = [m for m in METHOD_ORDER if m in by_method]
        width = 0.8 / len(methods)
        for i, method in enumerate(methods):
            x = np.arange(len(LUNAR_LANDER_ACTIONS)) + (i - (len(methods) - 1) / 2) * width
            ax.bar(x, by_method[method], width, color=f"C{METHOD_ORDER.index(method) % 10}", label=METHOD_LABELS[method])
        ax.set_xticks(np.arange(len(LUNAR_LANDER_ACTIONS)), LUNAR_LANDER_ACTIONS, fontsize=8)
        ax.set_title(f"{task}: learned reward at goal states")
        ax.set_ylabel("mean reward")
    return save_figure(fig, axes, path)


def goal_section(
    summaries: Mapping[str, Mapping[str, MethodSummary]], results: Sequence[Mapping[str, Any]], figure_path: Path
) -> list[str]:
    """:return: the report's lines for the learned reward at goal states; none without reward snapshots"""
    from sb3_sail.experiments.goal_states import LUNAR_LANDER_ACTIONS

    at_goal = goal_rewards(summaries, results)
    if not at_goal:
        return []
    plot_goal_rewards(at_goal, figure_path)
    parts = [
        "",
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
    return [*parts, "", f"![learned reward at goal states]({figure_path.name})"]
