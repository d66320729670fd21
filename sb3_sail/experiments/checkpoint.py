"""
Atomic checkpoints of SB3 models, their ``VecNormalize`` statistics and anything else a run
needs to resume, so a job stopped at any moment loses at most the time since the last one.

A checkpoint folder holds ``model.zip``, ``vecnormalize.npz`` (plain arrays, no pickle),
whatever else the caller writes (a reward model) and ``state.json``. A checkpoint is one
generation: it is written whole into ``NAME.new/`` (``state.json`` last), which then replaces
``NAME/`` by renames, so no reader ever sees files of two generations side by side. A stop
between the renames leaves ``NAME.new/`` or ``NAME.old/``, which :func:`recover` puts back; only
the process that trains the run (and holds its lock) recovers. Readers (:func:`read_state`,
:func:`load_policy`) move and delete nothing: they read the newest complete generation where it
lies (:func:`complete_generation`), so a reader beside a live trainer never touches its files.
"""

from __future__ import annotations

import json
import os
import shutil
import time
import zipfile
import zlib
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Any

import numpy as np
from stable_baselines3.common.base_class import BaseAlgorithm
from stable_baselines3.common.callbacks import BaseCallback, CallbackList
from stable_baselines3.common.running_mean_std import RunningMeanStd
from stable_baselines3.common.vec_env import VecNormalize, unwrap_vec_wrapper

from sb3_sail.experiments.evaluation import model_policy

__all__ = [
    "CheckpointWriteError",
    "RunCheckpointCallback",
    "atomic_json",
    "complete_generation",
    "learn_remaining",
    "load_policy",
    "normalizer_stats",
    "read_json",
    "read_state",
    "recover",
    "restore_normalizer",
    "resume_or_create",
    "run_missing",
    "save_checkpoint",
]

STATE = "state.json"
MODEL = "model.zip"
NORMALIZER = "vecnormalize.npz"


def atomic_text(path: Path, text: str) -> None:
    """Write ``text`` to ``path`` through a temporary file and a rename, so a reader never sees half of it."""
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text(text)
    os.replace(tmp, path)


def read_json(path: str | os.PathLike[str]) -> Any:
    """:return: the JSON of ``path``; a ``ValueError`` naming the file if it is not valid JSON"""
    try:
        return json.loads(Path(path).read_text())
    except (json.JSONDecodeError, UnicodeDecodeError) as error:
        raise ValueError(f"{path}: not valid JSON, the file is corrupt ({error}).") from error


def atomic_json(path: Path, data: Any) -> None:
    """Write ``data`` as JSON to ``path`` through a temporary file and a rename."""
    atomic_text(path, json.dumps(data, indent=2))


def run_missing(
    path: Path, jobs: Mapping[str, Callable[[], Any]], show: Callable[[Any], Any] = lambda result: result
) -> dict[str, Any]:
    """
    Results kept as JSON in one file, for a script's jobs: each job whose key the file lacks is run,
    printed and saved at once, so a stopped script started again goes on where it was.

    :param path: the JSON file (an object of key -> result); its folder is made if missing
    :param jobs: key -> job, in the order to run them
    :param show: what to print of a new result
    :return: every result of the file, the new ones included
    """
    path.parent.mkdir(parents=True, exist_ok=True)  # now, not after the first job's minutes
    done: dict[str, Any] = read_json(path) if path.exists() else {}
    for key, job in jobs.items():
        if key not in done:
            done[key] = job()
            print(f"{key}: {show(done[key])}", flush=True)
            atomic_json(path, done)
    return done


def _sibling(folder: Path, suffix: str) -> Path:
    return folder.with_name(folder.name + suffix)


def recover(folder: Path) -> None:
    """Finish a swap of generations that a stop interrupted (see the module docstring)."""
    folder = Path(folder)
    new, old = _sibling(folder, ".new"), _sibling(folder, ".old")
    if not (folder / STATE).exists():
        for candidate in (new, old):  # the newer complete generation first
            if (candidate / STATE).exists():
                if folder.exists():
                    shutil.rmtree(folder)
                os.replace(candidate, folder)
                break
    for leftover in (new, old):
        if leftover.exists():
            shutil.rmtree(leftover)


def complete_generation(folder: Path) -> Path | None:
    """
    :return: where the newest complete generation of checkpoint ``folder`` lies: ``folder``
        itself, or (a swap stopped half-way) ``folder.new`` or ``folder.old``; ``None`` if none is
        complete. Nothing is moved: a reader's view.
    """
    folder = Path(folder)
    for candidate in (folder, _sibling(folder, ".new"), _sibling(folder, ".old")):
        if (candidate / STATE).exists():
            return candidate
    return None


