"""
What the learned reward did during training, per run of a benchmark: the means over the last
quarter of the run of the TensorBoard scalars that explain an adversarial run's outcome.

    python benchmarks/diagnostics.py runs/bench-hopper

- ``D acc agent`` / ``D acc expert``: the discriminator's accuracy on the latest agent pairs and
  on expert pairs at its updates (near 1: it separates them easily, the reward is near 0 almost
  everywhere on the agent's pairs; near 0.5: it cannot);
- ``reward``, ``r_red``: the learned reward and the support estimate on the agent's pairs;
- ``policy std``: TRPO's action standard deviation (how much the agent still explores);
- ``ep len``: the training episodes' length; then the best and final evaluation returns.

``--timeline RUN ...`` prints, for run folders, the same scalars averaged over windows of
``--every`` steps up to ``--until``, to see when a run went wrong:

    python benchmarks/diagnostics.py --timeline runs/bench-hopper/Hopper-v4/sail-b/seed_0 --until 200000

Reads the TensorBoard logs (``tb/``), so run it where the benchmark ran.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np
from episode_lengths import last_quarter, logged_scalars

COLUMNS = {
    "D acc agent": "sail/disc_acc_agent",
    "D acc expert": "sail/disc_acc_expert",
    "reward": "sail/reward_mean",
    "r_red": "sail/r_red_mean",
    "policy std": "train/std",
    "ep len": "rollout/ep_len_mean",
}


def timeline(run: Path, until: int, every: int) -> None:
    """Print the scalars of one run averaged over windows of ``every`` steps."""
    series = logged_scalars(run, list(COLUMNS.values()))
    print(f"{run}:")
    print("| steps | " + " | ".join(COLUMNS) + " |")
    print("|---" * (len(COLUMNS) + 1) + "|")
    for start in range(0, until, every):
        cells = []
        for tag in COLUMNS.values():
            values = [v for step, v in series[tag].items() if start <= step < start + every]
            cells.append(f"{np.mean(values):.3f}" if values else "-")
        print(f"| {start // 1000}k-{(start + every) // 1000}k | " + " | ".join(cells) + " |")
    print()


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("root", type=Path, nargs="?", help="a benchmark folder: one row per finished run")
    parser.add_argument("--timeline", type=Path, nargs="+", help="run folders: their scalars over time")
    parser.add_argument("--until", type=int, default=200_000)
    parser.add_argument("--every", type=int, default=20_000)
    args = parser.parse_args()
    for run in args.timeline or []:
        timeline(run, args.until, args.every)
    if args.root is None:
        return
    header = ["run", *COLUMNS, "best", "final"]
    print("| " + " | ".join(header) + " |")
    print("|---" * len(header) + "|")
    for result_file in sorted(args.root.glob("**/result.json")):
        run = result_file.parent
        result = json.loads(result_file.read_text())
        if result["spec"]["method"] == "bc":
            continue
        series = logged_scalars(run, list(COLUMNS.values()))
        cells = [last_quarter(series[tag]) for tag in COLUMNS.values()]
        text = [
            "-" if c is None else (f"{c:.0f}" if name == "ep len" else f"{c:.3f}")
            for name, c in zip(COLUMNS, cells, strict=True)
        ]
        print(
            f"| {run.relative_to(args.root)} | "
            + " | ".join(text)
            + f" | {result['best']['mean']:.1f} | {result['final']['mean']:.1f} |"
        )


if __name__ == "__main__":
    main()
