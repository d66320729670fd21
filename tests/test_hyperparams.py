import pytest

from sb3_sail.experiments.hyperparams import PAPER_TRPO, TASKS, task_defaults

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
    steps, trajectories, gamma, disc_lr, n_g = APPENDIX[task]
    defaults = TASKS[task]
    assert (defaults.total_steps, defaults.gamma, defaults.disc_lr, defaults.n_g) == (steps, gamma, disc_lr, n_g)
    # Reacher's 4 trajectories of 1000 pairs are 80 episodes of 50 steps
    assert defaults.n_trajectories == (80 if task == "Reacher-v4" else trajectories)
    assert defaults.subsample == 20 and defaults.normalize


def test_trpo_is_openai_baselines():
    assert PAPER_TRPO == dict(
        target_kl=0.01, cg_max_steps=10, cg_damping=0.1, gae_lambda=0.97, n_critic_updates=5, learning_rate=1e-3
    )


def test_lunar_lander_any_version_and_unknown_tasks():
    assert task_defaults("LunarLander-v3") is TASKS["LunarLander"] is task_defaults("LunarLander-v2")
    assert TASKS["LunarLander"].n_trajectories == 10
    assert task_defaults("Swimmer-v4").demos == ""
