"""
One run of one method on one task, described by a :class:`~sb3_sail.experiments.spec.RunSpec`: train,
evaluate on the environment's own reward, checkpoint, resume, write ``result.json``.

A run folder holds:

- ``spec.json``: the spec; ``result.json``: written atomically when the run is finished (the
  evaluations, the evaluation curve, the training episodes' lengths and returns);
- ``checkpoint/``: the latest policy, reward model (``reward.pt``), ``VecNormalize`` statistics,
  the evaluation curve so far (``state.json``), rewritten every ``checkpoint_every_s`` seconds
  and at the end (so it also holds the final policy);
- ``best/``: the policy and reward model of the best evaluation so far (the paper's "best
  policy"; its reward model is the snapshot for the goal-state analysis);
- ``tb/``: the TensorBoard log (``rollout/``, ``train/``, ``sail/``, ``eval/``).
"""

from __future__ import annotations

import os
import platform
import shutil
import time
import warnings
from pathlib import Path
from typing import Any

import numpy as np
import torch as th
from stable_baselines3.common.callbacks import BaseCallback
from stable_baselines3.common.env_util import make_vec_env
from stable_baselines3.common.off_policy_algorithm import OffPolicyAlgorithm
from stable_baselines3.common.vec_env import DummyVecEnv, VecNormalize

from sb3_sail.absorbing import ordinary_observation
from sb3_sail.callbacks import SAILReplayCallback
from sb3_sail.collapse import CollapseMonitor
from sb3_sail.compat import resolve_env_id
from sb3_sail.demos.demonstrations import Demonstrations
from sb3_sail.demos.rollouts import package_versions
from sb3_sail.envs.vec_wrapper import VecSAILWrapper
from sb3_sail.experiments.algorithms import make_algo
from sb3_sail.experiments.checkpoint import (
    RunCheckpointCallback,
    atomic_json,
    complete_generation,
    learn_remaining,
    load_policy,
    read_json,
    read_state,
    recover,
    resume_or_create,
    save_checkpoint,
)
from sb3_sail.experiments.environments import (
    TaskSpaces,
    env_maker,
    on_evaluation_env,
    task_spaces,
    training_env_id,
    training_env_maker,
    wrap_for_training,
)
from sb3_sail.experiments.evaluation import (
    EvalCurveCallback,
    Policy,
    TrainingEpisodesCallback,
    evaluate,
    model_policy,
    random_policy,
)
from sb3_sail.experiments.hyperparams import algo_class
from sb3_sail.experiments.lock import run_folder_lock
from sb3_sail.experiments.run_demos import expert_return, training_demos
from sb3_sail.experiments.spec import RunSpec, run_settings, uses_discriminator
from sb3_sail.experiments.threads import DEFAULT_THREADS, torch_threads
from sb3_sail.rewards.model import SAILReward

__all__ = ["load_run_policy", "machine", "read_result", "train"]

RESULT, SPEC, CHECKPOINT, BEST, REWARD = "result.json", "spec.json", "checkpoint", "best", "reward.pt"
#: an off-policy run's replay buffer in its checkpoint (rewards are relabelled, so it is all raw transitions)
REPLAY_BUFFER = "replay_buffer.pkl"
# Evaluation seeds far from the training seeds, the same for every method.
#: seed of a run's evaluation episodes along training (plus the run's seed)
CURVE_SEED, _RANDOM_SEED = 50_000, 200_000
#: seed of the first episode of a run's final evaluations (plus the run's seed); the later episodes continue its RNG
FINAL_SEED = 100_000


def _summary(returns: np.ndarray) -> dict[str, Any]:
    return {"mean": float(np.mean(returns)), "std": float(np.std(returns)), "returns": [float(r) for r in returns]}


def changed_settings(folder: str | Path, spec: RunSpec) -> list[str]:
    """:return: the settings in which the run already in ``folder`` differs from ``spec`` (none if there is no run)"""
    spec_file = Path(folder) / SPEC
    if not spec_file.exists():
        return []
    # Through RunSpec, so settings added in later versions take their defaults.
    saved, wanted = run_settings(read_json(spec_file)), run_settings(spec.to_dict())  # both as JSON gives them
    return sorted(k for k in set(saved) | set(wanted) if saved.get(k) != wanted.get(k))


