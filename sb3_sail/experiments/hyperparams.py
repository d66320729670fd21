"""
The paper's experimental settings per task: its appendix tables (environment steps, expert
trajectories, ``gamma``, ``l_D``, ``n_G``) and OpenAI baselines' TRPO, which it used.

The paper ran gym's ``-v2`` MuJoCo tasks; these are the ``-v4`` ones gymnasium ships.
"""

from __future__ import annotations

from typing import Any

import torch as th
from sb3_contrib import TRPO
from stable_baselines3 import PPO, SAC, TD3
from stable_baselines3.common.base_class import BaseAlgorithm

__all__ = [
    "GENERIC_TASK",
    "OFF_POLICY",
    "PAPER_TRPO",
    "SBX_ALGOS",
    "TASKS",
    "algo_class",
    "off_policy_kwargs",
    "paper_trpo_kwargs",
    "task_defaults",
]

#: OpenAI baselines' TRPO defaults in sb3-contrib's terms (``n_steps * n_envs = 1024``).
PAPER_TRPO: dict[str, Any] = dict(
    target_kl=0.01,
    cg_max_steps=10,
    cg_damping=0.1,
    gae_lambda=0.97,
    n_critic_updates=5,
    learning_rate=1e-3,
)
PAPER_BATCH = 1024
#: Policy and value networks: 2 x 100 tanh (baselines' MlpPolicy).
PAPER_NET_ARCH = [100, 100]


