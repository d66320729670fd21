"""
A grid of runs (tasks x methods x seeds) executed by worker processes on this machine, or by
Ray on a cluster (:mod:`sb3_sail.experiments.ray_backend`).

Each run is a :class:`~sb3_sail.experiments.spec.RunSpec` in its own folder ``ROOT/task/method/seed_N``
(see :mod:`sb3_sail.experiments.runner`). A finished run has written ``result.json`` atomically; starting
the benchmark again skips finished runs and resumes unfinished ones from their checkpoints,
so it can be stopped at any moment. A run that fails leaves ``error.txt`` in its folder and
does not stop the others.
"""

from __future__ import annotations

import contextlib
import math
import multiprocessing
import socket
import time
import traceback
import uuid
from collections.abc import Iterator, Mapping, Sequence
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from sb3_sail.collapse import COLLAPSE_KINDS
from sb3_sail.experiments.checkpoint import atomic_json, read_json, read_state
from sb3_sail.experiments.lock import lock_holder
from sb3_sail.experiments.progress import GridProgress, ProgressFileCallback, read_progress
from sb3_sail.experiments.ray_backend import DRIVER, import_ray, run_on_ray
from sb3_sail.experiments.runner import changed_settings, read_result
from sb3_sail.experiments.spec import PAPER_RUN_METHODS, RunSpec, uses_discriminator, uses_support
from sb3_sail.experiments.tables import normalise

__all__ = [
    "FAILED_BELOW",
    "RunOutcome",
    "collapse_note",
    "grid",
    "grid_from_config",
    "grid_status",
    "run_benchmark",
    "score_note",
]


def grid(
    tasks: Sequence[str],
    methods: Sequence[str],
    seeds: Sequence[int],
    variants: Sequence[str] = ("default",),
    absorbing: Sequence[bool] = (False,),
    **overrides: Any,
) -> list[RunSpec]:
    """
    :param tasks: environment ids
    :param methods: methods of :data:`~sb3_sail.experiments.spec.ALL_METHODS`
    :param seeds: seeds
    :param variants: LunarLander variants (other tasks only have ``"default"``)
    :param absorbing: with and/or without absorbing states; combinations where they do not
        apply (BC, the no-terminal variant) are left out, and so is BC on a variant other than
        the default: it never steps the environment, so it would train the default's policy again
    :param overrides: settings for every run (``reward_kwargs``' ``red_kwargs`` and ``disc_kwargs``
        only for the methods with that network)
    :return: one spec per combination, with the paper's defaults per task and ``overrides``;
        seed-major, so a grid stopped half way has every configuration on the first seeds
    """
    specs = []
    for seed in seeds:
        for task in tasks:
            for variant in variants if task.startswith("LunarLander") else ("default",):
                for use_absorbing in absorbing:
                    for method in methods:
                        if use_absorbing and (method == "bc" or variant == "no-terminal"):
                            continue
                        if method == "bc" and variant != "default":
                            continue
                        specs.append(
                            RunSpec.for_task(
                                task, method, seed, variant=variant, absorbing=use_absorbing, **_for_method(method, overrides)
                            )
                        )
    return specs


def _for_method(method: str, settings: dict[str, Any]) -> dict[str, Any]:
    """
    :return: ``settings`` without the reward kwargs of a network ``method`` does not have (a grid's settings are
        every method's)
    """
    reward_kwargs = dict(settings.get("reward_kwargs") or {})
    if not uses_support(method):
        reward_kwargs.pop("red_kwargs", None)
    if not uses_discriminator(method):
        reward_kwargs.pop("disc_kwargs", None)
    return {**settings, "reward_kwargs": reward_kwargs} if "reward_kwargs" in settings else settings


GRID_KEYS = ("tasks", "methods", "seeds", "variants", "absorbing")
_GRID_TYPES: dict[str, tuple[type, ...]] = {
    "tasks": (str,),
    "methods": (str,),
    "seeds": (int,),
    "variants": (str,),
    "absorbing": (bool,),
}
# A run's own setting, given to a grid, is the grid of that one value.
_SINGULAR = {"variant": "variants", "task": "tasks", "method": "methods", "seed": "seeds"}


def _grid_values(key: str, value: Any) -> list[Any]:
    """:return: a grid key's values as a list: one value (``seeds: 0``, ``tasks: Hopper-v4``) is a list of one"""
    values = value if isinstance(value, (list, tuple)) else [value]
    for v in values:
        # bool is an int: a seed of True is refused, like an absorbing of 1
        if not isinstance(v, _GRID_TYPES[key]) or (key == "seeds" and isinstance(v, bool)):
            kind = " or ".join(t.__name__ for t in _GRID_TYPES[key])
            raise ValueError(f"{key}: expected a {kind} or a list of them, got {v!r}.")
    if not values:
        raise ValueError(f"{key}: the list is empty.")
    return list(values)


