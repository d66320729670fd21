"""
Fault injection: a training run killed (SIGKILL, a real subprocess) at random moments, during
rollouts and checkpoint writes, then resumed, ends as an uninterrupted run does.
"""

import functools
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

from sb3_sail.experiments.checkpoint import read_state, recover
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
        demos_file, "gail-b", total_steps=6 * ROLLOUT, train_freq=2, eval_every=ROLLOUT, eval_episodes=1, final_episodes=1
    )


def assert_one_generation(checkpoint):
    """Every file of the checkpoint is from the step its state.json names."""
    recover(checkpoint)  # what the next train does first, under the run's lock (readers move nothing)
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


def kill_and_resume(spec, folder, every_steps, most_kills, window_s, seed, check) -> int:
    """
    Start the run in a subprocess, SIGKILL it after a random wait in ``window_s`` up to
    ``most_kills`` times, ``check`` its checkpoint after each attempt, until it finishes.

    :return: the kills that landed (at least one, after a checkpoint was written)
    """
    run = RUN.replace("checkpoint_every_steps=1", f"checkpoint_every_steps={every_steps}")
    rng = np.random.default_rng(seed)
    env = {**os.environ, "OMP_NUM_THREADS": "1"}
    kills, saw_a_checkpoint = 0, False
    for _attempt in range(12):
        proc = subprocess.Popen([sys.executable, "-c", run, json.dumps(spec.to_dict()), str(folder)], env=env)
        if kills < most_kills:
            time.sleep(rng.uniform(*window_s))
            if proc.poll() is None:
                proc.send_signal(signal.SIGKILL)
                kills += 1
        proc.wait(timeout=300)
        check(folder / "checkpoint")
        saw_a_checkpoint = saw_a_checkpoint or read_state(folder / "checkpoint") is not None
        if (folder / "result.json").exists():
            break
    assert kills >= 1, "no kill landed: the run finished before the first one"
    assert saw_a_checkpoint, "every kill landed before the first checkpoint"
    return kills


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
    # after the imports (about 3 s), somewhere in training, its evaluations or its checkpoint writes
    kill_and_resume(spec, folder, 1, 4, (3.0, 7.0), 0, assert_one_generation)
    result = json.loads((folder / "result.json").read_text())
    for key in ("steps", "policy_updates", "disc_updates"):
        assert result[key] == reference[key], key
    assert [point[0] for point in result["curve"]] == [point[0] for point in reference["curve"]]


def assert_one_off_policy_generation(checkpoint, learning_starts):
    """The model, its replay buffer and the reward model of an off-policy checkpoint are of one step."""
    import pickle

    state = read_state(checkpoint)
    if state is None:
        return
    with zipfile.ZipFile(checkpoint / "model.zip") as archive:
        saved = json.loads(archive.read("data"))["num_timesteps"]
    with open(checkpoint / "replay_buffer.pkl", "rb") as file:
        rows = pickle.load(file).size()
    reward = th.load(checkpoint / "reward.pt", weights_only=True)
    assert saved == state["num_timesteps"] == rows
    # one discriminator step per environment step after learning_starts, as SB3 trains the actor
    assert reward["n_disc_updates"] == max(state["num_timesteps"] - learning_starts, 0)


def test_killed_and_resumed_sac_run_keeps_its_replay_buffer_and_discriminator_schedule(pendulum_demos, tmp_path):
    from test_runner import tiny_sac_spec

    demos_file = tmp_path / "pendulum.npz"
    pendulum_demos.save(demos_file)
    spec = tiny_sac_spec(demos_file, "gail", total_steps=800, eval_every=400)
    reference = train(spec, tmp_path / "reference", checkpoint_every_steps=100)
    folder = tmp_path / "killed"
    check = functools.partial(assert_one_off_policy_generation, learning_starts=100)
    kills = kill_and_resume(spec, folder, 100, 2, (3.5, 6.0), 1, check)
    result = json.loads((folder / "result.json").read_text())
    assert result["steps"] == reference["steps"] == 800
    assert result["disc_updates"] == reference["disc_updates"] == 700
    assert [point[0] for point in result["curve"]] == [400, 800]
    # a resume redoes the steps since the checkpoint; SB3 ends an interrupted rollout before its gradient step
    assert reference["policy_updates"] - kills <= result["policy_updates"] <= reference["policy_updates"]
