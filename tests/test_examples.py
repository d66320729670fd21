"""The example scripts run as the README says (tiny budgets)."""

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

EXAMPLES = Path(__file__).parent.parent / "examples"
TASK_SCRIPTS = ["hopper", "reacher", "half_cheetah", "walker2d", "ant", "humanoid"]


def run_example(script: str, *args: str) -> str:
    """:return: what ``python examples/<script> args...`` prints (it must succeed within 5 minutes)"""
    command = [sys.executable, str(EXAMPLES / script), *args]
    return subprocess.run(command, capture_output=True, text=True, check=True, timeout=300).stdout


def test_every_mujoco_task_has_a_script():
    assert all((EXAMPLES / f"{name}.py").exists() for name in TASK_SCRIPTS)


@pytest.mark.parametrize("script", TASK_SCRIPTS)
def test_each_task_script_trains_and_evaluates_on_the_environments_reward(script):
    pytest.importorskip("mujoco")
    out = run_example(f"{script}.py", "--steps", "1024", "--eval-episodes", "1")
    assert "expert pairs, expert return" in out and "SAIL-b:" in out and "over 1 episodes" in out


def test_task_scripts_show_the_plug_in_in_under_60_lines():
    for name in TASK_SCRIPTS:
        text = (EXAMPLES / f"{name}.py").read_text()
        # Humanoid goes off-policy (SAC): the replay buffer and its callback instead of the wrapper
        on_policy = "VecSAILWrapper(" in text and "venv.callback(" in text
        off_policy = "SAILReplayBuffer" in text and "SAILReplayCallback(" in text
        assert len(text.splitlines()) <= 60 and (off_policy if name == "humanoid" else on_policy), name
        assert "sb3_sail.experiments" not in text, name  # the plug-in alone


def test_collect_demos_records_metadata_and_stores_subsampled(tmp_path):
    pytest.importorskip("Box2D")
    from sb3_sail import load_demos

    out = tmp_path / "demos.npz"
    subprocess.run(
        [
            sys.executable,
            str(EXAMPLES / "collect_demos.py"),
            "--env",
            "LunarLander",
            "--out",
            str(out),
            "--episodes",
            "2",
            "--eval-episodes",
            "2",
            "--store-every",
            "5",
            "--note",
            "a caveat",
        ],
        capture_output=True,
        text=True,
        check=True,
        timeout=300,
    )
    demos = load_demos(out)
    meta = demos.metadata
    assert demos.n_trajectories == 2 and meta["subsample_every"] == 5 and meta["note"] == "a caveat"
    # full episode lengths survive the subsampling; the stored trajectories keep one pair in 5
    assert all(abs(stored - full / 5) <= 1 for stored, full in zip(demos.lengths, meta["episode_lengths"], strict=False))
    assert meta["expert_eval_episodes"] == 2 and meta["expert_episode_length_mean"] > 0


def test_sac_hopper_script_trains_off_policy_with_absorbing_states(tmp_path):
    pytest.importorskip("mujoco")
    out = run_example(
        "sac_hopper.py",
        *("--steps", "300", "--learning-starts", "100", "--eval-episodes", "1", "--absorbing", "--no-progress"),
        *("--save", str(tmp_path)),
    )
    assert "200 expert pairs from 4 trajectories; sail-b" in out and "SAC + sail-b:" in out
    assert {p.name for p in tmp_path.iterdir()} == {"policy.zip", "reward.pt"}


def test_lunar_lander_script_trains_with_its_cloning_pull_and_evaluates(tmp_path):
    pytest.importorskip("Box2D")
    args = ["--steps", "2048", "--n-envs", "2", "--dummy", "--episodes", "2", "--eval-episodes", "2", "--pull-steps", "5"]
    out = run_example("lunar_lander.py", *args, "--no-progress", "--save", str(tmp_path))
    assert "2 expert episodes" in out and "landed (return >= 200)" in out
    assert len(np.load(tmp_path / "eval_returns.npy")) == 2


def test_the_own_task_script_records_trains_and_evaluates_with_one_environment():
    out = run_example("own_task_ppo.py", "--steps", "2048", "--episodes", "1", "--eval-episodes", "1")
    assert "1 expert episodes, 200 pairs" in out and "PPO on the learned reward:" in out and "(expert -" in out


def test_the_save_and_resume_script_goes_on_from_the_saved_reward_and_policy(tmp_path):
    out = run_example("save_and_resume.py", "--out", str(tmp_path), "--steps", "2048")
    assert "saved after 2048 steps and 1 discriminator updates" in out
    assert "resumed to 4096 steps and 2 discriminator updates (from 1)" in out  # the loaded reward trains on
    assert {p.name for p in tmp_path.iterdir()} == {"demos.npz", "policy.zip", "reward.pt"}


def test_the_collapse_script_shows_the_monitors_warning_for_a_run_that_has_not_learned():
    out = run_example("collapse_warning.py")
    assert "1 collapse warning(s); the monitor's reports: ['unlearned']" in out
    assert "CollapseWarning: Training ended with the policy at" in out and "It has not learned the task" in out
