"""
Print the Markdown table of the shipped experts from the metadata of ``sb3_sail/data/demos/*.npz``:
each expert's return (mean ± std over its evaluation episodes) next to the paper's expert and
rl-baselines3-zoo's published TRPO agent.

    python examples/expert_table.py > docs/experts.md
"""

from __future__ import annotations

import argparse
from pathlib import Path

from sb3_sail import load_demos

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
    parser.add_argument("--demos", type=Path, default=Path(__file__).parent / "demos")
    args = parser.parse_args()
    print(
        "| task | expert | training budget | expert return (ours, deterministic) "
        "| paper's expert | zoo TRPO (published) | trajectories, pairs shipped |"
    )
    print("|---|---|---|---|---|---|---|")
    for path in sorted(args.demos.glob("*.npz")):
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
        print(
            f"| {meta['env_id']} | {meta['expert']} | {budget} | {ours} | {PAPER_EXPERT.get(task, '-')} | "
            f"{ZOO_TRPO.get(task, '-')} | {stored} |"
        )


if __name__ == "__main__":
    main()
