"""
The support trap detector (issue 16): which runs of a screening grid fell into the trap that
catches SAIL-b on Hopper, and how many of N seeds per configuration.

    python benchmarks/trap_screen.py runs/screen/hopper_default runs/screen/hopper_gail ...

A run is **trapped** when, over the last quarter of its steps, its policy's action std is
below ``--std`` (0.2) while its evaluation return stays below ``--low`` (500): the policy
has stopped exploring before it learned to stay up. The failed Hopper runs of the 1M-step
benchmark show it by 150k steps (``benchmarks/results/hopper_early_training.md``); the runs
that reached the expert still had a std of 0.3-0.9 then. A run that is low without a
collapsed std is counted as **low** (e.g. a reward that is zero everywhere). A run above 500 whose
std is below ``--collapsed`` (0.12) is **collapsed**: it stopped exploring early, and on the 1M-step
runs of the 0.2 calibration such seeds (2 and 3, std 0.07-0.08 at 150k) ended at 718 and 435.
A run above 500 but below half the expert's return whose evaluations hardly vary (episode
returns within 1% of each other over the last quarter) is **stalled**: a deterministic policy
repeating the same episode, on Hopper standing still to the time limit (return ~1000). The table
also gives the first evaluation at half the expert's return (the escape from standing still).

Reads each finished run's ``result.json`` (the evaluation curve, the training episodes) and
its TensorBoard log (``train/std``, ``sail/r_red_mean``). ``--archive DEST`` copies the finished
runs' ``spec.json``, ``log.txt`` and ``result.json`` to ``DEST/<configuration>/...``, the logged
scalars the detector reads added to ``result.json`` as ``logged``, so the table can be made
again from the archive alone; ``--write FILE`` writes the table as Markdown too.

    python benchmarks/trap_screen.py runs/screen/* --archive benchmarks/runs/trap_screen
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
from pathlib import Path

import numpy as np
from episode_lengths import last_quarter, logged_scalars


def run_row(run: Path, std_below: float, low_below: float, collapsed_below: float = 0.12) -> dict[str, float | str]:
    """:return: the detector's figures for one finished run folder"""
    result = json.loads((run / "result.json").read_text())
    scalars = logged(run, result)
    curve = {int(step): mean for step, mean, _ in result["curve"]}
    episodes = {int(step): length for step, length, _ in result["train_episodes"]}
    std = last_quarter(scalars["train/std"])
    eval_return = last_quarter(curve)
    expert = result["expert"]["mean"]
    half = next((step for step, mean in sorted(curve.items()) if expert and mean >= expert / 2), None)
    still = last_quarter({int(step): sd / max(abs(mean), 1.0) for step, mean, sd in result["curve"]})
    status = "ok"
    if eval_return is not None and eval_return < low_below:
        status = "trapped" if std is not None and std < std_below else "low"
    elif std is not None and std < collapsed_below:
        status = "collapsed"
    elif eval_return is not None and expert and eval_return < expert / 2 and still is not None and still < 0.01:
        status = "stalled"
    return {
        "seed": result["spec"]["seed"],
        "sigma": result.get("sigma") or float("nan"),
        "std": std if std is not None else float("nan"),
        "ep_len": last_quarter(episodes) or float("nan"),
        "r_red": last_quarter(scalars["sail/r_red_mean"]) or float("nan"),
        "eval": eval_return if eval_return is not None else float("nan"),
        "final": result["final"]["mean"],
        "half_at": half if half is not None else float("nan"),
        "status": status,
    }


TAGS = ("train/std", "sail/r_red_mean", "sail/disc_acc_agent")


def logged(run: Path, result: dict) -> dict[str, dict[int, float]]:
    """:return: the scalars the detector reads: from an archived ``result.json``, else from the run's TensorBoard log"""
    if "logged" in result:
        return {tag: {int(step): value for step, value in result["logged"].get(tag, {}).items()} for tag in TAGS}
    return logged_scalars(run, list(TAGS))


