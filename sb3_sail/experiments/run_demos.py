"""The demonstrations of a run: loaded, checked against its task, cut to its protocol, and the expert's return."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
from gymnasium import spaces

from sb3_sail.compat import resolve_env_id
from sb3_sail.data import SHIPPED_PREFIX
from sb3_sail.demos.demonstrations import Demonstrations, check_demos_task, load_demos
from sb3_sail.experiments.environments import TaskSpaces, task_spaces
from sb3_sail.experiments.spec import RunSpec

__all__ = ["check_demos_fit", "demos_source", "expert_return", "training_demos"]


def demos_source(demos: str) -> str:
    """
    :return: where a spec's ``demos`` are: the path itself, or ``"shipped:<name>"`` for the
        ``examples/demos/<name>.npz`` that older specs name (the shipped files live in the package)
    """
    legacy = Path(demos)
    if not legacy.exists() and legacy.parent.as_posix().endswith("examples/demos") and legacy.suffix == ".npz":
        return SHIPPED_PREFIX + legacy.stem
    return demos


def check_demos_fit(spec: RunSpec, demos: Demonstrations, task: TaskSpaces | None = None) -> None:
    """
    Refuse, before any training, demonstrations whose shapes are not the task's (naming both), or
    that were recorded on another task; warn about actions beyond the task's own bounds. Run on
    every pair the user gave, before any is cut or clipped.

    :param task: the task's spaces (:func:`~sb3_sail.experiments.environments.task_spaces`; ``None``: read here)
    """
    task = task or task_spaces(spec)
    check_demos_task(demos, task.env_id, refuse=True)
    space, real = task.action_space, task.real_action_space
    real_bounds = real if isinstance(real, spaces.Box) and real != space else None  # UnclippedActions
    try:
        if real_bounds is not None and spec.recipe.expert_actions == "executed":  # they are clipped to the real bounds
            demos.validate(task.observation_space, real_bounds)
        else:
            demos.validate(task.observation_space, space, real_bounds=real_bounds)
    except ValueError as error:
        hint = ""
        if spec.task.id.endswith("-v5") and spec.demos.path.startswith(SHIPPED_PREFIX):
            hint = (
                f" The shipped demonstrations were recorded on {spec.demos.path.removeprefix(SHIPPED_PREFIX)}, "
                "whose spaces "
                f"differ from {spec.task.id}'s: record demonstrations for {spec.task.id} (examples/collect_demos.py) "
                "and pass them with --demos."
            )
        raise ValueError(f"{spec.demos.path} does not fit {resolve_env_id(spec.task.id)}: {error}{hint}") from error


def training_demos(spec: RunSpec, task: TaskSpaces | None = None) -> tuple[Demonstrations, Demonstrations]:
    """
    :param task: the task's spaces (``None``: read here)
    :return: all demonstrations of the file, and those the run learns from (the first
        ``n_trajectories``, all of them for 0, subsampled)
    """
    demos = load_demos(demos_source(spec.demos.path))
    if spec.task.crash_flag:
        from sb3_sail.experiments.lunar_lander import add_crash_flag

        demos = add_crash_flag(demos)
    check_demos_fit(spec, demos, task)
    if spec.demos.n_trajectories > demos.n_trajectories:
        raise ValueError(
            f"{spec.demos.path} has {demos.n_trajectories} trajectories; "
            f"the run asks for n_trajectories={spec.demos.n_trajectories}."
        )
    used = demos.take(spec.demos.n_trajectories or demos.n_trajectories)
    # Files too large in full (Humanoid) are stored subsampled already: subsample what is left.
    stored = int(demos.metadata.get("subsample_every", 1))
    if spec.demos.subsample % stored:
        raise ValueError(
            f"{spec.demos.path} is stored subsampled every {stored}; subsample={spec.demos.subsample} is not a multiple of it."
        )
    factor = spec.demos.subsample // stored
    # the reward wrapper clips the expert's actions to the bounds under sampled_actions (expert_actions "executed")
    return demos, (used.subsample(factor, seed=spec.subsample_seed) if factor > 1 else used)


def expert_return(demos: Demonstrations) -> dict[str, Any]:
    """
    :return: the expert's return: ``mean``, ``std``, ``episodes`` from the file's metadata (an
        evaluation of the expert) or its ``returns``; all ``None`` when the file has neither
        (the format makes ``returns`` optional), so scores are not normalised
    """
    meta = demos.metadata
    if "expert_return_mean" in meta:  # checked to be a finite number when the demonstrations were made
        return {
            "mean": float(meta["expert_return_mean"]),
            "std": meta.get("expert_return_std"),
            "episodes": meta.get("expert_eval_episodes"),
        }
    if demos.returns is None:
        return {"mean": None, "std": None, "episodes": None}
    return {"mean": demos.expert_return, "std": float(np.std(demos.returns)), "episodes": demos.n_trajectories}
