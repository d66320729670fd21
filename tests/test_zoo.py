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


def write_conf(tmp_path, demos, **wrapper):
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
                        {
                            "sb3_sail.VecSAILWrapper": {
                                "expert_demos": str(demos),
                                "method": "sail-b",
                                "red_kwargs": FAST_RED,
                                **wrapper,
                            }
                        }
                    ],
                    "callback": [{"sb3_sail.SAILCallback": {"train_freq": 1, "verbose": 1}}],
                }
            }
        )
    )
    return conf


@pytest.fixture
def demos(cartpole_demos, tmp_path):
    path = tmp_path / "demos.npz"
    cartpole_demos.take(2).save(path)
    return path


def zoo(module, *args, cwd):
    done = subprocess.run(
        [sys.executable, "-m", module, *map(str, args)], capture_output=True, text=True, timeout=600, cwd=cwd
    )
    assert done.returncode == 0, done.stderr[-3000:]
    return done.stdout


def test_a_zoo_file_trains_sail_b_and_evaluates_on_the_environments_return(demos, tmp_path):
    conf, logs = write_conf(tmp_path, demos, outside_training="env"), tmp_path / "logs"
    out = zoo("rl_zoo3.train", "--algo", "trpo", "--env", "CartPole-v1", "-conf", conf, "-f", logs, "-n", 2048,
              "--seed", 0, "--eval-freq", 512, "--eval-episodes", 3, cwd=tmp_path)  # fmt: skip
    # the callback found the wrapper and trained its discriminator, once per rollout of 512 steps
    assert "sail: discriminator update 4:" in out
    evaluations = np.load(next(logs.glob("trpo/CartPole-v1_*/evaluations.npz")))
    # CartPole pays 1 per step: an episode's own return is its length, which a learned reward is not
    np.testing.assert_array_equal(evaluations["results"], evaluations["ep_lengths"])
    assert evaluations["results"].shape == (4, 3)
    # enjoy makes the wrapper again, with an untrained reward model: it serves the environment's reward.
    # CartPole truncates at 500 steps, so 1,000 steps end at least 2 episodes however well the policy balances.
    out = zoo("rl_zoo3.enjoy", "--algo", "trpo", "--env", "CartPole-v1", "-f", logs, "--exp-id", 1,
              "-n", 1000, "--no-render", "--deterministic", cwd=tmp_path)  # fmt: skip
    rewards = [float(line.split(": ")[1]) for line in out.splitlines() if line.startswith("Episode Reward:")]
    lengths = [int(line.split()[-1]) for line in out.splitlines() if line.startswith("Episode Length")]
    assert len(rewards) >= 2 and rewards == lengths


def test_zoo_tuning_scores_each_trial_on_the_environments_return(demos, tmp_path):
    conf, logs = write_conf(tmp_path, demos, outside_training="env"), tmp_path / "logs"
    out = zoo("rl_zoo3.train", "--algo", "trpo", "--env", "CartPole-v1", "-conf", conf, "-f", logs, "-n", 1024,
              "-optimize", "--n-trials", 2, "--n-jobs", 1, "--sampler", "random", "--pruner", "none",
              "--n-evaluations", 1, "--eval-episodes", 2, "--seed", 0, cwd=tmp_path)  # fmt: skip
    assert "sail: discriminator update 1:" in out  # each trial trains the learned reward
    import pandas as pd

    trials = pd.read_csv(next(logs.glob("trpo/report_CartPole-v1_2-trials-1024-*.csv")))
    assert len(trials) == 2 and (trials["state"] == "COMPLETE").all()
    # the mean of 2 CartPole returns, which are episode lengths: a multiple of 0.5, at least 8
    assert all((2 * v).is_integer() and v >= 8 for v in trials["value"])


def test_the_shipped_zoo_files_name_sb3_sail_for_every_mujoco_task():
    conf = yaml.safe_load((ROOT / "examples" / "zoo" / "trpo.yml").read_text())
    assert set(conf) == {"Hopper-v4", "HalfCheetah-v4", "Walker2d-v4", "Ant-v4", "Reacher-v4", "Humanoid-v4"}
    for task, settings in conf.items():
        (wrapper,) = settings["vec_env_wrapper"]
        assert wrapper["sb3_sail.VecSAILWrapper"]["expert_demos"] == f"shipped:{task}"
        assert "sb3_sail.SAILCallback" in str(settings["callback"])
        assert settings["normalize"] == "{'norm_obs': True, 'norm_reward': False}"


def test_an_off_policy_zoo_file_trains_sac_on_the_relabelled_reward(pendulum_demos, tmp_path):
    demos = tmp_path / "pendulum.npz"
    pendulum_demos.save(demos)
    conf = tmp_path / "sail.py"
    conf.write_text(
        "from sb3_sail import SAILReplayBuffer\n"
        "hyperparams = {'Pendulum-v1': dict(n_timesteps=400, policy='MlpPolicy', learning_starts=100, "
        "replay_buffer_class=SAILReplayBuffer, policy_kwargs=dict(net_arch=[16]), callback=[{'sb3_sail.SAILReplayCallback': "
        f"dict(expert_demos={str(demos)!r}, method='sail-b', train_freq=50, verbose=1, "
        f"reward_kwargs=dict(red_kwargs={FAST_RED!r}))}}])}}\n"
    )
    logs = tmp_path / "logs"
    out = zoo("rl_zoo3.train", "--algo", "sac", "--env", "Pendulum-v1", "-conf", conf, "-f", logs, "--seed", 0,
              "--eval-freq", 200, "--eval-episodes", 2, cwd=tmp_path)  # fmt: skip
    assert "sail: discriminator update 6:" in out  # steps 150, 200, ..., 400
    evaluations = np.load(next(logs.glob("sac/Pendulum-v1_*/evaluations.npz")))
    assert evaluations["results"].shape == (2, 2) and (evaluations["results"] < 0).all()  # Pendulum's return; SAIL-b's is >= 0


def test_the_shipped_off_policy_zoo_file_relabels_every_mujoco_task():
    import runpy

    conf = runpy.run_path(str(ROOT / "examples" / "zoo" / "off_policy.py"))["hyperparams"]
    assert set(conf) == {"Hopper-v4", "HalfCheetah-v4", "Walker2d-v4", "Ant-v4", "Reacher-v4", "Humanoid-v4"}
    from sb3_sail import SAILReplayBuffer

    for task, settings in conf.items():
        assert settings["replay_buffer_class"] is SAILReplayBuffer
        ((name, kwargs),) = settings["callback"][0].items()
        assert name == "sb3_sail.SAILReplayCallback" and kwargs["expert_demos"] == f"shipped:{task}"
