"""
Survival bias at a glance: the training episodes' mean length (SB3's ``rollout/ep_len_mean``,
on the environment the agent trains on) over the last quarter of each run of a benchmark,
next to the expert's episode length. An agent that hovers instead of landing has long
episodes.

    python benchmarks/episode_lengths.py runs/bench-lunar --demos examples/demos/LunarLander.npz

Reads the TensorBoard logs of the run folders (``tb/``), so run it where the benchmark ran.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np
from tensorboard.backend.event_processing.event_accumulator import EventAccumulator

from sb3_sail import load_demos


def last_quarter_mean(run: Path, tag: str = "rollout/ep_len_mean") -> float | None:
    """:return: the mean of ``tag`` over the last quarter of the run's logged steps, ``None`` without a log"""
    files = sorted((run / "tb").glob("*/events.out.tfevents.*"))
    if not files:
        return None
    values = []
    for file in files:
        events = EventAccumulator(str(file))
        events.Reload()
        if tag in events.Tags()["scalars"]:
            values += [(e.step, e.value) for e in events.Scalars(tag)]
    if not values:
        return None
    steps, lengths = np.array(values).T
    return float(lengths[steps >= 0.75 * steps.max()].mean())


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("root", type=Path)
    parser.add_argument("--demos", type=Path, required=True, help="the expert's demonstrations (for its episode length)")
    args = parser.parse_args()
    demos = load_demos(args.demos)
    print(f"expert: episode length mean {demos.lengths.mean():.0f}, median {np.median(demos.lengths):.0f} ({demos.n_trajectories} episodes)")
    for run in sorted(p.parent for p in args.root.glob("**/result.json")):  # finished runs only
        length = last_quarter_mean(run)
        if length is not None:
            print(f"{run.relative_to(args.root)}: mean training episode length over the last quarter {length:.0f}")


if __name__ == "__main__":
    main()
