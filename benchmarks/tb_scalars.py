"""
A run's TensorBoard scalars as a Markdown table: the chosen tags at (about) the chosen steps,
the last value logged at or before each step. For diagnoses written down in the results pages.

    python benchmarks/tb_scalars.py runs/offpolicy_nogp/Hopper-v4/gail+as/seed_0 --steps 10000 15000 30000 \
        --tags sail/reward_mean sail/disc_acc_agent sail/disc_acc_expert train/ent_coef rollout/ep_len_mean
"""

from __future__ import annotations

import argparse
from pathlib import Path

from tensorboard.backend.event_processing.event_accumulator import EventAccumulator


def scalars(run: Path, tags: list[str], steps: list[int]) -> list[list[str]]:
    """:return: one row per step: the step, then each tag's last value at or before it ("-" before the first)"""
    files = sorted(run.glob("tb/*/events.out.tfevents.*"))
    if not files:
        raise SystemExit(f"{run}: no TensorBoard events under tb/.")
    series: dict[str, list[tuple[int, float]]] = {tag: [] for tag in tags}
    for path in files:  # a resumed run writes a new file per attempt
        events = EventAccumulator(str(path))
        events.Reload()
        for tag in tags:
            if tag in events.Tags()["scalars"]:
                series[tag] += [(e.step, e.value) for e in events.Scalars(tag)]
    rows = []
    for step in steps:
        row = [str(step)]
        for tag in tags:
            before = [value for at, value in sorted(series[tag]) if at <= step]
            row.append(f"{before[-1]:.3g}" if before else "-")
        rows.append(row)
    return rows


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("runs", type=Path, nargs="+", help="run folders (with tb/)")
    parser.add_argument("--tags", nargs="+", required=True)
    parser.add_argument("--steps", type=int, nargs="+", required=True)
    args = parser.parse_args()
    for run in args.runs:
        print(f"{run}:\n")
        print("| step | " + " | ".join(args.tags) + " |")
        print("|---|" + "---|" * len(args.tags))
        for row in scalars(run, args.tags, args.steps):
            print("| " + " | ".join(row) + " |")
        print()


if __name__ == "__main__":
    main()
