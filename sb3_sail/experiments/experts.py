"""
Training expert policies to record demonstrations from, with checkpoints and resume.

The hyperparameters are rl-baselines3-zoo's published TRPO ones for gymnasium's MuJoCo ``-v4``
tasks (``rl_zoo3/hyperparams/trpo.yml``, identical for all six: observation normalisation,
2048 steps per batch, GAE 0.95, 25 CG steps, CG damping 0.1, 20 critic updates, lr 1e-3).
The zoo collects the batch with 2 environments of 1024 steps; here 8 environments of 256 steps
give the same batch of 2048 with more throughput on a multi-core machine.
"""

from __future__ import annotations

import os
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np
from sb3_contrib import TRPO
from stable_baselines3.common.base_class import BaseAlgorithm
from stable_baselines3.common.callbacks import BaseCallback, EvalCallback
from stable_baselines3.common.env_util import make_vec_env
from stable_baselines3.common.off_policy_algorithm import OffPolicyAlgorithm
from stable_baselines3.common.vec_env import VecNormalize

from sb3_sail.compat import resolve_env_id
from sb3_sail.experiments.checkpoint import (
    RunCheckpointCallback,
    learn_remaining,
    load_policy,
    read_state,
    resume_or_create,
    save_checkpoint,
)
from sb3_sail.experiments.threads import DEFAULT_THREADS, torch_threads

__all__ = [
    "EXPERT_HYPERPARAMS",
    "OFFPOLICY_EXPERT_HYPERPARAMS",
    "SaveBest",
    "expert_folder",
    "load_expert",
    "refill_buffer",
    "train_expert",
    "train_offpolicy_expert",
]