def archive(root: Path, dest: Path) -> int:
    """Copy the finished runs under ``root`` to ``dest/root.name`` (see the module docstring); :return: runs copied"""
    count = 0
    for result_file in sorted(root.glob("**/result.json")):
        run = result_file.parent
        target = dest / root.name / run.relative_to(root)
        target.mkdir(parents=True, exist_ok=True)
        result = json.loads(result_file.read_text())
        result["logged"] = {tag: {str(k): v for k, v in sorted(series.items())} for tag, series in logged(run, result).items()}
        for name in ("spec.json", "log.txt"):
            if (run / name).exists():
                shutil.copyfile(run / name, target / name)
        tmp = target / "result.json.tmp"
        tmp.write_text(json.dumps(result, indent=1))
        os.replace(tmp, target / "result.json")
        count += 1
    return count


def screen(root: Path, std_below: float, low_below: float, collapsed_below: float = 0.12) -> list[dict[str, float | str]]:
    """:return: one row per finished run under ``root``, by seed"""
    rows = [run_row(f.parent, std_below, low_below, collapsed_below) for f in sorted(root.glob("**/result.json"))]
    return sorted(rows, key=lambda row: row["seed"])


def _k(steps: float | str) -> str:
    return "never" if not np.isfinite(float(steps)) else f"{float(steps) / 1000:.0f}k"


def half_at(rows: list[dict[str, float | str]]) -> str:
    """:return: the median over seeds of the first evaluation at half the expert's return ("never" counts as last)"""
    steps = np.array([float(r["half_at"]) for r in rows])
    reached = int(np.isfinite(steps).sum())
    median = float(np.median(np.where(np.isfinite(steps), steps, np.inf)))
    return f"{_k(median)} median, {reached}/{len(rows)} seeds"


def table(roots: list[Path], std_below: float, low_below: float, collapsed_below: float = 0.12) -> str:
    lines = [
        "| configuration | trapped | low | collapsed | stalled | ok | sigma (min-max) | std | ep len | r_red "
        "| eval (last quarter) | final | half the expert at |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    details = []
    for root in roots:
        rows = screen(root, std_below, low_below, collapsed_below)
        if not rows:
            continue
        count = {
            status: sum(r["status"] == status for r in rows) for status in ("trapped", "low", "collapsed", "stalled", "ok")
        }
        sigmas = np.array([r["sigma"] for r in rows], dtype=float)
        sigma = f"{np.nanmin(sigmas):.0f}-{np.nanmax(sigmas):.0f}" if np.isfinite(sigmas).any() else "-"

        def mean(key: str, rows: list[dict[str, float | str]] = rows) -> str:
            values = np.array([r[key] for r in rows], dtype=float)
            return f"{np.nanmean(values):.3g}" if np.isfinite(values).any() else "-"

        n = len(rows)
        lines.append(
            f"| {root.name} | {count['trapped']}/{n} | {count['low']}/{n} | {count['collapsed']}/{n} "
            f"| {count['stalled']}/{n} | {count['ok']}/{n} | {sigma} | "
            f"{mean('std')} | {mean('ep_len')} | {mean('r_red')} | {mean('eval')} | {mean('final')} | {half_at(rows)} |"
        )
        details.append(
            f"\n{root.name}: "
            + ", ".join(
                f"seed {r['seed']} {r['status']} ({r['eval']:.0f}, std {r['std']:.2f}, half at {_k(r['half_at'])})"
                for r in rows
            )
        )
    return "\n".join(lines) + "\n" + "".join(details) + "\n"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("roots", type=Path, nargs="+", help="benchmark folders, one per configuration")
    parser.add_argument("--std", type=float, default=0.2, help="trapped: action std below this (default: %(default)s)")
    parser.add_argument("--low", type=float, default=500.0, help="and evaluation return below this (default: %(default)s)")
    parser.add_argument("--collapsed", type=float, default=0.12, help="collapsed: std below this, return above --low")
    parser.add_argument("--write", type=Path, help="also write the table to this Markdown file")
    parser.add_argument("--archive", type=Path, help="copy the finished runs, with the scalars the detector reads, here")
    args = parser.parse_args()
    if args.archive:
        for root in args.roots:
            print(f"{root}: {archive(root, args.archive)} runs archived in {args.archive / root.name}")
    text = table(args.roots, args.std, args.low, args.collapsed)
    print(text)
    if args.write:
        tmp = args.write.with_suffix(".tmp")
        tmp.write_text(text)
        os.replace(tmp, args.write)


if __name__ == "__main__":
    main()
