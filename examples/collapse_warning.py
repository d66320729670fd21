"""
What the collapse monitor says when a run has not learned the task, and where to read it.

PPO gets far too few steps to imitate a Pendulum swing-up. SB3's EvalCallback evaluates the policy
on the task's own reward; WatchEvaluations hands those evaluations to the SAIL callback's
CollapseMonitor, which, at the end of training, finds the policy far below the demonstrations and
says so: a CollapseWarning (Python's warnings), a line in SB3's logger and ``sail/collapsed``.

    python examples/collapse_warning.py    # under a minute
"""

import warnings

import gymnasium as gym
import numpy as np
import torch as th
from stable_baselines3 import PPO
from stable_baselines3.common.callbacks import EvalCallback
from stable_baselines3.common.monitor import Monitor

from sb3_sail import CollapseWarning, SAILWrapper, WatchEvaluations
from sb3_sail.demos.rollouts import collect_demos


def expert(obs: np.ndarray) -> np.ndarray:  # a scripted swing-up, as in examples/own_task_ppo.py
    cos, sin, speed = obs
    if cos > 0.85:
        return np.clip([-10 * np.arctan2(sin, cos) - 2 * speed], -2, 2)
    return np.clip([-0.5 * (0.5 * speed**2 - 15 * (1 - cos)) * speed if abs(speed) > 0.1 else 1.0], -2, 2)


th.set_num_threads(1)
demos = collect_demos(gym.make("Pendulum-v1"), expert, n_episodes=2, seed=100)
env = SAILWrapper(gym.make("Pendulum-v1"), demos, seed=0)
model = PPO("MlpPolicy", env, n_steps=512, seed=0)
sail = env.callback()  # its collapse monitor is on by default (collapse=True)
evaluations = EvalCallback(Monitor(gym.make("Pendulum-v1")), eval_freq=1024, n_eval_episodes=3, verbose=0,
                           callback_after_eval=WatchEvaluations(sail))  # fmt: skip

with warnings.catch_warnings(record=True) as caught:
    warnings.simplefilter("always", CollapseWarning)
    model.learn(4096, callback=[evaluations, sail])
said = [str(w.message) for w in caught if issubclass(w.category, CollapseWarning)]
print(f"{len(said)} collapse warning(s); the monitor's reports: {[r['kind'] for r in sail.collapse_monitor.reports]}")
for message in said:
    print("CollapseWarning:", message)
