"""
Save a learned reward and the policy trained on it, load both, and go on training or evaluating.

    python examples/save_and_resume.py --out runs/pendulum    # two short trainings, about 2 minutes

The reward model is saved with everything it needs (its networks, optimiser, demonstrations and
settings); a wrapper given ``reward_model=SAILReward.load(...)`` serves and trains it as before.
"""

import argparse
from pathlib import Path

import gymnasium as gym
import numpy as np
import torch as th
from stable_baselines3 import PPO
from stable_baselines3.common.evaluation import evaluate_policy
from stable_baselines3.common.monitor import Monitor

from sb3_sail import SAILReward, SAILWrapper
from sb3_sail.demos.rollouts import collect_demos

parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
parser.add_argument("--out", type=Path, default=Path("runs/save_and_resume"))
parser.add_argument("--steps", type=int, default=10_000, help="PPO's environment steps in each of the two trainings")
parser.add_argument("--seed", type=int, default=0)
args = parser.parse_args()
th.set_num_threads(1)
args.out.mkdir(parents=True, exist_ok=True)


def expert(obs: np.ndarray) -> np.ndarray:  # a scripted swing-up, as in examples/own_task_ppo.py
    cos, sin, speed = obs
    if cos > 0.85:
        return np.clip([-10 * np.arctan2(sin, cos) - 2 * speed], -2, 2)
    return np.clip([-0.5 * (0.5 * speed**2 - 15 * (1 - cos)) * speed if abs(speed) > 0.1 else 1.0], -2, 2)


demos = collect_demos(gym.make("Pendulum-v1"), expert, n_episodes=2, seed=args.seed + 100)
demos.save(args.out / "demos.npz")  # obs, acts, lengths, returns and metadata in one .npz

# first training, then save both halves: the policy (SB3's zip) and the reward (sb3-sail's file)
env = SAILWrapper(gym.make("Pendulum-v1"), demos, seed=args.seed)
model = PPO("MlpPolicy", env, n_steps=512, seed=args.seed)  # a rollout of 512: a discriminator update every 1536
model.learn(args.steps, callback=env.callback())
model.save(args.out / "policy.zip")
env.reward_model.save(args.out / "reward.pt")
updates = env.reward_model.n_disc_updates
print(f"saved after {model.num_timesteps} steps and {updates} discriminator updates")

# load both and go on: the wrapper serves the loaded reward, its callback trains it further
reward = SAILReward.load(args.out / "reward.pt")
env = SAILWrapper(gym.make("Pendulum-v1"), reward_model=reward)
model = PPO.load(args.out / "policy.zip", env=env)
model.learn(args.steps, callback=env.callback(), reset_num_timesteps=False)
print(f"resumed to {model.num_timesteps} steps and {reward.n_disc_updates} discriminator updates (from {updates})")

mean, _ = evaluate_policy(model, Monitor(gym.make("Pendulum-v1")), n_eval_episodes=5, deterministic=True)
expert_reward = float(reward(demos.obs[:1], demos.acts[:1])[0])
print(f"policy: {mean:.1f} on the task's own reward; the learned reward of an expert pair: {expert_reward:.3f}")
