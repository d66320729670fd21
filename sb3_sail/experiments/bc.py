"""
Behavioural cloning, the paper's supervised baseline, through ``imitation``'s BC (the
``imitation`` extra), on the same (subsampled) demonstrations as the other methods.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import torch as th
from gymnasium import spaces
from stable_baselines3.common.policies import ActorCriticPolicy

from sb3_sail.demos.demonstrations import Demonstrations
from sb3_sail.experiments.hyperparams import PAPER_NET_ARCH

__all__ = ["make_bc_policy", "make_bc_trainer"]


def make_bc_policy(
    observation_space: spaces.Space, action_space: spaces.Space, net_arch: list[int] | None = None
) -> ActorCriticPolicy:
    """:return: the policy BC trains: the paper's 2 x 100 tanh MLP, as SB3's ``ActorCriticPolicy``"""
    return ActorCriticPolicy(
        observation_space,
        action_space,
        lr_schedule=lambda _: 1e-3,  # BC builds its own optimizer; this one is unused
        net_arch=list(net_arch or PAPER_NET_ARCH),
        activation_fn=th.nn.Tanh,
    )


def make_bc_trainer(
    demos: Demonstrations,
    observation_space: spaces.Space,
    action_space: spaces.Space,
    seed: int,
    batch_size: int = 32,
    **bc_kwargs: Any,
) -> Any:
    """
    :param demos: the demonstrations (already subsampled)
    :param observation_space: the environment's observation space
    :param action_space: the environment's action space
    :param seed: seed of the policy's initialisation and of the batches
    :param batch_size: pairs per gradient step
    :param bc_kwargs: more keyword arguments of ``imitation.algorithms.bc.BC``
    :return: ``imitation``'s ``BC`` trainer; ``trainer.train(n_batches=...)``, then ``trainer.policy``
    """
    try:
        from imitation.algorithms import bc
        from imitation.data import types
        from imitation.util import logger as imitation_logger
    except ImportError as error:
        raise ImportError('BC uses the imitation package: pip install "sb3-sail[imitation]"') from error
    demos.validate(observation_space, action_space)
    acts = demos.acts
    if isinstance(action_space, spaces.Box):
        # The pairs the expert's environment received (invariant 1 of the design notes).
        acts = np.clip(acts, action_space.low, action_space.high)
    # BC reads only obs and acts, but imitation 1.0's collate function also wants next_obs and
    # dones, which subsampled demonstrations do not have: they are filled but never used.
    transitions = types.Transitions(
        obs=demos.obs, acts=acts, infos=np.array([{}] * len(demos)), next_obs=demos.obs, dones=np.zeros(len(demos), dtype=bool)
    )
    th.manual_seed(seed)
    policy = make_bc_policy(observation_space, action_space)
    return bc.BC(
        observation_space=observation_space,
        action_space=action_space,
        rng=np.random.default_rng(seed),
        policy=policy,
        demonstrations=transitions,
        batch_size=min(batch_size, len(demos)),
        device="cpu",
        custom_logger=imitation_logger.configure(format_strs=[]),
        **bc_kwargs,
    )
