"""
SAIL-b with the paper's settings on a MuJoCo task: the wiring behind ``examples/<task>.py``.

Everything here is plain SB3 + sb3-sail, readable top to bottom:

1. load the shipped demonstrations, keep the first ``n_trajectories`` and every 20th pair;
2. ``UnclippedActions`` under each environment lets the reward see the policy's sampled
   actions (the environment still gets them clipped to the bounds), as in the paper's code:
   without it, SAIL-b's Ant policy drifted onto its bounds (``docs/results/mujoco/README.md``);
   ``--clip-actions`` leaves it out;
3. ``VecSAILWrapper`` replaces the reward (the environment's is kept in ``info``), then
   ``VecNormalize`` normalises the policy's observations only (as OpenAI baselines' policy did);
4. sb3-contrib's TRPO with OpenAI baselines' settings (the paper's) trains unchanged; the
   wrapper's callback trains the discriminator every ``n_G`` rollouts, on each of them;
5. before that, the policy's mean action is cloned from the demonstrations (``pretrain_policy``):
   not in the paper, but without it (and with the paper's one discriminator step per update)
   SAIL-b stood still on Hopper on some seeds (``docs/results/mujoco/screening.md``);
   ``--bc-init 0`` leaves it out;
6. the policy is evaluated on the environment's own reward, deterministically.

For checkpoints, resuming, training curves and the other methods use ``sb3-sail train``.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import gymnasium as gym
import numpy as np
import torch as th
from sb3_contrib import TRPO
from stable_baselines3.common.env_util import make_vec_env
from stable_baselines3.common.vec_env import VecNormalize

from sb3_sail import UnclippedActions, VecSAILWrapper, load_demos, pretrain_policy
from sb3_sail.experiments.hyperparams import paper_trpo_kwargs


def run(task: str, total_steps: int, n_trajectories: int, disc_lr: float, n_g: int) -> None:
    """Parse the command line and train SAIL-b on ``task`` with the given paper defaults."""
    parser = argparse.ArgumentParser(description=f"SAIL-b on {task} with the paper's settings.")
    parser.add_argument("--steps", type=int, default=total_steps, help="environment steps (default: the paper's, %(default)s)")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--n-envs", type=int, default=8)
    parser.add_argument("--demos", default=f"shipped:{task}", help="demonstrations .npz (default: the ones the package ships)")
    parser.add_argument("--eval-episodes", type=int, default=50)
    parser.add_argument("--bc-init", type=int, default=1000, help="behavioural-cloning steps first, 0: none")
    parser.add_argument(
        "--clip-actions", action="store_true", help="the reward sees the clipped actions (the default before 0.5)"
    )
    parser.add_argument("--save", type=Path, default=None, help="folder for the policy, normaliser and reward model")
    args = parser.parse_args()
    th.set_num_threads(1)  # small networks: threads cost more than they give

    demos = load_demos(args.demos)
    expert = demos.metadata.get("expert_return_mean", float(np.mean(demos.returns)))
    demos = demos.take(n_trajectories).subsample(every=20, seed=args.seed)
    print(f"{task}: {len(demos)} expert pairs from {n_trajectories} trajectories; expert return {expert:.1f}")

    # below the reward wrapper: the environment gets the clipped action, the reward the sampled one
    wrapper_class = None if args.clip_actions else UnclippedActions
    venv = VecSAILWrapper(
        make_vec_env(task, n_envs=args.n_envs, seed=args.seed, wrapper_class=wrapper_class),
        demos,
        method="sail-b",
        disc_kwargs={"learning_rate": disc_lr},
        seed=args.seed,
    )
    venv = VecNormalize(venv, norm_obs=True, norm_reward=False)
    # OpenAI baselines' TRPO, the paper's: 1024 steps per batch, max KL 0.01, 10 CG iterations,
    # CG damping 0.1, GAE lambda 0.97, 5 value iterations at lr 1e-3, 2 x 100 tanh networks
    model = TRPO("MlpPolicy", venv, seed=args.seed, **paper_trpo_kwargs(args.n_envs))
    if args.bc_init:
        pretrain_policy(model, demos, gradient_steps=args.bc_init, seed=args.seed)
    start = time.time()
    model.learn(args.steps, callback=venv.callback(train_freq=n_g), progress_bar=True)
    print(f"trained {args.steps} steps in {time.time() - start:.0f} s")

    venv.training = False  # freeze the normaliser for evaluation
    env = gym.make(task)  # the environment's own reward and termination
    if wrapper_class is not None:  # SB3's predict no longer clips to the real bounds
        env = UnclippedActions(env)
    returns = []
    for episode in range(args.eval_episodes):
        obs, _ = env.reset(seed=args.seed + 1000 + episode)
        done, total = False, 0.0
        while not done:
            action, _ = model.predict(venv.normalize_obs(obs), deterministic=True)
            obs, reward, terminated, truncated, _ = env.step(action)
            total += float(reward)
            done = terminated or truncated
        returns.append(total)
    print(f"SAIL-b: {np.mean(returns):.1f} ± {np.std(returns):.1f} over {args.eval_episodes} episodes (expert {expert:.1f})")
    if args.save is not None:
        args.save.mkdir(parents=True, exist_ok=True)
        model.save(args.save / "policy.zip")
        venv.save(str(args.save / "vecnormalize.pkl"))
        venv.venv.reward_model.save(args.save / "reward.pt")
        print(f"saved to {args.save}")
