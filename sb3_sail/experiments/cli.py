"""
The ``sb3-sail`` command (also ``python -m sb3_sail``)::

    sb3-sail train --task Hopper-v4 --method sail-b --seed 0 --out runs/hopper-sail-b
    sb3-sail evaluate runs/hopper-sail-b --episodes 50
    sb3-sail benchmark --tasks Hopper-v4 LunarLander --seeds 0 1 2 --out runs/bench --workers 2
    sb3-sail status runs/bench
    sb3-sail report runs/bench --out docs/results/bench

Settings: the paper's defaults per task (``sb3_sail.experiments.hyperparams``), then a YAML file
(``--config``), then the explicit options, then ``--set key=value`` (any setting of
:data:`~sb3_sail.experiments.spec.SETTINGS`).
"""

from __future__ import annotations

import argparse
import errno
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

# Light imports only: `sb3-sail --help` answers without torch or Stable-Baselines3; each command
# imports what it runs.
from sb3_sail.experiments.choices import ALL_METHODS, VARIANTS

__all__ = ["main"]


def _settings(args: argparse.Namespace) -> dict[str, Any]:
    """Settings from --config, then the command line's (grid keys stay in the config)."""
    from sb3_sail.experiments.spec import load_yaml

    return {**(load_yaml(args.config) if args.config else {}), **_command_line_settings(args)}


def _run_settings(settings: dict[str, Any]) -> dict[str, Any]:
    """
    The settings of one run: a benchmark config's grid axes (``tasks``, ``seeds``, ...) are left
    to ``--task`` and ``--seed``, but ``absorbing`` is also a run's setting and is kept when it
    is one value (``--set absorbing=true``).
    """
    from sb3_sail.experiments.benchmark import GRID_KEYS

    kept = {k: v for k, v in settings.items() if k not in GRID_KEYS}
    absorbing = settings.get("absorbing")
    if isinstance(absorbing, list) and len(absorbing) == 1:
        absorbing = absorbing[0]
    if isinstance(absorbing, list):
        raise ValueError(f"absorbing: one run takes true or false, got {absorbing!r} (a list is a benchmark's grid).")
    if absorbing is not None:
        kept["absorbing"] = absorbing
    return kept


def _command_line_settings(args: argparse.Namespace) -> dict[str, Any]:
    """Settings of --demos, --steps, then --set."""
    from sb3_sail.experiments.spec import parse_overrides

    settings: dict[str, Any] = {}
    if getattr(args, "demos", None):
        settings["demos"] = str(args.demos)
    if args.steps is not None:
        settings["total_steps"] = args.steps
    settings.update(parse_overrides(args.set))
    return settings


