import numpy as np
import pytest

from sb3_sail.experiments.hyperparams import PAPER_TRPO, TASKS, task_defaults
from sb3_sail.experiments.spec import RunSpec

# The paper's appendix tables: (env steps, trajectories, gamma, l_D, n_G).
APPENDIX = {
    "Hopper-v4": (3e6, 4, 0.99, 3e-4, 3),
    "Reacher-v4": (1e6, 4, 0.99, 3e-4, 3),
    "HalfCheetah-v4": (3e6, 4, 0.99, 3e-4, 3),
    "Walker2d-v4": (3e6, 4, 0.99, 3e-4, 3),
    "Ant-v4": (5e6, 4, 0.99, 1e-4, 3),
    "Humanoid-v4": (3e7, 80, 0.99, 1e-4, 5),
}


@pytest.mark.parametrize("task", sorted(APPENDIX))
def test_defaults_equal_the_papers_appendix(task):
    steps, trajectories, gamma, disc_lr, train_freq = APPENDIX[task]
    defaults = RunSpec.for_task(task, "sail-b").settings()
    assert [defaults[k] for k in ("total_steps", "gamma", "disc_lr", "train_freq")] == [steps, gamma, disc_lr, train_freq]
    # Reacher's 4 trajectories of 1000 pairs are 80 episodes of 50 steps
    assert defaults["n_trajectories"] == (80 if task == "Reacher-v4" else trajectories)
    assert defaults["subsample"] == 20 and defaults["normalize"] and defaults["rollouts"] == train_freq


def test_trpo_is_openai_baselines():
    assert PAPER_TRPO == dict(
        target_kl=0.01, cg_max_steps=10, cg_damping=0.1, gae_lambda=0.97, n_critic_updates=5, learning_rate=1e-3
    )


def test_lunar_lander_any_version_and_unknown_tasks():
    assert task_defaults("LunarLander-v3") == TASKS["LunarLander"] == task_defaults("LunarLander-v2")
    assert TASKS["LunarLander"]["n_trajectories"] == 10
    assert "demos" not in task_defaults("Swimmer-v4")


def test_v5_tasks_take_the_v4_settings_and_demonstrations():
    assert task_defaults("Hopper-v5") == TASKS["Hopper-v4"]
    assert RunSpec.for_task("Ant-v5", "sail-b").demos.path == "shipped:Ant-v4"


def test_demonstrations_of_other_spaces_are_refused_before_training(tmp_path):
    import gymnasium as gym
    import pytest

    from sb3_sail import Demonstrations
    from sb3_sail.experiments.runner import train
    from sb3_sail.experiments.spec import RunSpec

    obs_dim = gym.make("CartPole-v1").observation_space.shape[0]
    wrong = Demonstrations.from_arrays(np.zeros((20, obs_dim + 1), np.float32), np.zeros(20, np.int64), [10, 10])
    wrong.save(tmp_path / "wrong.npz")
    spec = RunSpec.for_task("CartPole-v1", "gail", demos=str(tmp_path / "wrong.npz"), n_trajectories=2, subsample=1)
    with pytest.raises(ValueError, match=r"wrong\.npz does not fit CartPole-v1: .*shape \(5,\) per pair"):
        train(spec, tmp_path / "run")
    assert not (tmp_path / "run" / "checkpoint").exists()


def test_off_policy_settings_are_the_zoos_with_one_gradient_step_per_step():
    from sb3_sail.experiments.hyperparams import off_policy_kwargs

    sac = off_policy_kwargs("sac", 300_000)
    assert sac == dict(learning_starts=10_000, buffer_size=300_000, train_freq=1, gradient_steps=1)
    td3 = off_policy_kwargs("td3", 5_000_000)
    assert td3["buffer_size"] == 1_000_000 and td3["learning_rate"] == 1e-3 and td3["policy_kwargs"]["net_arch"] == [400, 300]
    with pytest.raises(ValueError, match="No off-policy settings"):
        off_policy_kwargs("trpo", 1000)
    with pytest.raises(ValueError, match="No off-policy settings"):
        off_policy_kwargs("tqc", 1000)  # sb3-contrib's TQC is not a runner algorithm; SBX's is
    # SBX's algorithms take their SB3 counterparts' settings, TQC SAC's
    assert off_policy_kwargs("sbx-sac", 300_000) == off_policy_kwargs("sbx-tqc", 300_000) == sac
    assert off_policy_kwargs("sbx-crossq", 100_000) == off_policy_kwargs("crossq", 100_000)
    assert off_policy_kwargs("crossq", 100_000)["policy_kwargs"]["net_arch"] == dict(pi=[256, 256], qf=[2048, 2048])
