"""
A grid of runs (tasks x methods x seeds) executed by worker processes on this machine.

Each run is a :class:`~sb3_sail.experiments.spec.RunSpec` in its own folder ``ROOT/task/method/seed_N``
(see :mod:`sb3_sail.experiments.runner`). A finished run has written ``result.json`` atomically; starting
the benchmark again skips finished runs and resumes unfinished ones from their checkpoints,
so it can be stopped at any moment. A run that fails leaves ``error.txt`` in its folder and
does not stop the others.
"""

from __future__ import annotations

import contextlib
import multiprocessing
import time
import traceback
from collections.abc import Sequence
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from tqdm.auto import tqdm

from sb3_sail.experiments.checkpoint import atomic_json, read_json, read_state
from sb3_sail.experiments.runner import changed_settings, read_result
from sb3_sail.experiments.spec import ALL_METHODS, RunSpec, uses_discriminator, uses_support

__all__ = ["RunOutcome", "grid", "grid_from_config", "grid_status", "run_benchmark"]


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
        axes = {
            key: _grid_values(key, merged[key]) if key in merged and merged[key] is not None else default
            for key, default in (
                ("methods", list(ALL_METHODS)),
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


def _run_one(spec_dict: dict[str, Any], folder: str, checkpoint_every_s: float) -> RunOutcome:
    """One run in a worker: output to ``folder/log.txt``, a failure to ``folder/error.txt``."""
    import torch as th

    from sb3_sail.experiments.runner import train

    th.set_num_threads(1)  # one core per worker: the networks are small
    spec = RunSpec.from_dict(spec_dict)
    path = Path(folder)
    path.mkdir(parents=True, exist_ok=True)
    (path / "error.txt").unlink(missing_ok=True)
    start = time.monotonic()
    with open(path / "log.txt", "a") as log, contextlib.redirect_stdout(log), contextlib.redirect_stderr(log):
        try:
            result = train(spec, path, checkpoint_every_s=checkpoint_every_s)
        except Exception as error:
            (path / "error.txt").write_text(traceback.format_exc())
            return RunOutcome(spec.name, "failed", time.monotonic() - start, f"{type(error).__name__}: {error}")
    if result is None:
        return RunOutcome(spec.name, "failed", time.monotonic() - start, "stopped before the end")
    return RunOutcome(spec.name, "done", time.monotonic() - start)


def run_benchmark(
    specs: Sequence[RunSpec],
    root: str | Path,
    workers: int = 2,
    checkpoint_every_s: float = 600.0,
    progress: bool = True,
) -> list[RunOutcome]:
    """
    Run every spec not finished yet, ``workers`` at a time.

    :param specs: the runs (e.g. from :func:`grid`)
    :param root: the benchmark folder; each run goes to ``root / spec.name``
    :param workers: worker processes (one core each); 1 runs in this process
    :param checkpoint_every_s: seconds between each run's checkpoints
    :param progress: show a progress bar over runs
    :return: one outcome per spec, in the order of ``specs``
    """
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
    bar = tqdm(total=len(specs), initial=len(specs) - len(todo), desc="runs", unit="run", disable=not progress)
    jobs = [(spec.to_dict(), str(root / spec.name), checkpoint_every_s) for spec in todo]
    if workers <= 1:
        for job in jobs:
            outcome = _run_one(*job)
            outcomes[outcome.name] = outcome
            _report(bar, outcome)
    else:
        # spawn: fresh interpreters, no forked torch thread pools
        with ProcessPoolExecutor(max_workers=workers, mp_context=multiprocessing.get_context("spawn")) as pool:
            for future in as_completed([pool.submit(_run_one, *job) for job in jobs]):
                outcome = future.result()
                outcomes[outcome.name] = outcome
                _report(bar, outcome)
    bar.close()
    return [outcomes[name] for name in names]


def grid_status(root: str | Path) -> list[tuple[str, str]]:
    """
    :param root: a benchmark folder
    :return: ``(run name, status)`` for every run of its ``grid.json``: ``finished``,
        ``failed: <last line of error.txt>``, ``at N of M steps``, ``started, no checkpoint yet``
        or ``not started``
    """
    root = Path(root)
    rows = []
    for data in _read_grid(root / "grid.json"):
        spec = RunSpec.from_dict(data)
        folder = root / spec.name
        state = read_state(folder / "checkpoint")
        if read_result(folder) is not None:
            status = "finished"
        elif (folder / "error.txt").exists():
            status = "failed: " + (folder / "error.txt").read_text().strip().splitlines()[-1]
        elif state is not None and "bc_batches" in state:
            status = f"at {state['bc_batches']:,} of {spec.bc_batches:,} batches"
        elif state is not None:
            status = f"at {state['num_timesteps']:,} of {spec.total_steps:,} steps"
        elif (folder / "spec.json").exists():
            status = "started, no checkpoint yet"
        else:
            status = "not started"
        rows.append((spec.name, status))
    return rows


def _report(bar: tqdm, outcome: RunOutcome) -> None:
    bar.update(1)
    detail = f"{outcome.wall_s / 60:.1f} min" if outcome.status == "done" else outcome.message
    bar.write(f"{outcome.name}: {outcome.status} ({detail})")


def _read_grid(path: Path) -> list[dict[str, Any]]:

    return read_json(path) if path.exists() else []
