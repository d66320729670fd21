"""
Off-policy SAIL-b: SB3's SAC, unchanged, on Hopper-v4 from the shipped demonstrations
(4 trajectories, every 20th pair). The replay buffer relabels each sampled batch with the
current learned reward; the callback trains the discriminator once per environment step
(Discriminator-Actor-Critic's schedule). With ``--absorbing``, true terminations are stored as
transitions into DAC's absorbing state.

    python examples/sac_hopper.py --steps 300000 --absorbing
    python examples/sac_hopper.py --method gail --absorbing     # DAC's reward

Needs the mujoco extra: ``pip install "sb3-sail[mujoco]"``. SAC takes a gradient step per
environment step, so it is many times slower per step than TRPO (``benchmarks/overhead.py
--algo sac`` measures it with and without the learned reward).
"""

from __future__ import annotations

import argparse
from pathlib import Path

import gymnasium as gym
import numpy as np
import torch as th
from stable_baselines3 import SAC
from stable_baselines3.common.evaluation import evaluate_policy
from stable_baselines3.common.monitor import Monitor

from sb3_sail import METHODS, AbsorbingIndicatorWrapper, SAILReplayBuffer, SAILReplayCallback, SAILReward, load_demos


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--steps", type=int, default=300_000)
    parser.add_argument("--method", default="sail-b", choices=METHODS)
    parser.add_argument("--absorbing", action="store_true", help="DAC's absorbing states")
    parser.add_argument("--learning-starts", type=int, default=10_000, help="random steps first (rl-zoo's 10k)")
    parser.add_argument("--eval-episodes", type=int, default=10)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--save", type=Path, default=None, help="folder for the policy and the reward model")
    parser.add_argument("--no-progress", action="store_true", help="hide the progress bar")
    args = parser.parse_args()
    th.set_num_threads(1)  # small networks: threads cost more than they give

    demos = load_demos("shipped:Hopper-v4").take(4).subsample(every=20, seed=args.seed)
    env = gym.make("Hopper-v4")
    if args.absorbing:
        env = AbsorbingIndicatorWrapper(env)
    env = Monitor(env)  # rollout/ep_rew_mean: the environment's own return
    absorbing = dict(absorbing=True, absorbing_pairs="once", max_episode_steps=1000) if args.absorbing else {}
    # DAC's gradient penalty: a discriminator that steps as often as the critic separates the
    # agent's pairs from the expert's within a few thousand steps without it
    disc = dict(disc_kwargs={"grad_penalty": 10.0}) if args.method in ("gail", "gail-b", "sail", "sail-b") else {}
    reward = SAILReward(env.observation_space, env.action_space, demos, args.method, seed=args.seed, **absorbing, **disc)
    print(f"{len(demos)} expert pairs from {demos.n_trajectories} trajectories; {args.method}, sigma {reward.sigma}")
    model = SAC(
        "MlpPolicy",
        env,
        learning_starts=args.learning_starts,
        replay_buffer_class=SAILReplayBuffer,
        replay_buffer_kwargs=dict(absorbing=args.absorbing),
        seed=args.seed,
    )
    model.learn(args.steps, callback=SAILReplayCallback(reward), progress_bar=not args.no_progress)

    eval_env = gym.make("Hopper-v4")
    if args.absorbing:  # the policy reads the indicator; evaluation episodes end as the task's do
        eval_env = AbsorbingIndicatorWrapper(eval_env)
    eval_env.reset(seed=args.seed + 1)
    returns, _ = evaluate_policy(model, Monitor(eval_env), args.eval_episodes, return_episode_rewards=True)
    print(f"SAC + {args.method}: {np.mean(returns):.1f} ± {np.std(returns):.1f} over {args.eval_episodes} episodes")
    if args.save is not None:
        args.save.mkdir(parents=True, exist_ok=True)
        model.save(args.save / "policy.zip")
        reward.save(args.save / "reward.pt")
        print(f"saved to {args.save}")


if __name__ == "__main__":
    main()