def _check_folder(folder: Path, spec: RunSpec) -> None:
    changed = changed_settings(folder, spec)
    # A folder whose attempt failed before its first checkpoint holds nothing to keep: it takes the new settings.
    # (a best policy without a checkpoint cannot be resumed: an attempt that failed before its first checkpoint)
    started = read_state(folder / CHECKPOINT) is not None or (folder / RESULT).exists()
    if changed and started:
        raise ValueError(f"{folder} holds a run with other settings ({', '.join(changed)}); use another folder or delete it.")
    if changed:
        for suffix in ("", ".new", ".old"):  # the failed attempt's best policy was made with the old settings
            shutil.rmtree(folder / (BEST + suffix), ignore_errors=True)
    if changed or not (folder / SPEC).exists():
        folder.mkdir(parents=True, exist_ok=True)
        atomic_json(folder / SPEC, spec.to_dict())


def machine() -> dict[str, str]:
    """
    :return: the platform, the CPU and torch's CPU kernels, on which a seed's numbers depend besides the
        settings and the versions (docs/reproduce.md)
    """
    cpu = platform.processor() or platform.machine()
    try:
        with open("/proc/cpuinfo") as info:
            cpu = next((line.split(":", 1)[1].strip() for line in info if line.startswith("model name")), cpu)
    except OSError:
        pass
    return {"platform": platform.platform(), "cpu": cpu, "torch_cpu_capability": th.backends.cpu.get_cpu_capability()}


def read_result(folder: str | Path) -> dict[str, Any] | None:
    """:return: the ``result.json`` of a run folder, ``None`` while the run is unfinished"""
    path = Path(folder) / RESULT
    return read_json(path) if path.exists() else None


def train(
    spec: RunSpec,
    folder: str | Path,
    progress_bar: bool = False,
    checkpoint_every_s: float = 600.0,
    checkpoint_every_steps: int | None = None,
    callback: BaseCallback | None = None,
    threads: int | None = DEFAULT_THREADS,
) -> dict[str, Any] | None:
    """
    Run ``spec`` in ``folder``, resuming from ``folder/checkpoint`` if a previous attempt left
    one; a finished run (``result.json``) is returned as it is, not recomputed.

    At the end, the final policy and the best one (by the periodic evaluation) are each
    evaluated over ``spec.run.final_episodes`` deterministic episodes; so is a uniform random policy
    (the zero of the normalised score).

    :param spec: the run
    :param folder: its folder (created)
    :param progress_bar: show SB3's progress bar
    :param checkpoint_every_s: seconds between checkpoints
    :param checkpoint_every_steps: steps between checkpoints instead, if given
    :param callback: another callback; returning False stops the run after a checkpoint,
        leaving it unfinished (``None`` is returned)
    :param threads: torch threads while the run trains and evaluates (restored after); ``None``
        or 0: leave torch's setting (one thread per core) as it is
    :return: the result, also in ``folder/result.json``; ``None`` if stopped early
    """
    folder = Path(folder)
    task = task_spaces(spec)  # a bad id or a missing dependency: stopped before anything is written
    spec.check_budget()
    if folder.exists() and not folder.is_dir():
        raise NotADirectoryError(f"{folder} is a file, not a run folder: give another folder.")
    if folder.is_symlink() and not folder.exists():
        raise FileNotFoundError(
            f"{folder} is a symbolic link to {os.readlink(folder)}, which does not exist: create it, or give another folder."
        )
    with torch_threads(threads), run_folder_lock(folder):
        return _train(spec, task, folder, progress_bar, checkpoint_every_s, checkpoint_every_steps, callback)


