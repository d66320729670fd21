"""
The README's first command on several seeds: ``python examples/lunar_lander.py --seed S`` with
its defaults, one run after another (each uses the machine's cores), and the table the README
shows, written atomically; a seed already in the output file is not run again, so a stopped
job started again goes on where it was.

    python benchmarks/lunar_lander_example.py --seeds 0 1 2 --write benchmarks/results/lunar_lander_example.md
"""

from __future__ import annotations

import argparse
import re
import subprocess
import sys
import time
from functools import partial
from pathlib import Path

from sb3_sail.experiments.checkpoint import atomic_text, run_missing

EXAMPLE = Path(__file__).parent.parent / "examples" / "lunar_lander.py"


def run(seed: int, extra: list[str]) -> dict[str, float | str]:
    """:return: the example's figures for one seed: method, return mean and std, landed share, wall seconds"""
    start = time.monotonic()
    out = subprocess.run(
        [sys.executable, str(EXAMPLE), "--seed", str(seed), "--no-progress", *extra],
        capture_output=True,
        text=True,
        check=True,
    ).stdout
    method = re.search(r"^\s*([a-z]+(?:-[a-z]+)?)\s+(-?[\d.]+) ± ([\d.]+)$", out, re.M)
    landed = re.search(r"landed \(return >= 200\): (\d+)%", out)
    if method is None or landed is None:
        raise RuntimeError(f"unexpected output of {EXAMPLE.name}:\n{out}")
    return {
        "method": method[1],
        "mean": float(method[2]),
        "std": float(method[3]),
        "landed": int(landed[1]) / 100,
        "wall_s": time.monotonic() - start,
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2])
    parser.add_argument(
        "--write", type=Path, required=True, help="the Markdown table (its JSON beside it keeps finished seeds)"
    )
    parser.add_argument("extra", nargs="*", help="more options of examples/lunar_lander.py, after --")
    args = parser.parse_args()
    done = run_missing(args.write.with_suffix(".json"), {str(seed): partial(run, seed, args.extra) for seed in args.seeds})
    extra = " ".join(args.extra)
    command = f"python benchmarks/lunar_lander_example.py --seeds {' '.join(map(str, args.seeds))} --write {args.write}"
    example = f"python examples/lunar_lander.py --seed S {extra}".strip()
    lines = [
        f"Made by `{command}{' -- ' + extra if extra else ''}`: `{example}`, "
        f"{'its defaults otherwise' if extra else 'its defaults'}, 50 deterministic episodes.",
        "",
        "| seed | method | return | episodes landed (return >= 200) | wall time |",
        "|---|---|---|---|---|",
    ]
    # tables made before 0.8 did not record the method: the example's default, SAIL-b
    lines += [
        f"| {s} | {r.get('method', 'sail-b')} | {r['mean']:.1f} ± {r['std']:.1f} | {r['landed']:.0%} | {r['wall_s']:.0f} s |"
        for s, r in sorted(done.items())
    ]
    atomic_text(args.write, "\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
