"""
Training expert policies to record demonstrations from, with checkpoints and resume.

The hyperparameters are rl-baselines3-zoo's published TRPO ones for gymnasium's MuJoCo ``-v4``
tasks (``rl_zoo3/hyperparams/trpo.yml``, identical for all six: observation normalisation,
2048 steps per batch, GAE 0.95, 25 CG steps, CG damping 0.1, 20 critic updates, lr 1e-3).
The zoo collects the batch with 2 environments of 1024 steps; here 8 environments of 256 steps
give the same batch of 2048 with more throughput on a multi-core machine.
"""

from __future__ import annotations

import json
import os
import time
from pathlib import Path
from typing import Any, Callable

import numpy as np
from sb3_contrib import TRPO
from stable_baselines3.common.callbacks import BaseCallback, CallbackList
from stable_baselines3.common.env_util import make_vec_env
from stable_baselines3.common.vec_env import VecNormalize

from sb3_sail.compat import resolve_env_id

__all__ = ["EXPERT_HYPERPARAMS", "CheckpointCallback", "train_expert", "load_expert", "normalizer_stats"]

_ZOO_TRPO_MUJOCO: dict[str, Any] = dict(
    batch_size=128, gamma=0.99, gae_lambda=0.95, sub_sampling_factor=1, cg_max_steps=25, cg_damping=0.1, n_critic_updates=20, learning_rate=1e-3
)

#: Per task: the zoo's TRPO hyperparameters, its step budget and the batch size (n_envs * n_steps).
EXPERT_HYPERPARAMS: dict[str, dict[str, Any]] = {
    "Hopper-v4": dict(total_steps=1_000_000, batch=2048, kwargs=_ZOO_TRPO_MUJOCO),
    "Reacher-v4": dict(total_steps=1_000_000, batch=2048, kwargs=_ZOO_TRPO_MUJOCO),
    "HalfCheetah-v4": dict(total_steps=1_000_000, batch=2048, kwargs={**_ZOO_TRPO_MUJOCO, "target_kl": 0.04}),
    "Walker2d-v4": dict(total_steps=1_000_000, batch=2048, kwargs=_ZOO_TRPO_MUJOCO),
    "Ant-v4": dict(total_steps=1_000_000, batch=2048, kwargs=_ZOO_TRPO_MUJOCO),
    "Humanoid-v4": dict(total_steps=2_000_000, batch=2048, kwargs=_ZOO_TRPO_MUJOCO),
}

CHECKPOINT = "checkpoint"


def normalizer_stats(venv: VecNormalize) -> dict[str, np.ndarray]:
    """:return: ``VecNormalize``'s observation statistics as plain arrays (saved without pickle)"""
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


def _restore_stats(venv: VecNormalize, stats: dict[str, np.ndarray]) -> None:
    venv.obs_rms.mean, venv.obs_rms.var, venv.obs_rms.count = stats["obs_mean"], stats["obs_var"], float(stats["obs_count"])
    venv.ret_rms.mean, venv.ret_rms.var, venv.ret_rms.count = stats["ret_mean"], stats["ret_var"], float(stats["ret_count"])


def _atomic_json(path: Path, data: dict[str, Any]) -> None:
    tmp = path.with_suffix(".tmp")
    tmp.write_text(json.dumps(data, indent=2))
    os.replace(tmp, path)


class CheckpointCallback(BaseCallback):
    """
    Save the model, its ``VecNormalize`` statistics and the step count every ``every_s``
    seconds (and at the end), each file written atomically, the step count last.

    :param folder: where the ``checkpoint`` folder is written
    :param every_s: seconds between checkpoints
    :param every_steps: or, if given, environment steps between checkpoints
    """

    def __init__(self, folder: Path, every_s: float = 600.0, every_steps: int | None = None, verbose: int = 0) -> None:
        super().__init__(verbose)
        self.folder, self.every_s, self.every_steps = Path(folder) / CHECKPOINT, every_s, every_steps
        self._last_time, self._last_steps = time.monotonic(), 0
        self.n_saved = 0

    def _on_training_start(self) -> None:
        self._last_steps = self.num_timesteps

    def _on_step(self) -> bool:
        due = (
            self.num_timesteps - self._last_steps >= self.every_steps
            if self.every_steps is not None
            else time.monotonic() - self._last_time >= self.every_s
        )
        if due:
            self.save()
        return True

    def _on_training_end(self) -> None:
        self.save()

    def save(self) -> None:
        self.folder.mkdir(parents=True, exist_ok=True)
        self.model.save(self.folder / "model.tmp.zip")
        os.replace(self.folder / "model.tmp.zip", self.folder / "model.zip")
        venv = self.model.get_env()
        if isinstance(venv, VecNormalize):
            np.savez(self.folder / "vecnormalize.tmp.npz", **normalizer_stats(venv))
            os.replace(self.folder / "vecnormalize.tmp.npz", self.folder / "vecnormalize.npz")
        _atomic_json(self.folder / "state.json", {"num_timesteps": int(self.num_timesteps)})
        self._last_time, self._last_steps = time.monotonic(), self.num_timesteps
        self.n_saved += 1
        if self.verbose:
            print(f"checkpoint at {self.num_timesteps} steps in {self.folder}")


