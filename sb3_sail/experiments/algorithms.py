"""The algorithm of a run: SB3's, sb3-contrib's or SBX's, with the paper's settings (TRPO) or rl-zoo's (off-policy)."""

from __future__ import annotations

import copy
from typing import Any

import numpy as np
import torch as th
from stable_baselines3.common.base_class import BaseAlgorithm
from stable_baselines3.common.noise import NormalActionNoise

from sb3_sail.buffers import SAILReplayBuffer
from sb3_sail.experiments.hyperparams import PAPER_NET_ARCH, algo_class, off_policy_kwargs, paper_trpo_kwargs
from sb3_sail.experiments.spec import RunSpec

__all__ = ["make_algo"]


def make_algo(spec: RunSpec, env: Any, tensorboard_log: str) -> BaseAlgorithm:
    if spec.algo.name == "trpo":
        kwargs = paper_trpo_kwargs(spec.algo.n_envs, spec.algo.gamma)
    elif spec.off_policy:
        kwargs = off_policy_kwargs(spec.algo.name, spec.run.total_steps)
        kwargs.update(
            gamma=spec.algo.gamma,
            replay_buffer_class=SAILReplayBuffer,
            replay_buffer_kwargs=dict(absorbing=spec.reward.absorbing),
        )
        if spec.algo.name == "td3":
            n_actions = int(np.prod(env.action_space.shape))
            kwargs["action_noise"] = NormalActionNoise(np.zeros(n_actions), 0.1 * np.ones(n_actions))
    else:
        policy_kwargs = dict(net_arch=dict(pi=PAPER_NET_ARCH, vf=PAPER_NET_ARCH), activation_fn=th.nn.Tanh)
        kwargs = dict(n_steps=max(2048 // spec.algo.n_envs, 1), gamma=spec.algo.gamma, policy_kwargs=policy_kwargs)
    kwargs.update(copy.deepcopy(spec.algo.kwargs))  # some algorithms (SBX's CrossQ) add to their policy_kwargs
    return algo_class(spec.algo.name)(
        "MlpPolicy", env, seed=spec.seed, device="cpu", tensorboard_log=tensorboard_log, verbose=0, **kwargs
    )