def _train(
    spec: RunSpec,
    task: TaskSpaces,
    folder: Path,
    progress_bar: bool,
    checkpoint_every_s: float,
    checkpoint_every_steps: int | None,
    callback: BaseCallback | None,
) -> dict[str, Any] | None:
    for generation in (CHECKPOINT, BEST):  # under the lock: this process is the folder's one writer
        recover(folder / generation)
    _check_folder(folder, spec)
    finished = read_result(folder)
    if finished is not None:
        return finished
    demos, used = training_demos(spec, task)  # checked whole, before any is cut or clipped
    print(
        f"{spec.name}: {len(used):,} expert pairs of {len(demos):,} ({used.n_trajectories} of {demos.n_trajectories} "
        f"trajectories"
        + (f", subsampled every {spec.demos.subsample}" if spec.demos.subsample > 1 else "")
        + f") from {spec.demos.path}"
    )
    # Known before training, so a file without returns cannot fail the run at its end.
    expert = expert_return(demos)
    if expert["mean"] is None:
        print(f"{spec.demos.path} has no returns: the expert's score is unknown, results are not normalised")
    make_env = env_maker(spec)
    # Before training too: the collapse monitor scores the policy's evaluations with it (in the task's own bounds).
    random_actions = random_policy(task.real_action_space, spec.seed)
    random = _summary(evaluate(make_env, random_actions, 10, _RANDOM_SEED + spec.seed))
    start = time.monotonic()
    outcome: dict[str, Any] | None
    if spec.method == "bc":
        outcome = _train_bc(spec, task, folder, used)
    else:
        scale = (expert["mean"], random["mean"])
        outcome = _train_rl(spec, folder, used, scale, progress_bar, checkpoint_every_s, checkpoint_every_steps, callback)
    if outcome is None:
        return None
    result = {
        "spec": spec.to_dict(),
        "env_id": resolve_env_id(spec.task.id),
        "train_env_id": training_env_id(spec),
        "demo_pairs": len(used),
        "expert": expert,
        "random": random,
        "final": _summary(
            evaluate(make_env, load_run_policy(folder, "final"), spec.run.final_episodes, FINAL_SEED + spec.seed)
        ),
        "best": _summary(evaluate(make_env, load_run_policy(folder, "best"), spec.run.final_episodes, FINAL_SEED + spec.seed)),
        "versions": package_versions(),
        "machine": machine(),
        **outcome,
    }
    result["best"]["at"] = outcome["best_at"]
    # this attempt from the start, plus the training time of attempts before a resume
    result["wall_s"] = result.pop("previous_wall_s") + time.monotonic() - start
    atomic_json(folder / RESULT, result)
    return result


