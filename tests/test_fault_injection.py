"""
Fault injection: a training run killed (SIGKILL, a real subprocess) at random moments, during
rollouts and checkpoint writes, then resumed, ends as an uninterrupted run does.
"""

import json
import os
import signal
import subprocess
import sys
import time
import zipfile

import numpy as np
import pytest
import torch as th
from test_runner import tiny_spec

from sb3_sail.experiments.checkpoint import read_state
from sb3_sail.experiments.runner import train

ROLLOUT = 1024  # TRPO's batch in the runner
RUN = """
import json, sys
import torch as th
th.set_num_threads(1)
from sb3_sail.experiments.runner import train
from sb3_sail.experiments.spec import RunSpec
spec = RunSpec.from_dict(json.loads(sys.argv[1]))
train(spec, sys.argv[2], checkpoint_every_steps=1)
"""


def spec_for(demos_file):
    # 6 rollouts, a discriminator update every 2: 3 updates
    return tiny_spec(
        demos_file, "gail-b", total_steps=6 * ROLLOUT, n_g=2, eval_every=ROLLOUT, eval_episodes=1, final_episodes=1
    )


def assert_one_generation(checkpoint):
    """Every file of the checkpoint is from the step its state.json names."""
    state = read_state(checkpoint)
    if state is None:
        return
    with zipfile.ZipFile(checkpoint / "model.zip") as archive:
        saved = json.loads(archive.read("data"))["num_timesteps"]
    reward = th.load(checkpoint / "reward.pt", weights_only=True)
    assert saved == state["num_timesteps"]
    assert state["num_timesteps"] % ROLLOUT == 0  # saved between rollouts, never inside one
    assert reward["n_rollouts"] == state["num_timesteps"] // ROLLOUT
    assert not (checkpoint.parent / "checkpoint.new").exists() and not (checkpoint.parent / "checkpoint.old").exists()


@pytest.fixture
def demos_file(cartpole_demos, tmp_path):
    path = tmp_path / "cartpole.npz"
    cartpole_demos.save(path)
    return path


def test_killed_and_resumed_run_makes_the_updates_of_an_uninterrupted_one(demos_file, tmp_path):
    spec = spec_for(demos_file)
    reference = train(spec, tmp_path / "reference", checkpoint_every_steps=1)
    assert reference["steps"] == 6 * ROLLOUT and reference["disc_updates"] == 3

    folder = tmp_path / "killed"
    rng = np.random.default_rng(0)
    env = {**os.environ, "OMP_NUM_THREADS": "1"}
    kills = 0
    for _attempt in range(12):
        proc = subprocess.Popen([sys.executable, "-c", RUN, json.dumps(spec.to_dict()), str(folder)], env=env)
        if kills < 4:
            # after the imports (about 3 s), somewhere in training, its evaluations or its checkpoint writes
            time.sleep(rng.uniform(3.0, 7.0))
            if proc.poll() is None:
                proc.send_signal(signal.SIGKILL)
                kills += 1
        proc.wait(timeout=300)
        assert_one_generation(folder / "checkpoint")
        if (folder / "result.json").exists():
            break
    assert kills >= 1, "no kill landed: the run finished before the first one"
    result = json.loads((folder / "result.json").read_text())
    for key in ("steps", "policy_updates", "disc_updates"):
        assert result[key] == reference[key], key
    assert [point[0] for point in result["curve"]] == [point[0] for point in reference["curve"]]