def grid_from_config(config: dict[str, Any], overrides: dict[str, Any] | None = None) -> list[RunSpec]:
    """
    :param config: ``tasks`` (required), ``methods`` (default: all), ``seeds`` (default: 0, 1, 2),
        ``variants``, ``absorbing`` (lists, or one value), and any :class:`~sb3_sail.experiments.spec.RunSpec`
        setting (``variant: no-terminal`` is ``variants: [no-terminal]``). ``grids``, a list of
        such mappings, makes the union of several grids that share the top-level keys: e.g.
        absorbing states for some methods only.
    :param overrides: keys that win over ``config`` and every one of its ``grids`` (the command line)
    :return: the union of the grids' specs (see :func:`grid`), each run once, seed-major
    """
    top = {k: v for k, v in config.items() if k != "grids"}
    blocks = config.get("grids") or [{}]
    if not isinstance(blocks, list) or not all(isinstance(b, dict) for b in blocks):
        raise ValueError("grids: must be a list of mappings (tasks, methods, seeds, variants, absorbing, settings).")
    specs: dict[str, RunSpec] = {}
    for block in blocks:
        merged: dict[str, Any] = {}
        for layer in (top, block, overrides or {}):
            merged.update({_SINGULAR.get(k, k): v for k, v in layer.items()})
        if not merged.get("tasks"):
            raise ValueError("A benchmark needs tasks (--tasks, or tasks: in the config file).")
        axes: dict[str, Any] = {
            key: _grid_values(key, merged[key]) if key in merged and merged[key] is not None else default
            for key, default in (
                ("methods", list(PAPER_RUN_METHODS)),
                ("seeds", [0, 1, 2]),
                ("variants", ["default"]),
                ("absorbing", [False]),
            )
        }
        settings = {k: v for k, v in merged.items() if k not in GRID_KEYS}
        for spec in grid(
            _grid_values("tasks", merged["tasks"]),
            axes["methods"],
            axes["seeds"],
            axes["variants"],
            axes["absorbing"],
            **settings,
        ):
            if spec.name in specs and specs[spec.name] != spec:
                raise ValueError(f"Two grids ask for {spec.name} with different settings.")
            specs.setdefault(spec.name, spec)
    return sorted(specs.values(), key=lambda spec: spec.seed)


@dataclass(frozen=True)
class RunOutcome:
    """What became of one run: ``status`` is ``"done"``, ``"finished before"`` or ``"failed"``."""

    name: str
    status: str
    wall_s: float
    message: str = ""


def _run_one(spec_dict: dict[str, Any], folder: str, checkpoint_every_s: float, threads: int = 1) -> RunOutcome:
    """One run in a worker: output to ``folder/log.txt``, a failure to ``folder/error.txt``, steps to ``progress.json``."""
    from sb3_sail.experiments.runner import train

    spec = RunSpec.from_dict(spec_dict)
    path = Path(folder)
    path.mkdir(parents=True, exist_ok=True)
    (path / "error.txt").unlink(missing_ok=True)
    start = time.monotonic()
    steps = ProgressFileCallback(path, spec.run.total_steps) if spec.method != "bc" else None
    with open(path / "log.txt", "a") as log, contextlib.redirect_stdout(log), contextlib.redirect_stderr(log):
        try:
            result = train(spec, path, checkpoint_every_s=checkpoint_every_s, callback=steps, threads=threads)
        except Exception as error:
            (path / "error.txt").write_text(traceback.format_exc())
            return RunOutcome(spec.name, "failed", time.monotonic() - start, f"{type(error).__name__}: {error}")
    if result is None:
        return RunOutcome(spec.name, "failed", time.monotonic() - start, "stopped before the end")
    return RunOutcome(spec.name, "done", time.monotonic() - start)


BACKENDS = ("local", "ray")