_ZOO_TRPO_MUJOCO: dict[str, Any] = dict(
    batch_size=128,
    gamma=0.99,
    gae_lambda=0.95,
    sub_sampling_factor=1,
    cg_max_steps=25,
    cg_damping=0.1,
    n_critic_updates=20,
    learning_rate=1e-3,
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

#: Per task: rl-baselines3-zoo's SAC / TQC settings (``sac.yml``, ``tqc.yml``; Humanoid-v3's: SB3's
#: defaults but 10,000 random steps first) and the zoo's step budget. TRPO's 2M steps on Humanoid
#: gave an expert that falls after 181 steps; off-policy learners walk within about 1M.
OFFPOLICY_EXPERT_HYPERPARAMS: dict[str, dict[str, Any]] = {
    "Humanoid-v4": dict(total_steps=2_000_000, kwargs=dict(learning_starts=10_000)),
}

CHECKPOINT = "checkpoint"
BEST = "best"


class SaveBest(BaseCallback):
    """
    For ``EvalCallback(callback_on_new_best=...)``: save the policy that just set a new best
    evaluation return into ``folder/best``, with that return in its ``state.json``.
    TRPO's last policy is often not its best (a Hopper that walked at 1.8M steps fell at 3M).
    """

    def __init__(self, folder: Path, **state: Any) -> None:
        super().__init__()
        self.folder, self.state = Path(folder) / BEST, state

    def _on_step(self) -> bool:
        assert isinstance(self.parent, EvalCallback)
        save_checkpoint(
            self.model,
            self.folder,
            eval_return_mean=float(self.parent.best_mean_reward),
            eval_episodes=self.parent.n_eval_episodes,
            **self.state,
        )
        return True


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
    eval_every: int | None = 50_000,
    eval_episodes: int = 5,
    threads: int | None = DEFAULT_THREADS,
    policy_kwargs: dict[str, Any] | None = None,
) -> TRPO:
    """
    Train (or resume training) a TRPO expert with the zoo's hyperparameters.

    A run resumes from ``folder/checkpoint`` when it exists, continuing the step count, so a
    stopped job started again with the same arguments ends where an unstopped one would have.
    The last policy is ``folder/checkpoint/model.zip`` with ``vecnormalize.npz``; every
    ``eval_every`` steps the policy is evaluated over ``eval_episodes`` deterministic episodes
    (environment return, on a separate environment) and the best so far is kept in ``folder/best``,
    which :func:`load_expert` prefers.

    :param env_id: a task of :data:`EXPERT_HYPERPARAMS`
    :param folder: output folder
    :param total_steps: environment steps in all; default: the zoo's budget
    :param n_envs: environments collecting each batch (of :data:`EXPERT_HYPERPARAMS`' size)
    :param seed: seed of the environments and the algorithm
    :param checkpoint_every_s: seconds between checkpoints
    :param checkpoint_every_steps: steps between checkpoints instead, if given
    :param progress_bar: show SB3's progress bar
    :param callback: another callback to run (returning False stops training, after a checkpoint)
    :param eval_every: steps between evaluations (``None``: no evaluation, no ``best``)
    :param eval_episodes: episodes per evaluation
    :param threads: torch threads while training (restored after); ``None`` or 0: torch's setting
    :param policy_kwargs: passed to TRPO, e.g. ``{"net_arch": [256, 256]}`` for a second expert
        unlike the first (default: SB3's two layers of 64)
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

    def create() -> TRPO:
        return TRPO(
            "MlpPolicy",
            venv,
            n_steps=spec["batch"] // n_envs,
            seed=seed,
            device="cpu",
            policy_kwargs=policy_kwargs,
            **spec["kwargs"],
        )

    loaded, state = resume_or_create(folder / CHECKPOINT, TRPO, venv, create)
    assert isinstance(loaded, TRPO)
    model = loaded
    if state is not None:
        print(f"resuming {env_id} from {model.num_timesteps} steps")
    if model.num_timesteps < total_steps:
        callbacks: list[BaseCallback] = [
            RunCheckpointCallback(folder / CHECKPOINT, checkpoint_every_s, checkpoint_every_steps)
        ]
        if eval_every:
            callbacks.append(_best_keeper(env_id, folder, seed, eval_every // n_envs, eval_episodes))
        callbacks += [callback] if callback is not None else []
        with torch_threads(threads):
            learn_remaining(model, total_steps, callbacks, progress_bar)
    return model


def refill_buffer(model: OffPolicyAlgorithm, steps: int) -> None:
    """
    Fill ``model``'s replay buffer with ``steps`` transitions of its own stochastic policy, with no
    gradient step: a resumed off-policy run whose buffer was not saved (a million Humanoid
    transitions are 3 GB) starts from its policy's recent experience instead of an empty buffer.

    :param model: an off-policy algorithm with its environment
    :param steps: environment steps to collect (per environment of a vectorised one)
    """
    env = model.get_env()
    assert env is not None and model.replay_buffer is not None
    obs = env.reset()
    for _ in range(steps):
        actions, _ = model.predict(obs, deterministic=False)  # type: ignore[arg-type]
        new_obs, rewards, dones, infos = env.step(actions)
        next_obs = np.array(new_obs, copy=True)
        for i, done in enumerate(dones):
            if done and infos[i].get("terminal_observation") is not None:
                next_obs[i] = infos[i]["terminal_observation"]
        # the buffer holds actions scaled to [-1, 1], as SB3's own collection stores them; it reads
        # time-limit truncations from the infos itself
        model.replay_buffer.add(obs, next_obs, model.policy.scale_action(actions), rewards, dones, infos)  # type: ignore[arg-type]
        obs = new_obs


def train_offpolicy_expert(
    env_id: str,
    folder: str | os.PathLike,
    total_steps: int | None = None,
    algo: str = "sac",
    seed: int = 0,
    checkpoint_every_s: float = 600.0,
    refill_steps: int = 10_000,
    progress_bar: bool = False,
    eval_every: int | None = 50_000,
    eval_episodes: int = 5,
    threads: int | None = DEFAULT_THREADS,
) -> OffPolicyAlgorithm:
    """
    Train (or resume training) a SAC or TQC expert with the zoo's settings, on one environment.

    Checkpoints (:func:`save_checkpoint`) hold the policy, the critics, their optimisers and the
    entropy coefficient, not the replay buffer: a resumed run first refills its buffer with
    ``refill_steps`` steps of its own policy (:func:`refill_buffer`), which count as steps of the run.
    The best policy so far is kept in ``folder/best`` as :func:`train_expert` keeps it.

    :param env_id: a task of :data:`OFFPOLICY_EXPERT_HYPERPARAMS`
    :param folder: output folder
    :param total_steps: environment steps in all; default: the zoo's budget
    :param algo: ``"sac"`` (SB3) or ``"tqc"`` (sb3-contrib)
    :param seed: seed of the environment and the algorithm
    :param checkpoint_every_s: seconds between checkpoints
    :param refill_steps: steps of the policy put into the empty buffer of a resumed run
    :param progress_bar: show SB3's progress bar
    :param eval_every: steps between evaluations (``None``: no evaluation, no ``best``)
    :param eval_episodes: episodes per evaluation
    :param threads: torch threads while training (restored after); ``None`` or 0: torch's setting
    """
    from sb3_contrib import TQC
    from stable_baselines3 import SAC

    env_id = resolve_env_id(env_id)
    if env_id not in OFFPOLICY_EXPERT_HYPERPARAMS:
        raise ValueError(f"No off-policy expert settings for {env_id!r}; known: {', '.join(OFFPOLICY_EXPERT_HYPERPARAMS)}.")
    classes: dict[str, type[OffPolicyAlgorithm]] = {"sac": SAC, "tqc": TQC}
    if algo not in classes:
        raise ValueError(f"algo must be one of {', '.join(classes)}, got {algo!r}.")
    spec = OFFPOLICY_EXPERT_HYPERPARAMS[env_id]
    total_steps = int(total_steps or spec["total_steps"])
    folder = Path(folder)
    venv = make_vec_env(env_id, n_envs=1, seed=seed)

    def create() -> OffPolicyAlgorithm:
        return classes[algo]("MlpPolicy", venv, seed=seed, device="cpu", **spec["kwargs"])

    loaded, state = resume_or_create(folder / CHECKPOINT, classes[algo], venv, create)
    assert isinstance(loaded, OffPolicyAlgorithm)
    model = loaded
    if model.num_timesteps < total_steps:
        with torch_threads(threads):
            if state is not None:
                start = time.monotonic()
                refill_buffer(model, refill_steps)
                model.num_timesteps += refill_steps
                print(
                    f"resumed {env_id} ({algo}) at {state['num_timesteps']:,} steps; refilled the buffer with "
                    f"{refill_steps:,} steps of the policy in {time.monotonic() - start:.0f} s"
                )
            callbacks: list[BaseCallback] = [
                RunCheckpointCallback(folder / CHECKPOINT, checkpoint_every_s, state=lambda: {"algo": algo})
            ]
            if eval_every:
                callbacks.append(_best_keeper(env_id, folder, seed, eval_every, eval_episodes, normalize=False, algo=algo))
            learn_remaining(model, total_steps, callbacks, progress_bar)
    return model


def _best_keeper(
    env_id: str, folder: Path, seed: int, eval_freq: int, episodes: int, normalize: bool = True, **state: Any
) -> EvalCallback:
    if normalize:
        eval_env: Any = _make_env(env_id, 1, seed + 10_000)
        eval_env.training, eval_env.norm_reward = False, False
    else:
        eval_env = make_vec_env(env_id, n_envs=1, seed=seed + 10_000)
    keeper = EvalCallback(
        eval_env,
        callback_on_new_best=SaveBest(folder, **state),
        n_eval_episodes=episodes,
        eval_freq=max(eval_freq, 1),
        verbose=0,
    )
    best = read_state(folder / BEST)
    if best is not None:  # a resumed run must beat the best of the run before it
        keeper.best_mean_reward = best["eval_return_mean"]
    return keeper


def expert_folder(folder: str | os.PathLike) -> Path:
    """:return: ``folder/best`` if :func:`train_expert` kept one, else ``folder/checkpoint``"""
    best = Path(folder) / BEST
    return best if read_state(best) is not None else Path(folder) / CHECKPOINT


def load_expert(folder: str | os.PathLike, env_id: str, clip: bool = True) -> Callable[[np.ndarray], np.ndarray]:
    """
    :param folder: the folder of :func:`train_expert` (its best policy is used if it kept one)
    :param env_id: the task, to rebuild the normaliser's shapes
    :param clip: clip the action to the action space, as SB3's ``predict`` does; ``False``: the
        Gaussian's mean as the policy produced it, which may lie beyond the bounds
    :return: a deterministic policy on *raw* observations (it normalises them itself)
    """
    from sb3_contrib import TQC
    from stable_baselines3 import SAC

    env_id = resolve_env_id(env_id)
    state = read_state(expert_folder(folder)) or {}
    classes: dict[str, type[BaseAlgorithm]] = {"trpo": TRPO, "sac": SAC, "tqc": TQC}
    algo_cls = classes[state.get("algo", "trpo")]
    return load_policy(expert_folder(folder), algo_cls, lambda: gym.make(env_id), clip)
