"""
SAIL-b on Humanoid-v4, off-policy: SB3's SAC with the learned reward, the route that fits a
CPU (the paper's TRPO took 30M steps here). The replay buffer relabels each sampled batch with
the current reward, the callback trains the discriminator once per environment step, with DAC's
gradient penalty; true terminations (a fall) lead into DAC's absorbing state.

    python examples/humanoid.py --steps 500000
    python examples/humanoid.py --steps 20000 --eval-episodes 3    # a short try

Needs the mujoco extra: ``pip install "sb3-sail[mujoco]"``. The shipped demonstrations come from
a TRPO expert that falls after about 180 steps (docs/experts.md).
"""

import argparse

import gymnasium as gym
import torch as th
from stable_baselines3 import SAC
from stable_baselines3.common.evaluation import evaluate_policy
from stable_baselines3.common.monitor import Monitor

from sb3_sail import AbsorbingIndicatorWrapper, SAILReplayBuffer, SAILReplayCallback, SAILReward, load_demos

parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
parser.add_argument("--steps", type=int, default=500_000, help="SAC's environment steps")
parser.add_argument("--seed", type=int, default=0)
parser.add_argument("--eval-episodes", type=int, default=50)
args = parser.parse_args()
th.set_num_threads(1)  # small networks: more threads cost more than they give

demos = load_demos("shipped:Humanoid-v4")  # stored every 20th pair
print(f"{len(demos)} expert pairs, expert return {demos.metadata['expert_return_mean']:.1f}")

# the indicator marks DAC's absorbing state in the observation; Monitor below keeps the task's own return
env = Monitor(AbsorbingIndicatorWrapper(gym.make("Humanoid-v4")))
limit = env.spec.max_episode_steps if env.spec is not None else 1000
reward = SAILReward(env.observation_space, env.action_space, demos, "sail-b", seed=args.seed, absorbing=True,
                    absorbing_pairs="once", max_episode_steps=limit, disc_kwargs={"grad_penalty": 10.0})  # fmt: skip
model = SAC("MlpPolicy", env, learning_starts=min(10_000, args.steps // 2), seed=args.seed,
            replay_buffer_class=SAILReplayBuffer, replay_buffer_kwargs=dict(absorbing=True))  # fmt: skip
model.learn(args.steps, callback=SAILReplayCallback(reward), progress_bar=True)

eval_env = Monitor(AbsorbingIndicatorWrapper(gym.make("Humanoid-v4")))
eval_env.reset(seed=args.seed + 1000)
mean, std = evaluate_policy(model, eval_env, n_eval_episodes=args.eval_episodes, deterministic=True)
print(f"SAIL-b: {mean:.1f} ± {std:.1f} over {args.eval_episodes} episodes (the paper's SAIL-b: 10589.6 ± 52.2)")