def _make_env(env_id: str, n_envs: int, seed: int) -> VecNormalize:
    return VecNormalize(make_vec_env(env_id, n_envs=n_envs, seed=seed), norm_obs=True, norm_reward=True)


def train_expert(
    env_id: str,
    folder: str | os.PathLike,
    total_steps: int | None = None,
    n_envs: int = 8,
    seed: int = 0,
    checkpoint_every_s: float = 600.0,
    checkpoint_every_steps: int | None = None,
    progress_bar: bool = False,
    callback: BaseCallback | None = None,
) -> TRPO:
    """
    Train (or resume training) a TRPO expert with the zoo's hyperparameters.

    A run resumes from ``folder/checkpoint`` when it exists, continuing the step count, so a
    stopped job started again with the same arguments ends where an unstopped one would have.
    The final policy is ``folder/checkpoint/model.zip`` with ``vecnormalize.npz``.

    :param env_id: a task of :data:`EXPERT_HYPERPARAMS`
    :param folder: output folder
    :param total_steps: environment steps in all; default: the zoo's budget
    :param n_envs: environments collecting each batch (of :data:`EXPERT_HYPERPARAMS`' size)
    :param seed: seed of the environments and the algorithm
    :param checkpoint_every_s: seconds between checkpoints
    :param checkpoint_every_steps: steps between checkpoints instead, if given
    :param progress_bar: show SB3's progress bar
    :param callback: another callback to run (returning False stops training, after a checkpoint)
    """
    env_id = resolve_env_id(env_id)
    if env_id not in EXPERT_HYPERPARAMS:
        raise ValueError(f"No expert hyperparameters for {env_id!r}; known: {', '.join(EXPERT_HYPERPARAMS)}.")
    spec = EXPERT_HYPERPARAMS[env_id]
    total_steps = int(total_steps or spec["total_steps"])
    if spec["batch"] % n_envs:
        raise ValueError(f"n_envs={n_envs} must divide the batch of {spec['batch']} steps.")
    folder = Path(folder)
    venv = _make_env(env_id, n_envs, seed)
    state_file = folder / CHECKPOINT / "state.json"
    if state_file.exists():
        done = json.loads(state_file.read_text())["num_timesteps"]
        stats_file = folder / CHECKPOINT / "vecnormalize.npz"
        if stats_file.exists():
            with np.load(stats_file, allow_pickle=False) as stats:
                _restore_stats(venv, dict(stats))
        model = TRPO.load(folder / CHECKPOINT / "model.zip", env=venv, device="cpu")
        model.num_timesteps = done
        print(f"resuming {env_id} from {done} steps")
    else:
        model = TRPO("MlpPolicy", venv, n_steps=spec["batch"] // n_envs, seed=seed, device="cpu", **spec["kwargs"])
    checkpoints = CheckpointCallback(folder, checkpoint_every_s, checkpoint_every_steps)
    remaining = total_steps - model.num_timesteps
    if remaining > 0:
        callbacks = CallbackList([checkpoints] + ([callback] if callback is not None else []))
        model.learn(remaining, callback=callbacks, reset_num_timesteps=False, progress_bar=progress_bar)
    return model


def load_expert(folder: str | os.PathLike, env_id: str) -> Callable[[np.ndarray], np.ndarray]:
    """
    :param folder: the folder of :func:`train_expert`
    :param env_id: the task, to rebuild the normaliser's shapes
    :return: a deterministic policy on *raw* observations (it normalises them itself)
    """
    folder = Path(folder) / CHECKPOINT
    model = TRPO.load(folder / "model.zip", device="cpu")
    venv = _make_env(resolve_env_id(env_id), 1, 0)
    stats_file = folder / "vecnormalize.npz"
    if stats_file.exists():
        with np.load(stats_file, allow_pickle=False) as stats:
            _restore_stats(venv, dict(stats))
    venv.training = False
    venv.close()

    def policy(obs: np.ndarray) -> np.ndarray:
        action, _ = model.predict(venv.normalize_obs(obs), deterministic=True)
        return action

    return policy