def _train_rl(
    spec: RunSpec,
    folder: Path,
    used: Demonstrations,
    scale: tuple[float | None, float],
    progress_bar: bool,
    checkpoint_every_s: float,
    checkpoint_every_steps: int | None,
    callback: BaseCallback | None,
) -> dict[str, Any] | None:
    """:param scale: the returns of the expert (``None``: unknown) and of a random policy, which score the run"""
    venv = make_vec_env(
        training_env_id(spec),
        n_envs=spec.algo.n_envs,
        seed=spec.seed,
        vec_env_cls=DummyVecEnv,
        env_kwargs=spec.task.env_kwargs,
        wrapper_class=lambda env: wrap_for_training(spec, env),
    )
    checkpoint = folder / CHECKPOINT
    state = read_state(checkpoint)
    # On-policy, the wrapper's callback rewards each rollout; off-policy, the replay buffer relabels each batch
    # and the environment keeps its own reward (which the algorithm never sees).
    # (off-policy, SAILReplayCallback makes a new run's reward model when training starts, as for a user)
    loaded = SAILReward.load(checkpoint / REWARD) if state is not None else None
    sail: VecSAILWrapper | None = None
    if loaded is not None and not spec.off_policy:
        sail = VecSAILWrapper(
            venv, reward_model=loaded, absorbing=spec.reward.absorbing, sampled_actions=spec.recipe.sampled_actions
        )
    elif not spec.off_policy:
        sail = VecSAILWrapper(
            venv,
            used,
            spec.method,
            seed=spec.seed,
            sampled_actions=spec.recipe.sampled_actions,
            expert_actions=spec.recipe.expert_actions,
            **_reward_kwargs(spec),
        )
    inner: Any = venv if sail is None else sail
    env: Any = VecNormalize(inner, norm_obs=True, norm_reward=False, gamma=spec.algo.gamma) if spec.algo.normalize else inner
    tb = str(folder / "tb")
    model, state = resume_or_create(checkpoint, algo_class(spec.algo.name), env, lambda: make_algo(spec, env, tb), tb)
    if state is not None:
        print(f"resuming {spec.name} from {model.num_timesteps} steps")
        if spec.off_policy:
            assert isinstance(model, OffPolicyAlgorithm)
            model.load_replay_buffer(checkpoint / REPLAY_BUFFER)
    elif spec.recipe.clone_steps:  # the wrapper's callback clones when training starts
        print(f"{spec.name}: the policy starts from a clone of the demonstrations ({spec.recipe.clone_steps} steps)")
    state = state or {"curve": [], "best": None, "best_at": None, "train_wall_s": 0.0}
    episodes = TrainingEpisodesCallback(state.get("episodes"))

    def reward_model() -> SAILReward:
        return sail.reward_model if sail is not None else replay.reward_model

    def save_reward(f: Path) -> None:
        reward_model().save(f / REWARD)

    def save_resumable(f: Path) -> None:  # resuming an off-policy run needs its buffer too; best/ does not
        save_reward(f)
        if isinstance(model, OffPolicyAlgorithm):
            model.save_replay_buffer(f / REPLAY_BUFFER)

    best_at = [state["best_at"]]
    monitor = CollapseMonitor(expert_return=scale[0], random_return=scale[1])
    monitor.restore(state.get("collapse", []))
    for steps, mean, _ in state["curve"]:
        monitor.evaluation(int(steps), mean)

    def on_best(mean: float) -> None:
        best_at[0] = int(model.num_timesteps)
        save_checkpoint(model, folder / BEST, save_reward, eval_return_mean=mean)

    evaluations = EvalCurveCallback(
        env_maker(spec),
        spec.eval_interval,
        spec.run.eval_episodes,
        CURVE_SEED + spec.seed,
        on_best,
        curve=state["curve"],
        best=state["best"] if state["best"] is not None else -np.inf,
        verbose=1,
        obs_transform=ordinary_observation if spec.reward.absorbing else None,
        on_evaluation=monitor.evaluation,
    )
    started, wall_before = time.monotonic(), state["train_wall_s"]

    def run_state() -> dict[str, Any]:
        return {
            "curve": evaluations.curve,
            "best": None if not np.isfinite(evaluations.best) else evaluations.best,
            "best_at": best_at[0],
            "train_wall_s": wall_before + time.monotonic() - started,
            "episodes": episodes.history,
            "collapse": monitor.reports,
        }

    checkpoints = RunCheckpointCallback(
        checkpoint, checkpoint_every_s, checkpoint_every_steps, extra=save_resumable, state=run_state
    )
    if sail is None:
        reward_kwargs = {**_reward_kwargs(spec), "seed": spec.seed}
        made: dict[str, Any] = {"expert_demos": used, "method": spec.method, "reward_kwargs": reward_kwargs}
        replay = SAILReplayCallback(loaded, train_freq=spec.reward.train_freq, collapse=monitor, **({} if loaded else made))
        sail_callback: BaseCallback = replay
    else:
        sail_callback = sail.callback(
            train_freq=spec.reward.train_freq,
            rollouts=spec.reward.rollouts,
            collapse=monitor,
            clone_steps=spec.recipe.clone_steps,
            pull_steps=spec.recipe.pull_steps,
            pull_fade=spec.recipe.pull_fade,
            seed=spec.seed,
        )
    # evaluations first: the one at the end of training comes before the SAIL callback's judgement of it
    callbacks: list[BaseCallback] = [evaluations, sail_callback, episodes, checkpoints]
    callbacks += [callback] if callback is not None else []
    finished = learn_remaining(model, spec.run.total_steps, callbacks, progress_bar, tb_log_name=spec.method)
    env.close()
    if not finished:
        return None
    final = run_state()
    return {
        "steps": int(model.num_timesteps),
        "curve": final["curve"],
        "curve_unit": "steps",
        "train_episodes": final["episodes"],
        # what the collapse monitor said (sb3_sail.CollapseMonitor): kind, step, message
        "collapse": final["collapse"],
        "best_at": best_at[0],
        "train_wall_s": final["train_wall_s"],
        "previous_wall_s": wall_before,
        "sigma": reward_model().sigma,
        # what a resumed run must match an uninterrupted one in
        "policy_updates": int(model._n_updates),
        "disc_updates": reward_model().n_disc_updates,
    }


