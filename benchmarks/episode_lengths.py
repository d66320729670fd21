"""
Survival bias at a glance: the training episodes' mean length (SB3's ``rollout/ep_len_mean``,
on the environment the agent trains on) over the last quarter of each finished run of a
benchmark, next to the expert's episode length. An agent that hovers instead of landing has
long episodes.

    python benchmarks/episode_lengths.py runs/bench-lunar --demos sb3_sail/data/demos/LunarLander.npz

Runs made before the runner recorded ``train_episodes`` in ``result.json`` have it only in
their TensorBoard logs (``tb/``, which are not archived); ``--write`` copies it from there into
``result.json``, so that ``sb3-sail report`` shows it. The numbers are the same ones: the
runner's record is SB3's ``rollout/ep_len_mean`` and ``rollout/ep_rew_mean`` at each rollout.
``--tb-from`` reads the logs from the folder where the benchmark ran, to fill an archived copy:

    python benchmarks/episode_lengths.py benchmarks/runs/lunar_lander --tb-from runs/bench-lunar --write
"""

from __future__ import annotations

import argparse
import json
import os
from pathlib import Path

import numpy as np
from tensorboard.backend.event_processing.event_accumulator import EventAccumulator

from sb3_sail import load_demos
from sb3_sail.experiments.checkpoint import atomic_json


def logged_scalars(run: Path, tags: list[str]) -> dict[str, dict[int, float]]:
    """:return: ``{tag: {step: value}}`` from the run's TensorBoard logs (the last value per step, across resumes)"""
    series: dict[str, dict[int, float]] = {tag: {} for tag in tags}
    for file in sorted((run / "tb").glob("*/events.out.tfevents.*"), key=os.path.getmtime):
        events = EventAccumulator(str(file))
        events.Reload()
        for tag, values in series.items():
            if tag in events.Tags()["scalars"]:
                values.update({e.step: e.value for e in events.Scalars(tag)})
    return series


def logged_episodes(run: Path) -> list[list[float]]:
    """:return: ``[steps, ep_len_mean, ep_rew_mean]`` rows of the run's TensorBoard log"""
    lengths, returns = logged_scalars(run, ["rollout/ep_len_mean", "rollout/ep_rew_mean"]).values()
    return [[step, lengths[step], returns[step]] for step in sorted(lengths) if step in returns]


def last_quarter(values: dict[int, float]) -> float | None:
    """:return: the mean of ``{step: value}`` over the last quarter of the steps, None if there are none"""
    if not values:
        return None
    steps, data = np.array(sorted(values.items())).T
    return float(data[steps >= 0.75 * steps.max()].mean())


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("root", type=Path)
    parser.add_argument("--demos", type=Path, help="the expert's demonstrations (for its episode length)")
    parser.add_argument("--tb-from", type=Path, help="read the TensorBoard logs from this benchmark folder (default: ROOT)")
    parser.add_argument(
        "--write", action="store_true", help="store the logged episodes as train_episodes in result.json where it is missing"
    )
    args = parser.parse_args()
    if args.demos:
        demos = load_demos(args.demos)
        print(
            f"expert: episode length mean {demos.lengths.mean():.0f}, median "
            f"{np.median(demos.lengths):.0f} ({demos.n_trajectories} episodes)"
        )
    for result_file in sorted(args.root.glob("**/result.json")):  # finished runs only
        run = result_file.parent
        name = run.relative_to(args.root)
        result = json.loads(result_file.read_text())
        rows = result.get("train_episodes") or logged_episodes((args.tb_from or args.root) / name)
        if not rows:
            continue
        print(
            f"{name}: mean training episode length over the last quarter {last_quarter({int(r[0]): r[1] for r in rows}):.0f}"
        )
        if args.write and "train_episodes" not in result:
            atomic_json(result_file, {**result, "train_episodes": rows})


if __name__ == "__main__":
    main()
