"""
SAIL-b on Reacher-v4 with the paper's settings: 80 expert trajectories subsampled every 20,
1,000,000 environment steps, l_D = 0.0003, n_G = 3, gamma = 0.99, TRPO as in OpenAI baselines.
The paper (gym's -v2 task, its own expert -3.7 ± 1.4) reports SAIL-b at -7.4 ± 2.5.

Reacher's episodes are 50 steps long: the paper's 4 trajectories of 1000 pairs are 80 episodes.

    python examples/reacher.py                  # the paper's budget
    python examples/reacher.py --steps 200000   # a shorter try

Needs the mujoco extra: ``pip install "sb3-sail[mujoco]"``. The wiring is in paper_settings.py.
"""

from paper_settings import run

if __name__ == "__main__":
    run("Reacher-v4", total_steps=1_000_000, n_trajectories=80, disc_lr=0.0003, n_g=3)
