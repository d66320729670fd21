"""
Print the Markdown table of the shipped experts from the metadata of ``sb3_sail/data/demos/``:
each expert's return (mean ± std over its evaluation episodes) next to the paper's expert and
rl-baselines3-zoo's published TRPO agent.

    python examples/expert_table.py > docs/experts.md
"""

from __future__ import annotations

import argparse
from pathlib import Path

from sb3_sail import load_demos
from sb3_sail.data import shipped_demos, shipped_names

# The paper's appendix table (its experts ran on gym's -v2 MuJoCo tasks; LunarLander: 10 human landings).
PAPER_EXPERT = {
    "Hopper": "3777.8 ± 3.8",
    "Reacher": "-3.7 ± 1.4",
    "HalfCheetah": "4159.8 ± 93.1",
    "Walker2d": "5505.8 ± 81.4",
    "Ant": "4821.0 ± 107.4",
    "Humanoid": "10413.1 ± 47.0",
    "LunarLander": "253.58 ± 31.27",
}
# rl-baselines3-zoo benchmark.md, TRPO, deterministic, on the -v3 tasks (no TRPO entry for Reacher, Humanoid).
ZOO_TRPO = {
    "Hopper": "3618.4 ± 356.8 (1M, -v3)",
    "HalfCheetah": "1785.5 ± 68.7 (1M, -v3)",
    "Walker2d": "4933.1 ± 1452.5 (1M, -v3)",
    "Ant": "4982.3 ± 663.8 (1M, -v3)",
    "LunarLander": "133.2 ± 112.2 (200k, -v2)",
}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--demos", type=Path, default=None, help="a folder of .npz files (default: the shipped ones)")
    args = parser.parse_args()
    print(
        "| demonstrations | expert | training budget | actions | expert return (ours, deterministic) "
        "| paper's expert | zoo TRPO (published) | trajectories, pairs shipped |"
    )
    print("|---|---|---|---|---|---|---|---|")
    if args.demos is None:
        files = {f"shipped:{name}": shipped_demos(name) for name in shipped_names()}
    else:
        files = {path.relative_to(args.demos).as_posix(): path for path in sorted(args.demos.glob("**/*.npz"))}
    for name, path in files.items():
        demos = load_demos(path)
        meta = demos.metadata
        task = meta["env_id"].split("-")[0]
        budget = meta.get("expert_budget", "none (scripted)")
        ours = f"{meta['expert_return_mean']:.1f} ± {meta['expert_return_std']:.1f} ({meta['expert_eval_episodes']} ep.)"
        if demos.terminal.any() and "expert_episode_length_mean" in meta and not task.startswith("LunarLander"):
            ours += f", falls after {meta['expert_episode_length_mean']:.0f} steps on average"
        stored = f"{meta['n_episodes']}, {sum(demos.lengths)}"
        if meta.get("subsample_every", 1) > 1:
            stored += f" (every {meta['subsample_every']}th pair)"
        actions = "as the policy produced them" if "unclipped" in meta.get("actions", "") else "as executed"
        if demos.acts.dtype.kind in "iu" or task.startswith("LunarLander"):
            actions = "discrete"
        print(
            f"| {name} | {meta['expert']} | {budget} | {actions} | {ours} | {PAPER_EXPERT.get(task, '-')} | "
            f"{ZOO_TRPO.get(task, '-')} | {stored} |"
        )


if __name__ == "__main__":
    main()
