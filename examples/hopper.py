"""
SAIL-b on Hopper-v4 with the paper's settings: 3M steps, 4 expert trajectories, l_D = 0.0003, n_G = 3,
and sb3-sail's recipe. The plug-in's API top to bottom: demonstrations, reward wrapper, algorithm,
callback, and evaluation on the environment's own reward.

    python examples/hopper.py                   # the paper's budget: 3M steps
    python examples/hopper.py --steps 200000    # a shorter try

Needs the mujoco extra and sb3-contrib: ``pip install "sb3-sail[mujoco,experiments]"``.
``sb3-sail train --task Hopper-v4`` does the same with checkpoints, resuming and training curves.
"""

import argparse

import torch as th
from sb3_contrib import TRPO
from stable_baselines3.common.env_util import make_vec_env
from stable_baselines3.common.evaluation import evaluate_policy
from stable_baselines3.common.vec_env import VecNormalize

from sb3_sail import VecSAILWrapper, load_demos

parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
parser.add_argument("--steps", type=int, default=3_000_000, help="TRPO's environment steps")
parser.add_argument("--seed", type=int, default=0)
parser.add_argument("--eval-episodes", type=int, default=50)
args = parser.parse_args()
th.set_num_threads(1)  # small networks: more threads cost more than they give

# 4 expert trajectories, every 20th pair from a random offset (the paper's protocol)
demos = load_demos("shipped:Hopper-v4").take(4).subsample(every=20, seed=args.seed)
print(f"{len(demos)} expert pairs, expert return {demos.metadata['expert_return_mean']:.1f}")

# VecSAILWrapper replaces the reward (info["env_reward"] keeps the environment's); VecNormalize
# above it normalises the policy's observations only, so the reward sees raw ones.
venv = make_vec_env("Hopper-v4", n_envs=8, seed=args.seed)
venv = VecSAILWrapper(venv, demos, method="sail-b", seed=args.seed)
venv = VecNormalize(venv, norm_reward=False)

# OpenAI baselines' TRPO, the paper's: 1024 steps per batch, max KL 0.01, 2 x 100 tanh networks
net = dict(net_arch=dict(pi=[100, 100], vf=[100, 100]), activation_fn=th.nn.Tanh)
model = TRPO("MlpPolicy", venv, n_steps=128, target_kl=0.01, cg_max_steps=10, cg_damping=0.1, gae_lambda=0.97,
             n_critic_updates=5, learning_rate=1e-3, gamma=0.99, policy_kwargs=net, seed=args.seed)  # fmt: skip
# the callback trains the discriminator every 3 rollouts (the paper's n_G) and applies the recipe
# (sb3_sail.Recipe, beyond the paper): a cloned start, a pull back to it that fades,
# and the policy's sampled actions for the reward
model.learn(args.steps, callback=venv.callback(), progress_bar=True)

# the environment's own reward: Monitor sits below every wrapper; the normaliser is frozen
eval_env = VecNormalize(make_vec_env("Hopper-v4", n_envs=1, seed=args.seed + 1000), training=False, norm_reward=False)
eval_env.obs_rms = venv.obs_rms
mean, std = evaluate_policy(model, eval_env, n_eval_episodes=args.eval_episodes, deterministic=True)
print(f"SAIL-b: {mean:.1f} ± {std:.1f} over {args.eval_episodes} episodes (the paper's SAIL-b: 3811.6 ± 3.8)")