def read_state(folder: Path) -> dict[str, Any] | None:
    """
    :return: the ``state.json`` of a checkpoint folder's newest complete generation, ``None`` if
        there is none; a reader: nothing is moved or deleted
    """
    complete = complete_generation(folder)
    return read_json(complete / STATE) if complete is not None else None


def normalizer_stats(venv: VecNormalize) -> dict[str, np.ndarray]:
    """:return: ``VecNormalize``'s statistics as plain arrays (saved without pickle)"""
    assert isinstance(venv.obs_rms, RunningMeanStd)  # a Box observation space: one statistic, not a dict
    return {
        "obs_mean": venv.obs_rms.mean,
        "obs_var": venv.obs_rms.var,
        "obs_count": np.asarray(venv.obs_rms.count),
        "ret_mean": venv.ret_rms.mean,
        "ret_var": venv.ret_rms.var,
        "ret_count": np.asarray(venv.ret_rms.count),
        "clip_obs": np.asarray(venv.clip_obs),
        "epsilon": np.asarray(venv.epsilon),
    }


def restore_normalizer(venv: VecNormalize, folder: Path) -> bool:
    """
    Load ``folder/vecnormalize.npz`` into ``venv``.

    :return: whether the file existed
    """
    path = Path(folder) / NORMALIZER
    if not path.exists():
        return False
    assert isinstance(venv.obs_rms, RunningMeanStd)
    try:
        with np.load(path, allow_pickle=False) as stats:
            venv.obs_rms.mean, venv.obs_rms.var, venv.obs_rms.count = (
                stats["obs_mean"],
                stats["obs_var"],
                float(stats["obs_count"]),
            )
            venv.ret_rms.mean, venv.ret_rms.var, venv.ret_rms.count = (
                stats["ret_mean"],
                stats["ret_var"],
                float(stats["ret_count"]),
            )
    except (OSError, EOFError, KeyError, ValueError, zipfile.BadZipFile, zlib.error) as error:
        raise ValueError(
            f"{path}: cannot read the normaliser's statistics: the file is empty, truncated or corrupt "
            f"({type(error).__name__}: {error}). Delete the checkpoint folder to start the run again."
        ) from error
    return True


class CheckpointWriteError(OSError):
    """A checkpoint could not be written (a full disk, say); the folder keeps its last complete one."""


def save_checkpoint(model: BaseAlgorithm, folder: Path, extra: Callable[[Path], None] | None = None, **state: Any) -> None:
    """
    Save ``model``, its ``VecNormalize`` statistics (if any), whatever ``extra(folder)`` writes,
    and finally ``state.json`` with the step count and ``state``, as one generation that
    replaces the folder's previous one.

    :param model: the algorithm
    :param folder: the checkpoint folder
    :param extra: writes more files into the folder it is given (the new generation's)
    :param state: JSON-serialisable values stored in ``state.json``
    """
    folder = Path(folder)
    recover(folder)
    new, old = _sibling(folder, ".new"), _sibling(folder, ".old")
    try:
        new.mkdir(parents=True)
        model.save(new / MODEL)
        venv = model.get_env()
        normalizer = unwrap_vec_wrapper(venv, VecNormalize) if venv is not None else None
        if normalizer is not None:
            np.savez(new / NORMALIZER, **normalizer_stats(normalizer))  # type: ignore[arg-type]  # numpy's stub types **kwds as bool
        if extra is not None:
            extra(new)
        atomic_json(new / STATE, {"num_timesteps": int(model.num_timesteps), **state})
    except BaseException as error:
        # the partial generation goes (it would fill the disk further); the last complete one stays
        shutil.rmtree(new, ignore_errors=True)
        if isinstance(error, OSError):
            kept = read_state(folder)
            steps = kept.get("num_timesteps", 0) if kept else None
            last = "no earlier checkpoint" if steps is None else f"the last complete checkpoint, at {steps:,} steps, is kept"
            raise CheckpointWriteError(f"could not write the checkpoint in {folder}: {error}; {last}.") from error
        raise
    if folder.exists():
        os.replace(folder, old)
    os.replace(new, folder)
    if old.exists():
        shutil.rmtree(old)


