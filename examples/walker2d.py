"""
SAIL-b on Walker2d-v4 with the paper's settings: 4 expert trajectories subsampled every 20,
3,000,000 environment steps, l_D = 0.0003, n_G = 3, gamma = 0.99, TRPO as in OpenAI baselines.
The paper (gym's -v2 task, its own expert 5505.8 ± 81.4) reports SAIL-b at 5438.6 ± 18.4.

    python examples/walker2d.py                  # the paper's budget
    python examples/walker2d.py --steps 200000   # a shorter try

Needs the mujoco extra: ``pip install "sb3-sail[mujoco]"``. The wiring is in paper_settings.py.
"""

from paper_settings import run

if __name__ == "__main__":
    run("Walker2d-v4", total_steps=3_000_000, n_trajectories=4, disc_lr=0.0003, n_g=3)
