"""
SAIL-b on Hopper-v4 with the paper's settings: 4 expert trajectories subsampled every 20,
3,000,000 environment steps, l_D = 0.0003, n_G = 3, gamma = 0.99, TRPO as in OpenAI baselines.
The paper (gym's -v2 task, its own expert 3777.8 ± 3.8) reports SAIL-b at 3811.6 ± 3.8.

    python examples/hopper.py                  # the paper's budget
    python examples/hopper.py --steps 200000   # a shorter try

Needs the mujoco extra: ``pip install "sb3-sail[mujoco]"``. The wiring is in paper_settings.py.
"""

from paper_settings import run

if __name__ == "__main__":
    run("Hopper-v4", total_steps=3_000_000, n_trajectories=4, disc_lr=0.0003, n_g=3)
