"""
The per-seed table of issue 16's goal from a report's ``results.csv``: each seed's final policy
(50 deterministic episodes), the mean and standard deviation over seeds, the seeds at 0.9 of
the expert's return or more, and the mean expert-normalised score
``(final - random) / (expert - random)``.

    python benchmarks/seed_table.py docs/results/mujoco/v03/results.csv

With several files, a run in a later file replaces the run of the same task, variant, method,
algorithm and seed in an earlier one (a rerun under a newer version):

    python benchmarks/seed_table.py docs/results/mujoco/v03_tasks/results.csv docs/results/mujoco/v04/results.csv
"""

from __future__ import annotations

import argparse
import csv
from collections import defaultdict
from pathlib import Path

import numpy as np


def seed_table(rows: list[dict[str, str]], fraction: float = 0.9) -> str:
    """:return: the Markdown table, one line per (task, method) in the order of ``rows``"""
    groups: dict[tuple[str, str], list[dict[str, str]]] = defaultdict(list)
    for row in rows:
        groups[(row["task"], row["method"])].append(row)
    seeds = sorted({int(row["seed"]) for row in rows})
    header = " | ".join(f"seed {s}" for s in seeds)
    lines = [
        f"| task | method | {header} | mean over seeds | seeds at >= {fraction} of the expert | normalised |",
        "|---|---|" + "---|" * len(seeds) + "---|---|---|",
    ]
    for (task, method), runs in groups.items():
        by_seed = {int(r["seed"]): float(r["final_mean"]) for r in runs}
        finals = np.array(list(by_seed.values()))
        expert = float(runs[0]["expert_mean"])
        random = np.array([float(r["random_mean"]) for r in runs])
        normalised = (finals - random) / (expert - random)
        cells = " | ".join(f"{by_seed[s]:.1f}" if s in by_seed else "" for s in seeds)
        reached = int((finals >= fraction * expert).sum())
        lines.append(
            f"| {task} | {method} | {cells} | {finals.mean():.1f} ± {finals.std():.1f} "
            f"| {reached} of {len(finals)} | {normalised.mean():.2f} |"
        )
    return "\n".join(lines) + "\n"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("csv", type=Path, nargs="+", help="results.csv files of reports")
    parser.add_argument("--fraction", type=float, default=0.9)
    args = parser.parse_args()
    runs: dict[tuple[str, ...], dict[str, str]] = {}
    for path in args.csv:
        with path.open() as f:
            for row in csv.DictReader(f):
                key = (row["task"], row["variant"], row["method"], row["algo"], row["seed"])
                runs[key] = row  # a later file's run replaces an earlier one's, in its place
    print(seed_table(list(runs.values()), args.fraction), end="")


if __name__ == "__main__":
    main()