def paper_trpo_kwargs(n_envs: int, gamma: float = 0.99) -> dict[str, Any]:
    """
    :param n_envs: environments stepped together; they share the batch of 1024 steps
    :param gamma: discount factor (the paper's 0.99 for every task)
    :return: keyword arguments of sb3-contrib's ``TRPO`` for the paper's settings (network included)
    """
    if PAPER_BATCH % n_envs:
        raise ValueError(f"n_envs={n_envs} must divide TRPO's batch of {PAPER_BATCH} steps.")
    policy_kwargs = dict(net_arch=dict(pi=PAPER_NET_ARCH, vf=PAPER_NET_ARCH), activation_fn=th.nn.Tanh)
    return dict(PAPER_TRPO, n_steps=PAPER_BATCH // n_envs, gamma=gamma, policy_kwargs=policy_kwargs)


#: SBX's algorithms (JAX, ``pip install sbx-rl``) by the runner's names for them: the class in ``sbx``
SBX_ALGOS = {"sbx-sac": "SAC", "sbx-tqc": "TQC", "sbx-crossq": "CrossQ"}
#: Off-policy algorithms the runner trains through :class:`~sb3_sail.SAILReplayBuffer`.
OFF_POLICY = ("sac", "td3", "crossq", *SBX_ALGOS)

#: the algorithm of each ``RunSpec.algo`` that this install has (sb3-contrib's CrossQ: >= 2.6;
#: SBX's are added by :func:`algo_class` when first asked for, so that JAX is imported only then)
ALGO_CLASSES: dict[str, type[BaseAlgorithm]] = {"trpo": TRPO, "ppo": PPO, "sac": SAC, "td3": TD3}
try:
    from sb3_contrib import CrossQ  # type: ignore[attr-defined,unused-ignore]

    ALGO_CLASSES["crossq"] = CrossQ
except ImportError:  # sb3-contrib < 2.6, as imitation pins it
    pass


def algo_class(algo: str) -> type[BaseAlgorithm]:
    """
    :param algo: a ``RunSpec.algo``
    :return: its class
    :raises ValueError: in one line, saying what to install, where this install lacks it
    """
    if algo not in ALGO_CLASSES and algo in SBX_ALGOS:
        try:
            import sbx
        except ImportError:
            raise ValueError(
                f"algo {algo} is SBX's {SBX_ALGOS[algo]} (JAX): pip install sbx-rl (it needs the newest stable-baselines3)."
            ) from None
        ALGO_CLASSES[algo] = getattr(sbx, SBX_ALGOS[algo])
    if algo in ALGO_CLASSES:
        return ALGO_CLASSES[algo]
    if algo == "crossq":
        import sb3_contrib

        raise ValueError(
            f"algo crossq is sb3-contrib's CrossQ, in sb3-contrib >= 2.6; this one is {sb3_contrib.__version__}: "
            'pip install "sb3-contrib>=2.6" (imitation pins an older one).'
        )
    raise ValueError(f"Unknown algo {algo!r}; expected one of trpo, ppo, {', '.join(OFF_POLICY)}.")


#: The discriminator's gradient penalty in off-policy runs (Discriminator-Actor-Critic's 10; the
#: guide's "Off-policy" says why)


def off_policy_kwargs(algo: str, total_steps: int) -> dict[str, Any]:
    """
    The rl-baselines3-zoo's MuJoCo settings (``hyperparams/sac.yml``, ``td3.yml``, e.g. for
    ``Hopper-v3``): SAC with SB3's defaults (learning rate 3e-4, batch 256, 2 x 256 ReLU,
    one gradient step per environment step) and 10k random steps first; TD3 with learning
    rate 1e-3, batch 256, one gradient step per step, Gaussian action noise 0.1 (the runner
    adds it: an object, not a setting) and 400 x 300 networks. DAC's TD3 was close to the latter.
    CrossQ (``hyperparams/crossq.yml``, ``Hopper-v4``): learning rate 1e-3, 5k random steps,
    an actor update every 3 critic updates, 2 x 256 actor and 2 x 2048 critic. TQC: SAC's.
    SBX's algorithms (``"sbx-sac"``, ...) take the same settings as their SB3 counterparts.

    :param algo: one of :data:`OFF_POLICY`
    :param total_steps: the run's steps: the replay buffer holds all of them (at most 1M)
    """
    base = algo.removeprefix("sbx-")
    # one gradient step per environment step, stated: TD3's own default was once once per episode
    kwargs: dict[str, Any] = dict(
        learning_starts=10_000, buffer_size=min(total_steps, 1_000_000), train_freq=1, gradient_steps=1
    )
    if base == "td3":
        kwargs.update(learning_rate=1e-3, batch_size=256, policy_kwargs=dict(net_arch=[400, 300]))
    elif base == "crossq":
        kwargs.update(
            learning_rate=1e-3,
            learning_starts=5_000,
            policy_delay=3,
            policy_kwargs=dict(net_arch=dict(pi=[256, 256], qf=[2048, 2048])),
        )
    elif base not in ("sac", "tqc") or algo not in OFF_POLICY:
        raise ValueError(f"No off-policy settings for {algo!r}; expected one of {', '.join(OFF_POLICY)}.")
    return kwargs


#: The paper's settings per task (its appendix tables), where they depart from
#: :class:`~sb3_sail.experiments.spec.RunSpec`'s field defaults (4 trajectories subsampled every 20,
#: gamma 0.99, ``l_D`` 3e-4, ``n_G`` 3); the method-dependent defaults are :meth:`RunSpec.for_task`'s.
TASKS: dict[str, dict[str, Any]] = {
    "Hopper-v4": dict(total_steps=3_000_000, demos="shipped:Hopper-v4"),
    # Reacher's 4 x 1000 pairs are 80 episodes of 50 steps
    "Reacher-v4": dict(total_steps=1_000_000, n_trajectories=80, demos="shipped:Reacher-v4"),
    "HalfCheetah-v4": dict(total_steps=3_000_000, demos="shipped:HalfCheetah-v4"),
    "Walker2d-v4": dict(total_steps=3_000_000, demos="shipped:Walker2d-v4"),
    "Ant-v4": dict(total_steps=5_000_000, disc_lr=1e-4, demos="shipped:Ant-v4"),
    "Humanoid-v4": dict(total_steps=30_000_000, n_trajectories=80, disc_lr=1e-4, train_freq=5, demos="shipped:Humanoid-v4"),
    # The paper gives no LunarLander budget or subsampling; 10 full episodes and 400k steps are ours.
    "LunarLander": dict(total_steps=400_000, n_trajectories=10, subsample=1, normalize=False, demos="shipped:LunarLander"),
}
#: a task the table does not know: the MuJoCo budget, no shipped demonstrations, and every pair of
#: the user's (the paper's 4 trajectories and every 20th pair are its experiment on its tasks)
GENERIC_TASK: dict[str, Any] = dict(total_steps=3_000_000, n_trajectories=0, subsample=1)


def _known(task: str) -> str | None:
    """:return: the key of :data:`TASKS` for a task (any LunarLander version; a ``-v5`` task's ``-v4``), or None"""
    if task.startswith("LunarLander"):
        return "LunarLander"
    if task in TASKS:
        return task
    # gymnasium 1.x's -v5 MuJoCo tasks: the paper's settings and the -v4 demonstrations, which
    # the runner validates against the -v5 spaces (they differ for Ant and Humanoid)
    base = task.removesuffix("-v5") + "-v4"
    return base if task.endswith("-v5") and base in TASKS else None


def task_defaults(task: str) -> dict[str, Any]:
    """:return: the paper's settings for ``task`` (a copy of its :data:`TASKS` entry, or :data:`GENERIC_TASK`)"""
    known = _known(task)
    return dict(TASKS[known] if known is not None else GENERIC_TASK)
