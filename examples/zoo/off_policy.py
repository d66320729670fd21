"""
SAIL-b with rl-baselines3-zoo's off-policy algorithms: SAC or TQC on the learned reward, which
the replay buffer relabels in each sampled batch:

    python -m rl_zoo3.train --algo sac --env Hopper-v4 -conf examples/zoo/off_policy.py
    python -m rl_zoo3.train --algo tqc --env Hopper-v4 -conf examples/zoo/off_policy.py

A Python file, not YAML: the zoo evaluates a ``replay_buffer_class`` string in its own
namespace, where sb3_sail is not imported, but takes a class from a Python file as it is. The
settings are the zoo's SAC ones for MuJoCo (SB3's defaults, 10k random steps first) and the
runner's for the discriminator: a gradient penalty of 10, as Discriminator-Actor-Critic's, and
one discriminator step per environment step (SAILReplayCallback's default).
"""

from sb3_sail import SAILReplayBuffer

TASKS = {"Hopper-v4": 1e6, "HalfCheetah-v4": 1e6, "Walker2d-v4": 1e6, "Ant-v4": 1e6, "Reacher-v4": 1e6, "Humanoid-v4": 2e6}


def sail_b(task: str, n_timesteps: float) -> dict:
    return dict(
        n_timesteps=n_timesteps,
        policy="MlpPolicy",
        learning_starts=10_000,
        replay_buffer_class=SAILReplayBuffer,
        callback=[
            {
                "sb3_sail.SAILReplayCallback": dict(
                    expert_demos=f"shipped:{task}",
                    method="sail-b",
                    reward_kwargs=dict(disc_kwargs=dict(grad_penalty=10.0)),
                )
            }
        ],
    )


hyperparams = {task: sail_b(task, steps) for task, steps in TASKS.items()}
