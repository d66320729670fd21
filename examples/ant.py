"""
SAIL-b on Ant-v4 with the paper's settings: 4 expert trajectories subsampled every 20,
5,000,000 environment steps, l_D = 0.0001, n_G = 3, gamma = 0.99, TRPO as in OpenAI baselines.
The paper (gym's -v2 task, its own expert 4821.0 ± 107.4) reports SAIL-b at 4176.3 ± 203.1.

Needs sb3_sail/data/demos/Ant-v4.npz, which is not shipped yet (see docs/experts.md); pass --demos.

    python examples/ant.py                  # the paper's budget
    python examples/ant.py --steps 200000   # a shorter try

Needs the mujoco extra: ``pip install "sb3-sail[mujoco]"``. The wiring is in paper_settings.py.
"""

from paper_settings import run

if __name__ == "__main__":
    run("Ant-v4", total_steps=5_000_000, n_trajectories=4, disc_lr=0.0001, n_g=3)
