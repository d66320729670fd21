"""rl-baselines3-zoo trains on the learned reward from a hyperparameter file, and evaluates on the environment's own."""

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml

pytest.importorskip("rl_zoo3", reason="rl-baselines3-zoo is tested on the newest stack (CI's second stage) only")

from conftest import FAST_RED

ROOT = Path(__file__).resolve().parents[1]


def test_a_zoo_file_trains_sail_b_and_evaluates_on_the_environments_return(cartpole_demos, tmp_path):
    demos = tmp_path / "demos.npz"
    cartpole_demos.take(2).save(demos)
    conf = tmp_path / "sail.yml"
    conf.write_text(
        yaml.safe_dump(
            {
                "CartPole-v1": {
                    "n_timesteps": 2048,
                    "policy": "MlpPolicy",
                    "n_envs": 2,
                    "n_steps": 256,
                    "normalize": "{'norm_obs': True, 'norm_reward': False}",
                    "policy_kwargs": "dict(net_arch=[16])",
                    "vec_env_wrapper": [
                        {"sb3_sail.VecSAILWrapper": {"expert_demos": str(demos), "method": "sail-b", "red_kwargs": FAST_RED}}
                    ],
                    "callback": [{"sb3_sail.SAILCallback": {"train_freq": 1, "verbose": 1}}],
                }
            }
        )
    )
    logs = tmp_path / "logs"
    command = [sys.executable, "-m", "rl_zoo3.train", "--algo", "trpo", "--env", "CartPole-v1", "-conf", str(conf),
               "-f", str(logs), "-n", "2048", "--seed", "0", "--eval-freq", "512", "--eval-episodes", "3"]  # fmt: skip
    done = subprocess.run(command, capture_output=True, text=True, timeout=600, cwd=tmp_path)
    assert done.returncode == 0, done.stderr[-3000:]
    # the callback found the wrapper and trained its discriminator, once per rollout of 512 steps
    assert "sail: discriminator update 4:" in done.stdout
    evaluations = np.load(next(logs.glob("trpo/CartPole-v1_*/evaluations.npz")))
    # CartPole pays 1 per step: an episode's own return is its length, which a learned reward is not
    np.testing.assert_array_equal(evaluations["results"], evaluations["ep_lengths"])
    assert evaluations["results"].shape == (4, 3)


def test_the_shipped_zoo_files_name_sb3_sail_for_every_mujoco_task():
    conf = yaml.safe_load((ROOT / "examples" / "zoo" / "trpo.yml").read_text())
    assert set(conf) == {"Hopper-v4", "HalfCheetah-v4", "Walker2d-v4", "Ant-v4", "Reacher-v4", "Humanoid-v4"}
    for task, settings in conf.items():
        (wrapper,) = settings["vec_env_wrapper"]
        assert wrapper["sb3_sail.VecSAILWrapper"]["expert_demos"] == f"shipped:{task}"
        assert "sb3_sail.SAILCallback" in str(settings["callback"])
        assert settings["normalize"] == "{'norm_obs': True, 'norm_reward': False}"