class RunCheckpointCallback(BaseCallback):
    """
    Save a checkpoint (:func:`save_checkpoint`) every ``every_s`` seconds (or ``every_steps``
    steps) and at the end, always between rollouts: after the policy update of the last
    rollout and before the next one starts, so a run resumed from it makes the same policy
    and discriminator updates as one never stopped. (SB3's ``CheckpointCallback`` saves
    models only, every so many calls, and may save in the middle of a rollout.)

    :param folder: the checkpoint folder
    :param every_s: seconds between checkpoints
    :param every_steps: or, if given, environment steps between checkpoints
    :param extra: passed to :func:`save_checkpoint`
    :param state: returns more values for ``state.json`` at each checkpoint
    """

    def __init__(
        self,
        folder: Path,
        every_s: float = 600.0,
        every_steps: int | None = None,
        extra: Callable[[Path], None] | None = None,
        state: Callable[[], dict[str, Any]] | None = None,
        verbose: int = 0,
    ) -> None:
        super().__init__(verbose)
        self.folder, self.every_s, self.every_steps = Path(folder), every_s, every_steps
        self.extra, self.state = extra, state
        self._last_time, self._last_steps = time.monotonic(), 0
        self.n_saved = 0

    def _on_training_start(self) -> None:
        self._last_steps = self.num_timesteps

    def _on_step(self) -> bool:
        return True

    def _on_rollout_start(self) -> None:
        if self.num_timesteps == self._last_steps:
            return  # nothing new since the last checkpoint (or the start)
        due = (
            self.num_timesteps - self._last_steps >= self.every_steps
            if self.every_steps is not None
            else time.monotonic() - self._last_time >= self.every_s
        )
        if due:
            self.save()

    def _on_training_end(self) -> None:
        self.save()

    def save(self) -> None:
        save_checkpoint(self.model, self.folder, self.extra, **(self.state() if self.state is not None else {}))
        self._last_time, self._last_steps = time.monotonic(), self.num_timesteps
        self.n_saved += 1
        if self.verbose:
            print(f"checkpoint at {self.num_timesteps} steps in {self.folder}")


def resume_or_create(
    checkpoint: Path,
    algo_cls: type[BaseAlgorithm],
    env: Any,
    create: Callable[[], BaseAlgorithm],
    tensorboard_log: str | None = None,
) -> tuple[BaseAlgorithm, dict[str, Any] | None]:
    """
    The one way a training run starts, for experts and imitation runs alike.

    :param checkpoint: a checkpoint folder of :func:`save_checkpoint` (maybe absent)
    :param algo_cls: the algorithm class that saved it
    :param env: the environment to train on; its ``VecNormalize``, if any, gets the saved statistics
    :param create: makes a new algorithm when there is no complete checkpoint
    :param tensorboard_log: the resumed algorithm's TensorBoard folder
    :return: the algorithm (its step count restored) and the checkpoint's ``state.json``, ``None`` if new
    """
    recover(checkpoint)  # the trainer, the one writer, puts a half-finished swap right
    state = read_state(checkpoint)
    if state is None:
        return create(), None
    normalizer = unwrap_vec_wrapper(env, VecNormalize)
    if normalizer is not None:
        restore_normalizer(normalizer, checkpoint)
    model = algo_cls.load(Path(checkpoint) / MODEL, env=env, device="cpu", tensorboard_log=tensorboard_log)
    model.num_timesteps = state["num_timesteps"]
    return model, state


def learn_remaining(
    model: BaseAlgorithm, total_steps: int, callbacks: list[BaseCallback], progress_bar: bool, **kwargs: Any
) -> bool:
    """
    Train ``model`` (new or resumed) up to ``total_steps`` environment steps in all.

    :param callbacks: every callback of the run, a :class:`RunCheckpointCallback` among them
    :param kwargs: more keyword arguments of ``learn`` (``tb_log_name``)
    :return: whether the run reached ``total_steps`` (a callback may stop it earlier)
    """
    remaining = total_steps - model.num_timesteps
    if remaining > 0:
        model.learn(
            remaining, callback=CallbackList(callbacks), reset_num_timesteps=False, progress_bar=progress_bar, **kwargs
        )
    return model.num_timesteps >= total_steps


def load_policy(
    folder: Path, algo_cls: type[BaseAlgorithm], make_env: Callable[[], Any], clip: bool = True
) -> Callable[[np.ndarray], Any]:
    """
    :param folder: a checkpoint folder of :func:`save_checkpoint`
    :param algo_cls: the algorithm class that saved it (``TRPO``, ``PPO``)
    :param make_env: builds one environment of the task (to give the normaliser its shapes)
    :param clip: see :func:`~sb3_sail.experiments.evaluation.model_policy`
    :return: the deterministic policy on *raw* observations (normalised first if the run was)
    """
    from stable_baselines3.common.vec_env import DummyVecEnv

    complete = complete_generation(Path(folder))
    if complete is None:
        raise FileNotFoundError(f"No complete checkpoint in {folder} (no {STATE}).")
    folder = complete
    model = algo_cls.load(folder / MODEL, device="cpu")
    normalizer: VecNormalize | None = None
    if (folder / NORMALIZER).exists():
        normalizer = VecNormalize(DummyVecEnv([make_env]), training=False)
        restore_normalizer(normalizer, folder)
        normalizer.close()

    return model_policy(model, normalizer, clip)
