"""The Ray backend of ``run_benchmark`` on a local Ray started by the tests (loopback, 2 CPUs, no dashboard)."""

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
import yaml
from test_runner import tiny_spec

from sb3_sail.experiments.benchmark import grid_status, run_benchmark
from sb3_sail.experiments.spec import run_settings
from sb3_sail.experiments.study import load_results, results_rows

ray = pytest.importorskip("ray")

# what differs between two runs of the same spec: the clock, and where it ran
TIMINGS = {"wall_s", "train_wall_s", "previous_wall_s"}


@pytest.fixture(scope="module")
def local_ray():
    # Ray runs its workers at nice 15: beside other jobs (CI's second stage, a benchmark) they would starve
    before = os.environ.get("RAY_worker_niceness")
    os.environ["RAY_worker_niceness"] = "0"
    ray.init(num_cpus=2, include_dashboard=False, _node_ip_address="127.0.0.1", log_to_driver=False)
    yield ray.get_runtime_context().gcs_address
    ray.shutdown()
    if before is None:
        del os.environ["RAY_worker_niceness"]
    else:
        os.environ["RAY_worker_niceness"] = before


@pytest.fixture
def demos_file(cartpole_demos, tmp_path):
    path = tmp_path / "cartpole.npz"
    cartpole_demos.save(path)
    return path


def _files(root: Path) -> set[str]:
    """The files of a benchmark folder, TensorBoard's event files (named by host and time) as their folder."""
    return {
        str(p.relative_to(root).parent if "tb" in p.parts else p.relative_to(root)) for p in root.rglob("*") if p.is_file()
    }


def _without_timings(result: dict) -> dict:
    return {k: v for k, v in result.items() if k not in TIMINGS}


def test_the_same_grid_on_ray_and_on_the_local_pool_gives_the_same_runs(local_ray, demos_file, tmp_path):
    specs = [
        tiny_spec(demos_file, method, seed=seed, total_steps=1024, final_episodes=1)
        for seed in (0, 1)
        for method in ("red", "gail")
    ]
    on_ray = run_benchmark(specs, tmp_path / "ray", backend="ray", progress=False, poll_s=0.5)
    local = run_benchmark(specs, tmp_path / "local", workers=2, progress=False)
    assert [o.status for o in on_ray] == [o.status for o in local] == ["done"] * 4
    assert _files(tmp_path / "ray") - {"driver.json"} == _files(tmp_path / "local")
    for spec in specs:
        results = [json.loads((tmp_path / root / spec.name / "result.json").read_text()) for root in ("ray", "local")]
        assert _without_timings(results[0]) == _without_timings(results[1])
    rows = [results_rows(load_results(tmp_path / root)) for root in ("ray", "local")]
    assert rows[0] == rows[1] and len(rows[0]) == 4


def test_a_failing_run_is_recorded_and_the_grid_goes_on(local_ray, demos_file, tmp_path):
    specs = [tiny_spec(tmp_path / "missing.npz", "gail", total_steps=1024), tiny_spec(demos_file, "red", total_steps=1024)]
    outcomes = run_benchmark(specs, tmp_path / "bench", backend="ray", progress=False, poll_s=0.5)
    assert [o.status for o in outcomes] == ["failed", "done"]
    assert "FileNotFoundError" in outcomes[0].message
    assert (tmp_path / "bench" / specs[0].name / "error.txt").exists()
    name, status = grid_status(tmp_path / "bench")[1]
    assert name == specs[1].name and status.startswith("finished: final policy")


def test_a_node_that_does_not_see_the_folder_fails_its_runs_with_a_message(local_ray, demos_file, tmp_path):
    from sb3_sail.experiments.ray_backend import _run_on_node

    (tmp_path / "driver.json").write_text(json.dumps({"token": "the driver's"}))
    with pytest.raises(FileNotFoundError, match="the nodes must share it at the same path"):
        _run_on_node(print, (), str(tmp_path), "another driver's")


def test_a_killed_driver_started_again_keeps_the_finished_runs(local_ray, demos_file, tmp_path):
    config = tmp_path / "grid.yaml"
    settings = run_settings(tiny_spec(demos_file, "red").to_dict())  # as JSON gives them
    settings = {
        k: settings[k]
        for k in ("demos", "n_trajectories", "subsample", "n_envs", "eval_every", "eval_episodes", "reward_kwargs")
    }
    grids = [{"methods": ["red"], "total_steps": 1024}, {"methods": ["gail"], "total_steps": 8192}]
    config.write_text(
        yaml.safe_dump({"tasks": ["CartPole-v1"], "seeds": [0], "final_episodes": 1, "grids": grids, **settings})
    )
    root = tmp_path / "bench"
    # red short, gail long: the driver is killed while gail is under way (--cpus-per-run 2: one run at a time)
    command = [sys.executable, "-m", "sb3_sail", "benchmark", "--config", str(config), "--out", str(root), "--backend", "ray",
               "--address", local_ray, "--cpus-per-run", "2", "--checkpoint-every", "0", "--no-progress"]  # fmt: skip
    driver = subprocess.Popen(command, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    red = root / "CartPole-v1/red/seed_0/result.json"
    deadline = time.monotonic() + 300
    while not red.exists() and driver.poll() is None and time.monotonic() < deadline:
        time.sleep(0.2)
    assert red.exists(), "the first run did not finish"
    stamp = red.stat().st_mtime_ns
    os.kill(driver.pid, signal.SIGKILL)
    driver.wait()
    assert not (root / "CartPole-v1/gail/seed_0/result.json").exists()

    again = subprocess.run(command, capture_output=True, text=True, timeout=600)
    assert again.returncode == 0, again.stderr
    assert "2 of 2 runs finished" in again.stdout
    assert "CartPole-v1/gail/seed_0: done" in again.stdout and "red/seed_0: done" not in again.stdout
    assert red.stat().st_mtime_ns == stamp  # kept, not recomputed