def _add_settings(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--config", type=Path, help="YAML file of settings (by the names --set takes)")
    parser.add_argument("--steps", type=int, help="environment steps per run (default: the paper's for the task)")
    # extend: a repeated --set adds its settings instead of replacing the earlier ones
    parser.add_argument(
        "--set",
        nargs="*",
        action="extend",
        default=[],
        metavar="KEY=VALUE",
        help="any setting, e.g. n_envs=4 disc_lr=1e-4 (docs/reproduce.md lists them; may be repeated)",
    )
    parser.add_argument(
        "--checkpoint-every", type=float, default=600.0, help="seconds between checkpoints (default: %(default)s)"
    )


def _train(args: argparse.Namespace) -> int:
    from sb3_sail.experiments.runner import train
    from sb3_sail.experiments.spec import RunSpec

    settings = _run_settings(_settings(args))
    spec = RunSpec.for_task(args.task, args.method, args.seed, **settings)
    out = args.out or Path("runs") / spec.name
    print(f"{spec.name} -> {out}")
    result = train(
        spec, out, progress_bar=not args.no_progress, checkpoint_every_s=args.checkpoint_every, threads=args.threads
    )
    if result is None:
        print("stopped before the end; run the same command again to resume")
        return 1
    print(_result_line(result))
    return 0


def _result_line(result: dict[str, Any]) -> str:
    from sb3_sail.experiments.benchmark import score_note
    from sb3_sail.experiments.spec import RunSpec

    episodes = len(result["best"]["returns"])
    return (
        f"{RunSpec.from_dict(result['spec'], installed=False).name}: "
        f"best policy {result['best']['mean']:.1f} ± {result['best']['std']:.1f}, "
        f"final policy {result['final']['mean']:.1f} ± {result['final']['std']:.1f} ({episodes} episodes); "
        + (
            f"expert {result['expert']['mean']:.1f}"
            + (f" ± {result['expert']['std']:.1f}" if result["expert"].get("std") is not None else "")
            if result["expert"]["mean"] is not None
            else "expert unknown"
        )
        + score_note(result)
    )


def _evaluation_out(args: argparse.Namespace) -> Path | None:
    """
    Where ``evaluate`` writes: ``--out``, else a file in the run folder named after the settings
    (so evaluations of other settings sit side by side); ``None`` where the run is training (a
    reader writes nothing into a live run). Never over a run's own files, nor over another file
    without ``--force``.
    """
    from sb3_sail.experiments.lock import lock_holder
    from sb3_sail.experiments.runner import BEST, CHECKPOINT, RESULT, SPEC

    run = args.run.resolve()
    if args.out is None:
        holder = lock_holder(args.run)
        if holder is not None:
            print(
                f"{args.run} is training (pid {holder.get('pid')} on {holder.get('host')}): nothing is written into it; "
                "pass --out FILE to keep the returns"
            )
            return None
        return args.run / f"evaluation_{args.which}_{args.episodes}ep_seed{args.seed}.json"
    out = args.out.resolve()
    if (out.parent == run and out.name in (RESULT, SPEC)) or any(
        out.is_relative_to(run / f"{sub}{suffix}") for sub in (CHECKPOINT, BEST) for suffix in ("", ".new", ".old")
    ):
        raise ValueError(f"--out {args.out} is one of the run's own files: give a file outside them.")
    if args.out.exists() and not args.force:
        raise FileExistsError(f"--out {args.out} exists: give another file, or --force to replace it.")
    return args.out


def _evaluate(args: argparse.Namespace) -> int:
    from sb3_sail.experiments.checkpoint import atomic_json, read_json
    from sb3_sail.experiments.environments import env_maker
    from sb3_sail.experiments.evaluation import evaluate
    from sb3_sail.experiments.runner import load_run_policy
    from sb3_sail.experiments.spec import RunSpec

    spec = RunSpec.from_dict(read_json(_run_file(args.run, "spec.json")))
    out = _evaluation_out(args)
    returns = evaluate(env_maker(spec), load_run_policy(args.run, args.which), args.episodes, args.seed)
    if out is not None:
        if out.exists() and not args.force and args.out is None:
            print(f"{out} exists and is replaced: the same settings, evaluated again")
        atomic_json(out, {"which": args.which, "episodes": args.episodes, "seed": args.seed, "returns": returns.tolist()})
    print(
        f"{spec.name} ({args.which} policy): {np.mean(returns):.1f} ± "
        f"{np.std(returns):.1f} over {args.episodes} episodes" + (f" -> {out}" if out is not None else "")
    )
    return 0


def _benchmark(args: argparse.Namespace) -> int:
    from sb3_sail.experiments.benchmark import grid_from_config, run_benchmark
    from sb3_sail.experiments.spec import load_yaml

    config = load_yaml(args.config) if args.config else {}
    absorbing = {"no": [False], "yes": [True], "both": [False, True]}
    given = {"tasks": args.tasks, "methods": args.methods, "seeds": args.seeds, "variants": args.variants}
    if args.absorbing:
        given["absorbing"] = absorbing[args.absorbing]
    # the command line wins over the config file and each of its grids
    overrides = {**{k: v for k, v in given.items() if v}, **_command_line_settings(args)}
    specs = grid_from_config(config, overrides)
    if args.backend == "ray":
        if args.address:
            from sb3_sail.experiments.ray_backend import check_address

            check_address(args.address)
        where = f"Ray at {args.address}" if args.address else f"a local Ray of {args.workers * args.cpus_per_run} CPUs"
    else:
        where = f"{args.workers} workers"
    print(f"{len(specs)} runs in {args.out}, {where}")
    outcomes = run_benchmark(
        specs,
        args.out,
        workers=args.workers,
        checkpoint_every_s=args.checkpoint_every,
        progress=not args.no_progress,
        backend=args.backend,
        address=args.address,
        cpus_per_run=args.cpus_per_run,
    )
    failed = [o for o in outcomes if o.status == "failed"]
    for outcome in failed:
        print(f"FAILED {outcome.name}: {outcome.message} (see {args.out / outcome.name / 'error.txt'})")
    print(f"{len(outcomes) - len(failed)} of {len(outcomes)} runs finished; report: sb3-sail report {args.out}")
    return 1 if failed else 0


def _status(args: argparse.Namespace) -> int:
    from sb3_sail.experiments.benchmark import grid_status

    rows = grid_status(args.root)
    if not rows:
        raise FileNotFoundError(f"{args.root} has no grid.json: not a benchmark folder.")
    width = max(len(name) for name, _ in rows)
    for name, status in rows:
        print(f"{name:<{width}}  {status}")
    print(f"{sum(status.startswith('finished') for _, status in rows)} of {len(rows)} runs finished")
    return 0


def _report(args: argparse.Namespace) -> int:
    from sb3_sail.experiments.report import comparison_section, write_report, write_study_of_runs
    from sb3_sail.experiments.study import load_results, read_study

    study_folder = (args.root / "results.csv").is_file() and not any(args.root.glob("**/result.json"))
    out = args.out or (args.root if study_folder else args.root / "report")
    if args.csv_only:
        results = load_results(args.root)
        if not results:
            raise FileNotFoundError(f"No finished runs (result.json) under {args.root}.")
        study = write_study_of_runs(results, out, args.title, args.add)
        print(f"{len(study.rows)} runs in {out / 'results.csv'}, {out / 'curves.csv'} and {out / 'study.yaml'}")
        return 0
    path = write_report(args.root, out, title=args.title, reps=args.reps, add=args.add, baseline=args.baseline)
    lines = comparison_section(read_study(out).rows, args.baseline, args.reps)
    print("\n".join(line for line in lines[3:] if not line.startswith("Each method against")).strip())
    print(f"report written to {path}")
    return 0


def _positive_int(text: str) -> int:
    value = int(text)
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be at least 1, got {value}")
    return value


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="sb3-sail", description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("--debug", action="store_true", help="show the traceback of an error")
    commands = parser.add_subparsers(dest="command", required=True)

    train = commands.add_parser("train", help="one run of one method on one task")
    train.add_argument("--task", required=True, help="environment id, e.g. Hopper-v4 or LunarLander")
    train.add_argument("--method", default="sail-b", choices=ALL_METHODS)
    train.add_argument("--seed", type=int, default=0)
    train.add_argument(
        "--demos", type=Path, help="demonstrations .npz (default: the ones the package ships for the task, shipped:<task>)"
    )
    train.add_argument("--out", type=Path, help="run folder (default: runs/<task>/<method>/seed_<seed>)")
    train.add_argument("--no-progress", action="store_true")
    train.add_argument(
        "--threads",
        type=int,
        default=1,
        help="torch threads (default: %(default)s: the networks are small, and runs side by side "
        "do not slow each other; 0: torch's default)",
    )
    _add_settings(train)
    train.set_defaults(func=_train)

    evaluate = commands.add_parser("evaluate", help="deterministic episodes of a trained run's policy")
    evaluate.add_argument("run", type=Path, help="run folder of `train`")
    evaluate.add_argument("--episodes", type=_positive_int, default=50)
    evaluate.add_argument("--which", choices=("best", "final"), default="best")
    evaluate.add_argument("--seed", type=int, default=0)
    evaluate.add_argument(
        "--out",
        type=Path,
        help="JSON file of the returns (default: RUN/evaluation_<which>_<episodes>ep_seed<seed>.json; "
        "none while the run trains)",
    )
    evaluate.add_argument("--force", action="store_true", help="replace an existing --out file")
    evaluate.set_defaults(func=_evaluate)

    bench = commands.add_parser("benchmark", help="a grid of tasks x methods x seeds in worker processes (resumable)")
    bench.add_argument("--tasks", nargs="+")
    bench.add_argument("--methods", nargs="+", choices=ALL_METHODS, help="(default: the paper's, BC included)")
    bench.add_argument("--seeds", nargs="+", type=int)
    bench.add_argument("--variants", nargs="+", choices=VARIANTS, help="LunarLander variants (default: default)")
    bench.add_argument("--absorbing", choices=("no", "yes", "both"), help="absorbing states, where they apply (default: no)")
    bench.add_argument("--out", type=Path, required=True, help="benchmark folder")
    bench.add_argument("--demos", help="demonstrations file of every run (default: each task's shipped set)")
    bench.add_argument(
        "--workers", type=int, default=2, help="runs at a time on this machine (default: %(default)s; ray: a local Ray's size)"
    )
    bench.add_argument(
        "--backend",
        choices=("local", "ray"),
        default="local",
        help='local: a process pool here (default); ray: a Ray task per run (pip install "sb3-sail[ray]")',
    )
    bench.add_argument(
        "--address", help="the Ray cluster to join (HOST:PORT of `ray start --head`, or auto); default: a local Ray"
    )
    bench.add_argument(
        "--cpus-per-run", type=_positive_int, default=1, help="CPUs (torch threads) of each run (default: %(default)s)"
    )
    bench.add_argument("--no-progress", action="store_true")
    _add_settings(bench)
    bench.set_defaults(func=_benchmark)

    status = commands.add_parser("status", help="which runs of a benchmark are finished, under way, failed")
    status.add_argument("root", type=Path, help="benchmark folder")
    status.set_defaults(func=_status)

    report = commands.add_parser("report", help="tables and figures from a benchmark's runs or a study's data")
    report.add_argument("root", type=Path, help="benchmark folder, or a study folder (results.csv, curves.csv)")
    report.add_argument("--out", type=Path, help="output folder (default: ROOT/report; a study folder: ROOT)")
    report.add_argument("--title", default=None, help="the report's heading (default: the study's, else Benchmark)")
    report.add_argument(
        "--reps", type=_positive_int, default=10_000, help="bootstrap replications of the intervals (default: %(default)s)"
    )
    report.add_argument(
        "--csv-only", action="store_true", help="write only the study's data: OUT/results.csv, curves.csv, study.yaml"
    )
    report.add_argument(
        "--add", action="store_true", help="add ROOT's runs to the study already in OUT (a run in both: ROOT's)"
    )
    report.add_argument(
        "--baseline", help="compare every method with this one (a method, e.g. gail; default: every pair of methods)"
    )
    report.set_defaults(func=_report)
    return parser


def _run_file(run: Path, name: str) -> Path:
    """:return: ``run/name``; a ``FileNotFoundError`` that says ``run`` is no run folder otherwise"""
    if not (run / name).is_file():
        raise FileNotFoundError(f"{run} is not a run folder of `sb3-sail train` (no {name}).")
    return run / name


def main(argv: Sequence[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        return args.func(args)
    # The user's errors (a file, a setting): one line. Anything else is a bug and keeps its traceback.
    # An ImportError here is a missing extra, and says which one to install.
    # A full disk is the user's too: the checkpoint writer keeps the last complete checkpoint.
    except (ValueError, ImportError, OSError) as error:
        if args.debug or (isinstance(error, OSError) and not _users_os_error(error)):
            raise
        print(f"sb3-sail {args.command}: error: {_one_line(error)}", file=sys.stderr)
        return 2


def _one_line(error: BaseException, limit: int = 400) -> str:
    """:return: an error's first line, cut at ``limit`` characters (torch's messages carry whole tensors after it)"""
    lines = [line.strip() for line in str(error).splitlines() if line.strip()]
    text = lines[0] if lines else type(error).__name__
    return text if len(text) <= limit else text[: limit - 1] + "…"


def _users_os_error(error: OSError) -> bool:
    """:return: whether an ``OSError`` is the user's (a full disk, a path), not a bug"""
    from sb3_sail.experiments.checkpoint import CheckpointWriteError

    return isinstance(error, (CheckpointWriteError, ConnectionError, FileNotFoundError, IsADirectoryError, NotADirectoryError,
                              FileExistsError, PermissionError)) or error.errno in (errno.ENOSPC, errno.EDQUOT)  # fmt: skip
