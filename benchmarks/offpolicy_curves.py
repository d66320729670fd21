"""
Issue 14's figure: the evaluation curves of off-policy runs (SAC) and of on-policy runs (TRPO)
of the same task on one plot, x in environment steps, the mean over seeds per algorithm and
method with the seeds' spread shaded, and the expert's return as a line.

    python benchmarks/offpolicy_curves.py benchmarks/runs/offpolicy benchmarks/runs/mujoco03 \
        --task Hopper-v4 --out docs/results/offpolicy/curves_vs_trpo.png
"""

from __future__ import annotations

import argparse
import json
from collections import defaultdict
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np


def curves(roots: list[Path], task: str) -> tuple[dict[str, list[np.ndarray]], float | None]:
    """:return: the curves (rows of step, mean return) of each ``algo method`` label, and the expert's return"""
    out: dict[str, list[np.ndarray]] = defaultdict(list)
    expert = None
    for root in roots:
        for path in sorted((root / task).glob("*/seed_*/result.json")):
            result = json.loads(path.read_text())
            spec = result["spec"]
            label = f"{spec['algo'].upper()} {spec['method']}{' + AS' if spec.get('absorbing') else ''}"
            out[label].append(np.array([[step, mean] for step, mean, *_ in result["curve"]]))
            expert = result["expert"]["mean"]
    return out, expert


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("roots", type=Path, nargs="+", help="benchmark folders (archived or not)")
    parser.add_argument("--task", default="Hopper-v4")
    parser.add_argument("--out", type=Path, required=True)
    parser.add_argument("--max-steps", type=float, default=None, help="cut the x axis here")
    args = parser.parse_args()
    found, expert = curves(args.roots, args.task)
    if not found:
        raise SystemExit(f"No finished {args.task} runs under {', '.join(map(str, args.roots))}.")
    fig, ax = plt.subplots(figsize=(7, 4))
    for label, runs in sorted(found.items()):
        length = min(len(run) for run in runs)  # seeds evaluated at the same steps
        steps = runs[0][:length, 0]
        returns = np.stack([run[:length, 1] for run in runs])
        line = ax.plot(steps, returns.mean(0), label=f"{label} ({len(runs)} seed{'s' * (len(runs) > 1)})")[0]
        if len(runs) > 1:
            ax.fill_between(steps, returns.min(0), returns.max(0), color=line.get_color(), alpha=0.2)
    if expert is not None:
        ax.axhline(expert, color="k", ls="--", lw=1, label="expert")
    if args.max_steps:
        ax.set_xlim(0, args.max_steps)
    ax.set_xlabel("environment steps")
    ax.set_ylabel("evaluation return")
    ax.set_title(f"{args.task}: off-policy against on-policy (shaded: the seeds' range)")
    ax.legend(fontsize=8)
    args.out.parent.mkdir(parents=True, exist_ok=True)
    fig.tight_layout()
    fig.savefig(args.out, dpi=120)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