def run_benchmark(
    specs: Sequence[RunSpec],
    root: str | Path,
    workers: int = 2,
    checkpoint_every_s: float = 600.0,
    progress: bool = True,
    backend: str = "local",
    address: str | None = None,
    cpus_per_run: int = 1,
    poll_s: float = 2.0,
) -> list[RunOutcome]:
    """
    Run every spec not finished yet, ``workers`` at a time.

    :param specs: the runs (e.g. from :func:`grid`)
    :param root: the benchmark folder; each run goes to ``root / spec.name``
    :param workers: worker processes of the local backend (1 runs in this process); CPUs of a
        new local Ray (times ``cpus_per_run``)
    :param checkpoint_every_s: seconds between each run's checkpoints
    :param progress: show a bar of finished runs and one of steps per run under way
    :param backend: ``"local"`` (a process pool on this machine) or ``"ray"`` (a Ray task per run,
        see :mod:`sb3_sail.experiments.ray_backend`)
    :param address: the Ray cluster to join (``"auto"``, ``"HOST:PORT"``); ``None``: the Ray this
        process already joined, or a new local one
    :param cpus_per_run: CPUs (and torch threads) of each run
    :param poll_s: seconds between reads of the runs' step counts
    :return: one outcome per spec, in the order of ``specs``
    """
    if backend not in BACKENDS:
        raise ValueError(f"backend: one of {', '.join(BACKENDS)}, got {backend!r}.")
    if address is not None and backend != "ray":
        raise ValueError("address: a Ray cluster's address, for backend='ray' only.")
    if cpus_per_run < 1:
        raise ValueError(f"cpus_per_run must be at least 1, got {cpus_per_run}.")
    if backend == "ray":
        import_ray()  # a missing extra is said before anything is written
    root = Path(root)
    root.mkdir(parents=True, exist_ok=True)
    names = [spec.name for spec in specs]
    if len(set(names)) != len(names):
        raise ValueError("Two specs of the grid share a task, method and seed.")
    # a finished run with other settings must not pass for this grid's
    clashes = [
        f"{spec.name} ({', '.join(changed)})" for spec in specs if (changed := changed_settings(root / spec.name, spec))
    ]
    if clashes:
        raise ValueError(
            f"{root} holds runs with other settings: {'; '.join(clashes)}. Use another folder, or delete those runs."
        )
    grid_file = root / "grid.json"
    # grid.json lists every run ever asked of this folder (for `status` and the report)
    known = {RunSpec.from_dict(s).name: s for s in _read_grid(grid_file)}
    known.update({spec.name: spec.to_dict() for spec in specs})
    atomic_json(grid_file, list(known.values()))

    outcomes: dict[str, RunOutcome] = {}
    todo = []
    for spec in specs:
        if read_result(root / spec.name) is not None:
            outcomes[spec.name] = RunOutcome(spec.name, "finished before", 0.0)
        else:
            todo.append(spec)
    jobs = [(spec.to_dict(), str(root / spec.name), checkpoint_every_s, cpus_per_run) for spec in todo]
    folders = {spec.name: root / spec.name for spec in todo}
    started = {spec.name: time.monotonic() for spec in todo}
    if backend == "ray":
        token = uuid.uuid4().hex
        atomic_json(root / DRIVER, {"token": token, "host": socket.gethostname(), "started": time.time()})
        events = run_on_ray(_run_one, jobs, list(folders), root, token, address, cpus_per_run, workers * cpus_per_run, poll_s)
    else:
        events = _run_local(jobs, list(folders), workers, poll_s)
    with GridProgress(len(specs), len(specs) - len(todo), enabled=progress) as display:
        for event in events:
            if event is not None:
                name, outcome = event
                if not isinstance(outcome, RunOutcome):  # the worker itself failed: its node, its process
                    outcome = _failed_outside(name, outcome, folders[name], time.monotonic() - started[name])
                outcomes[name] = outcome
                folders.pop(name)
                detail = f"{outcome.wall_s / 60:.1f} min" if outcome.status == "done" else outcome.message
                display.finished(name, f"{name}: {outcome.status} ({detail})")
            display.poll(folders)
    return [outcomes[name] for name in names]


def _run_local(
    jobs: Sequence[tuple[Any, ...]], names: Sequence[str], workers: int, poll_s: float
) -> Iterator[tuple[str, Any] | None]:
    """:return: yields ``(name, outcome or exception)`` per finished run, ``None`` after ``poll_s`` without one"""
    if workers <= 1:
        for job, name in zip(jobs, names, strict=True):
            yield name, _run_one(*job)
        return
    # spawn: fresh interpreters, no forked torch thread pools
    with ProcessPoolExecutor(max_workers=workers, mp_context=multiprocessing.get_context("spawn")) as pool:
        pending = {pool.submit(_run_one, *job): name for job, name in zip(jobs, names, strict=True)}
        while pending:
            done, _ = wait(pending, timeout=poll_s, return_when=FIRST_COMPLETED)
            if not done:
                yield None
            for future in done:
                name = pending.pop(future)
                error = future.exception()
                yield name, future.result() if error is None else error


