"""
The LunarLander sections of a report: the paper's Table 2 (one column per variant) and the
learned reward at the expert's goal states (its Fig. 3b).

The goal-state rewards are computed from the reward models in run folders and kept in the
study as data, ``goal_rewards.csv`` (task, method, seed, action, reward), so that a report made
from the study alone draws them again.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from sb3_sail.experiments.figures import figure, save_figure
from sb3_sail.experiments.spec import RunSpec, run_settings
from sb3_sail.experiments.study import run_label
from sb3_sail.experiments.tables import METHOD_LABELS, METHOD_ORDER, PAPER_RESULTS, MethodSummary

__all__ = [
    "GOAL_REWARDS",
    "goal_rewards",
    "goal_section",
    "plot_goal_rewards",
    "read_goal_rewards",
    "variant_section",
    "variant_table",
    "write_goal_rewards",
]

#: the study's file of the learned reward at the goal states
GOAL_REWARDS = "goal_rewards.csv"
#: ``{task: {method: (seed of the run, mean reward of each action)}}``
GoalRewards = dict[str, dict[str, tuple[int, list[float]]]]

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


def goal_rewards(summaries: Mapping[str, Mapping[str, MethodSummary]], results: Sequence[Mapping[str, Any]]) -> GoalRewards:
    """
    The paper's Fig. 3b data: for each LunarLander task and learned-reward method, the mean
    reward of each action at the expert's goal states, from the reward model snapshot at the
    best seed's best policy (``best/reward.pt`` in its run folder).
    """
    from sb3_sail.demos.demonstrations import load_demos
    from sb3_sail.experiments.goal_states import goal_state_rewards
    from sb3_sail.experiments.run_demos import demos_source
    from sb3_sail.rewards.model import SAILReward

    by_run = {}
    for result in results:
        spec = RunSpec.from_dict(result["spec"], installed=False)
        by_run[(run_label(result), spec.method_label, spec.seed)] = result
    out: GoalRewards = {}
    for task, by_method in summaries.items():
        if not task.startswith("LunarLander"):
            continue
        for s in by_method.values():
            top = by_run.get((task, s.method, s.best_seed))
            if top is None or s.method == "bc":
                continue
            snapshot = Path(top.get("folder", "")) / "best" / "reward.pt"
            if not snapshot.exists():
                continue  # no reward model kept
            try:
                demos = load_demos(demos_source(run_settings(top["spec"])["demos"]))
            except (FileNotFoundError, ValueError):
                continue  # the demonstrations are elsewhere (report from the repository root)
            rewards = goal_state_rewards(SAILReward.load(snapshot), demos).tolist()
            out.setdefault(task, {})[s.method] = (int(s.best_seed), rewards)
    return out


def write_goal_rewards(data: GoalRewards, folder: Path) -> None:
    """Write ``data`` into ``folder``'s ``goal_rewards.csv``, keeping its tasks and methods that ``data`` lacks."""
    import csv
    import io

    from sb3_sail.experiments.checkpoint import atomic_text
    from sb3_sail.experiments.goal_states import LUNAR_LANDER_ACTIONS

    merged = read_goal_rewards(folder)
    for task, by_method in data.items():
        merged.setdefault(task, {}).update(by_method)
    text = io.StringIO()
    writer = csv.writer(text, lineterminator="\n")
    writer.writerow(["task", "method", "seed", "action", "reward"])
    for task, by_method in sorted(merged.items()):
        for method in sorted(by_method, key=lambda m: METHOD_ORDER.index(m) if m in METHOD_ORDER else len(METHOD_ORDER)):
            seed, rewards = by_method[method]
            for action, reward in zip(LUNAR_LANDER_ACTIONS, rewards, strict=True):
                writer.writerow([task, method, seed, action, repr(float(reward))])
    atomic_text(Path(folder) / GOAL_REWARDS, text.getvalue())


def read_goal_rewards(folder: Path) -> GoalRewards:
    """:return: ``folder``'s ``goal_rewards.csv`` (empty without one), each method's rewards in the actions' order"""
    import csv

    from sb3_sail.experiments.goal_states import LUNAR_LANDER_ACTIONS

    path = Path(folder) / GOAL_REWARDS
    if not path.is_file():
        return {}
    cells: dict[tuple[str, str], tuple[int, dict[str, float]]] = {}
    with path.open(newline="") as file:
        for row in csv.DictReader(file):
            seed, values = cells.setdefault((row["task"], row["method"]), (int(row["seed"]), {}))
            values[row["action"]] = float(row["reward"])
    out: GoalRewards = {}
    for (task, method), (seed, values) in cells.items():
        missing = set(LUNAR_LANDER_ACTIONS) - set(values)
        if missing:
            raise ValueError(f"{path}: {task} {method} has no reward for {', '.join(sorted(missing))}.")
        out.setdefault(task, {})[method] = (seed, [values[a] for a in LUNAR_LANDER_ACTIONS])
    return out


def plot_goal_rewards(data: GoalRewards, path: str | Path) -> Path:
    """Grouped bars, one panel per LunarLander task: the mean learned reward of each action at goal states."""
    from sb3_sail.experiments.goal_states import LUNAR_LANDER_ACTIONS

    fig, axes = figure(len(data))
    for ax, (task, by_method) in zip(axes, sorted(data.items()), strict=True):
        methods = [m for m in METHOD_ORDER if m in by_method]
        width = 0.8 / len(methods)
        for i, method in enumerate(methods):
            x = np.arange(len(LUNAR_LANDER_ACTIONS)) + (i - (len(methods) - 1) / 2) * width
            ax.bar(x, by_method[method][1], width, color=f"C{METHOD_ORDER.index(method) % 10}", label=METHOD_LABELS[method])
        ax.set_xticks(np.arange(len(LUNAR_LANDER_ACTIONS)), LUNAR_LANDER_ACTIONS, fontsize=8)
        ax.set_title(f"{task}: learned reward at goal states")
        ax.set_ylabel("mean reward")
    return save_figure(fig, axes, path)


def goal_section(at_goal: GoalRewards, figure_path: Path) -> list[str]:
    """:return: the report's lines for the learned reward at goal states (:func:`goal_rewards`); none without data"""
    from sb3_sail.experiments.goal_states import LUNAR_LANDER_ACTIONS

    if not at_goal:
        return []
    plot_goal_rewards(at_goal, figure_path)
    parts = [
        "",
        "## Learned reward at LunarLander's goal states",
        "",
        "Mean learned reward of each action over the expert's goal states (both legs down, expert action no-op), "
        f"from each method's reward model at its best seed's best policy (the paper's Fig. 3b; data: `{GOAL_REWARDS}`).",
        "",
        "| task | method | seed | " + " | ".join(LUNAR_LANDER_ACTIONS) + " |",
        "|---|---|---|" + "---|" * len(LUNAR_LANDER_ACTIONS),
    ]
    for task, by_method in sorted(at_goal.items()):
        for method in (m for m in METHOD_ORDER if m in by_method):
            seed, rewards = by_method[method]
            parts.append(f"| {task} | {METHOD_LABELS[method]} | {seed} | " + " | ".join(f"{v:.3f}" for v in rewards) + " |")
    return [*parts, "", f"![learned reward at goal states]({figure_path.name})"]
