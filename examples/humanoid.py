"""
SAIL-b on Humanoid-v4 with the paper's settings: 80 expert trajectories subsampled every 20,
30,000,000 environment steps, l_D = 0.0001, n_G = 5, gamma = 0.99, TRPO as in OpenAI baselines.
The paper (gym's -v2 task, its own expert 10413.1 ± 47.0) reports SAIL-b at 10589.6 ± 52.2.

Needs sb3_sail/data/demos/Humanoid-v4.npz, which is not shipped yet (see docs/experts.md); pass --demos.

    python examples/humanoid.py                  # the paper's budget
    python examples/humanoid.py --steps 200000   # a shorter try

Needs the mujoco extra: ``pip install "sb3-sail[mujoco]"``. The wiring is in paper_settings.py.
"""

from paper_settings import run

if __name__ == "__main__":
    run("Humanoid-v4", total_steps=30_000_000, n_trajectories=80, disc_lr=0.0001, n_g=5)
