"""The example scripts run as the README says (tiny budgets)."""

import subprocess
import sys
from pathlib import Path

import pytest

EXAMPLES = Path(__file__).parent.parent / "examples"
TASK_SCRIPTS = ["hopper", "reacher", "half_cheetah", "walker2d", "ant", "humanoid"]


def test_every_mujoco_task_has_a_script():
    assert all((EXAMPLES / f"{name}.py").exists() for name in TASK_SCRIPTS)


def test_hopper_script_trains_and_evaluates(tmp_path):
    pytest.importorskip("mujoco")
    out = subprocess.run(
        [sys.executable, str(EXAMPLES / "hopper.py"), "--steps", "1024", "--eval-episodes", "1", "--save", str(tmp_path)],
        capture_output=True, text=True, check=True, timeout=300,
    ).stdout
    assert "200 expert pairs from 4 trajectories" in out and "SAIL-b:" in out
    assert {p.name for p in tmp_path.iterdir()} == {"policy.zip", "vecnormalize.pkl", "reward.pt"}