def _failed_outside(name: str, error: BaseException, folder: Path, wall_s: float) -> RunOutcome:
    """:return: the outcome of a run whose worker failed outside the run (``error.txt`` written here)"""
    cause = getattr(error, "cause", None) or error  # a Ray task's own exception
    message = f"{type(cause).__name__}: {cause}"
    folder.mkdir(parents=True, exist_ok=True)
    (folder / "error.txt").write_text(f"The worker of this run failed outside it:\n{message}\n")
    return RunOutcome(name, "failed", wall_s, message)


_COLLAPSED = {
    "support": "the agent stayed off the expert's support",
    "reward": "the learned reward faded",
    "return": "the return fell after a peak",
    "unlearned": "training ended below half the expert's return",
}


def collapse_note(reports: list[dict[str, Any]] | None) -> str:
    """:return: ``"; collapsed: ..."`` naming what a run's collapse monitor reported, and where (or "")"""
    reports = [r for r in reports or [] if r["kind"] in COLLAPSE_KINDS]
    if not reports:
        return ""
    return "; collapsed: " + ", ".join(f"{_COLLAPSED[r['kind']]} (at {r['at']:,} steps)" for r in reports)


#: a finished run whose final policy scores below this share of the expert's return is said to have failed
FAILED_BELOW = 0.5


def score_note(result: Mapping[str, Any]) -> str:
    """
    :return: ``": final policy 0.97 of the expert, best checkpoint 1.00"`` (expert-normalised, see
        :func:`~sb3_sail.experiments.tables.normalise`), saying so where the final policy is below
        :data:`FAILED_BELOW`; ``""`` where the expert's return is unknown
    """
    try:
        expert, random = result["expert"]["mean"], float(result["random"]["mean"])
        final = normalise(float(result["final"]["mean"]), expert, random)
        best = normalise(float(result["best"]["mean"]), expert, random)
    except (KeyError, TypeError):
        return ""
    if not math.isfinite(final):
        return ""
    note = f": final policy {final:.2f} of the expert, best checkpoint {best:.2f}"
    if final < FAILED_BELOW:
        note += " (the final policy has not learned the task" + (
            "; the best checkpoint has: sb3-sail evaluate RUN --which best)" if best >= FAILED_BELOW else ")"
        )
    return note


def grid_status(root: str | Path) -> list[tuple[str, str]]:
    """
    :param root: a benchmark folder
    :return: ``(run name, status)`` for every run of its ``grid.json``: ``finished`` (with its
        :func:`score_note`), ``failed: <last line of error.txt>``, either followed by ``; collapsed: ...`` where the
        run's :class:`~sb3_sail.CollapseMonitor` reported, ``running on HOST (pid N): at N of M steps`` (a
        process holds its lock here), ``running on HOST: at N of M steps`` (from its
        ``progress.json``, on any node), ``at N of M steps`` (its checkpoint), ``started, no
        checkpoint yet`` or ``not started``
    """
    root = Path(root)
    rows = []
    for data in _read_grid(root / "grid.json"):
        spec = RunSpec.from_dict(data, installed=False)
        folder = root / spec.name
        state = read_state(folder / "checkpoint")
        steps = read_progress(folder)
        result = read_result(folder)
        if result is not None:
            status = "finished" + score_note(result) + collapse_note(result.get("collapse"))
        elif (folder / "error.txt").exists():
            status = "failed: " + (folder / "error.txt").read_text().strip().splitlines()[-1]
        elif (holder := lock_holder(folder)) is not None:
            at = f": at {steps['num_timesteps']:,} of {steps['total_steps']:,} steps" if steps is not None else ""
            status = f"running on {holder.get('host', '?')} (pid {holder.get('pid', '?')}){at}"
        elif steps is not None and steps["running"]:
            status = f"running on {steps['host']}: at {steps['num_timesteps']:,} of {steps['total_steps']:,} steps"
        elif state is not None and "bc_batches" in state:
            status = f"at {state['bc_batches']:,} of {spec.algo.bc_batches:,} batches"
        elif state is not None:
            status = f"at {state['num_timesteps']:,} of {spec.run.total_steps:,} steps" + collapse_note(state.get("collapse"))
        elif (folder / "spec.json").exists():
            status = "started, no checkpoint yet"
        else:
            status = "not started"
        rows.append((spec.name, status))
    return rows


def _read_grid(path: Path) -> list[dict[str, Any]]:

    return read_json(path) if path.exists() else []