def _reward_kwargs(spec: RunSpec) -> dict[str, Any]:
    """:return: the keyword arguments of a new run's reward model besides demonstrations, method and seed"""
    reward_kwargs: dict[str, Any] = dict(spec.reward.kwargs, absorbing=spec.reward.absorbing)
    if uses_discriminator(spec.method):  # the spec's learning rate and the recipe's penalty, under what was given
        disc_kwargs = {"learning_rate": spec.reward.disc_lr, "grad_penalty": spec.recipe.grad_penalty}
        reward_kwargs["disc_kwargs"] = {**disc_kwargs, **reward_kwargs.get("disc_kwargs", {})}
    return reward_kwargs


def _train_bc(spec: RunSpec, task: TaskSpaces, folder: Path, used: Demonstrations) -> dict[str, Any]:
    from sb3_sail.experiments.bc import make_bc_trainer

    make_env = env_maker(spec)
    started = time.monotonic()
    trainer = make_bc_trainer(used, task.observation_space, task.action_space, seed=spec.seed)
    chunk = max(1, spec.algo.bc_batches // 10)  # 10 evaluations: BC's training curve and best policy
    curve: list[list[float]] = []
    best, best_at = -np.inf, 0
    for done in range(chunk, spec.algo.bc_batches + 1, chunk):
        with warnings.catch_warnings():
            # imitation's BC logs a tensor that requires grad as a float: a harmless warning per batch
            warnings.filterwarnings("ignore", message="Converting a tensor with requires_grad=True", category=UserWarning)
            trainer.train(n_batches=chunk, progress_bar=False)
        returns = evaluate(make_env, model_policy(trainer.policy), spec.run.eval_episodes, CURVE_SEED + spec.seed)
        curve.append([done, float(np.mean(returns)), float(np.std(returns))])
        if curve[-1][1] > best:
            best, best_at = curve[-1][1], done
            _save_bc(trainer.policy, folder / BEST, best_at, eval_return_mean=best)
    _save_bc(trainer.policy, folder / CHECKPOINT, int(curve[-1][0]))
    return {
        "steps": 0,
        "curve": curve,
        "curve_unit": "batches",
        "best_at": best_at,
        "train_wall_s": time.monotonic() - started,
        "previous_wall_s": 0.0,
        "sigma": None,
    }


def _save_bc(policy: Any, folder: Path, batches: int, **state: Any) -> None:
    folder.mkdir(parents=True, exist_ok=True)
    th.save(policy.state_dict(), folder / "policy.tmp.pt")
    os.replace(folder / "policy.tmp.pt", folder / "policy.pt")
    atomic_json(folder / "state.json", {"num_timesteps": 0, "bc_batches": batches, **state})


def load_run_policy(folder: str | Path, which: str = "best") -> Policy:
    """
    :param folder: a run folder of :func:`train`
    :param which: ``"best"`` (best evaluation during training) or ``"final"`` (the last policy)
    :return: the deterministic policy on raw observations
    """
    if which not in ("best", "final"):
        raise ValueError(f"which must be 'best' or 'final', got {which!r}.")
    folder = Path(folder)
    if not (folder / SPEC).exists():
        raise FileNotFoundError(f"{folder} is not a run folder (no {SPEC}).")
    spec = RunSpec.from_dict(read_json(folder / SPEC))
    sub = folder / (BEST if which == "best" else CHECKPOINT)
    make_env = env_maker(spec)
    if spec.method != "bc":
        return on_evaluation_env(spec, load_policy(sub, algo_class(spec.algo.name), training_env_maker(spec)))
    from sb3_sail.experiments.bc import make_bc_policy

    with make_env() as probe:
        policy = make_bc_policy(probe.observation_space, probe.action_space)
    complete = complete_generation(sub)
    if complete is None:
        raise FileNotFoundError(f"No complete checkpoint in {sub}.")
    policy.load_state_dict(th.load(complete / "policy.pt", map_location="cpu", weights_only=True))
    return model_policy(policy)
