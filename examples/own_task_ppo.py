"""
Imitate your own expert on your own task with one environment: SAILWrapper and SB3's PPO.

The task is gymnasium's Pendulum, the expert a scripted swing-up; the script records its
demonstrations, trains PPO on the learned reward alone and evaluates on the task's own reward.
Nothing beyond the plain install is needed:

    python examples/own_task_ppo.py                  # 200k steps, as docs/getting_started.md runs PPO
    python examples/own_task_ppo.py --steps 20000    # a shorter try
"""

import argparse

import gymnasium as gym
import numpy as np
import torch as th
from stable_baselines3 import PPO
from stable_baselines3.common.evaluation import evaluate_policy
from stable_baselines3.common.monitor import Monitor

from sb3_sail import SAILWrapper
from sb3_sail.demos.rollouts import collect_demos


def expert(obs: np.ndarray) -> np.ndarray:
    """Pump energy into the swing, then hold the pendulum up."""
    cos, sin, speed = obs
    if cos > 0.85:
        return np.clip([-10 * np.arctan2(sin, cos) - 2 * speed], -2, 2)
    energy = 0.5 * speed**2 - 15 * (1 - cos)
    return np.clip([-0.5 * energy * speed if abs(speed) > 0.1 else 1.0], -2, 2)


parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
parser.add_argument("--steps", type=int, default=200_000, help="PPO's environment steps")
parser.add_argument("--episodes", type=int, default=8, help="expert episodes to record")
parser.add_argument("--eval-episodes", type=int, default=20)
parser.add_argument("--seed", type=int, default=0)
args = parser.parse_args()
th.set_num_threads(1)  # small networks: more threads cost more than they give

demos = collect_demos(gym.make("Pendulum-v1"), expert, n_episodes=args.episodes, seed=args.seed + 100)
print(f"{demos.n_trajectories} expert episodes, {len(demos)} pairs, return {demos.expert_return:.1f}")

# the wrapper replaces the reward; its callback trains the discriminator (on a task the recipe does not
# know, the learned reward works alone: no cloned start, no pull)
env = SAILWrapper(gym.make("Pendulum-v1"), demos, method="sail-b", seed=args.seed)
model = PPO("MlpPolicy", env, seed=args.seed)
model.learn(args.steps, callback=env.callback())

eval_env = Monitor(gym.make("Pendulum-v1"))  # the task's own reward
eval_env.reset(seed=args.seed + 1)
mean, std = evaluate_policy(model, eval_env, n_eval_episodes=args.eval_episodes, deterministic=True)
print(
    f"PPO on the learned reward: {mean:.1f} ± {std:.1f} over {args.eval_episodes} episodes (expert {demos.expert_return:.1f})"
)
