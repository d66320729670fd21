"""
Two ``sb3-sail train`` runs side by side, as a user who runs seeds in parallel would start
them: wall time with the CLI's default of one torch thread per run against torch's default
(one thread per core, ``--threads 0``), and each setting alone for reference.

    python benchmarks/concurrency.py --task HalfCheetah-v4 --steps 30000

Prints the seconds of each case and the ratio of the two concurrent ones.
"""

from __future__ import annotations

import argparse
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path


def run(task: str, steps: int, threads: int, copies: int, root: Path) -> float:
    """:return: wall seconds until ``copies`` runs started together have all finished"""
    start = time.perf_counter()
    procs = [
        subprocess.Popen(
            [
                sys.executable,
                "-m",
                "sb3_sail",
                "train",
                "--task",
                task,
                "--method",
                "sail-b",
                "--seed",
                str(i),
                "--steps",
                str(steps),
                "--threads",
                str(threads),
                "--no-progress",
                "--out",
                str(root / f"t{threads}-c{copies}-{i}"),
                "--set",
                "final_episodes=1",
                "eval_episodes=1",
            ],
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,  # MuJoCo's and gymnasium's warnings, once per run
        )
        for i in range(copies)
    ]
    if any(p.wait() != 0 for p in procs):
        raise RuntimeError("a run failed")
    return time.perf_counter() - start


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--task", default="HalfCheetah-v4")
    parser.add_argument("--steps", type=int, default=30_000)
    args = parser.parse_args()
    root = Path(tempfile.mkdtemp(prefix="sb3-sail-concurrency-"))
    try:
        seconds = {}
        for threads, copies in ((1, 1), (0, 1), (1, 2), (0, 2)):
            seconds[threads, copies] = run(args.task, args.steps, threads, copies, root)
            label = "1 thread" if threads == 1 else "torch's default threads"
            print(f"{copies} run(s) at once, {label}: {seconds[threads, copies]:.1f} s", flush=True)
        print(
            f"two at once: torch's default threads take {seconds[0, 2] / seconds[1, 2]:.2f}x the wall time of one thread each"
        )
    finally:
        shutil.rmtree(root)


if __name__ == "__main__":
    main()
