import socket

from stable_baselines3 import PPO

from sb3_sail.experiments.checkpoint import atomic_json
from sb3_sail.experiments.progress import PROGRESS, GridProgress, ProgressFileCallback, read_progress


def test_a_run_writes_its_step_count_where_any_node_can_read_it(tmp_path):
    model = PPO("MlpPolicy", "CartPole-v1", n_steps=64, batch_size=64, n_epochs=1, seed=0)
    model.learn(192, callback=ProgressFileCallback(tmp_path, total_steps=192, every_s=0.0))
    state = read_progress(tmp_path)
    assert state is not None and state["num_timesteps"] == 192 and state["total_steps"] == 192
    assert state["host"] == socket.gethostname() and state["running"]
    assert not read_progress(tmp_path, stale_s=0.0)["running"]  # a run that stopped writing is not under way
    assert read_progress(tmp_path / "elsewhere") is None


def test_the_driver_shows_a_bar_per_run_under_way_and_counts_finished_runs(tmp_path, capsys):
    folders = {name: tmp_path / name for name in ("a", "b", "c")}
    for folder in folders.values():
        folder.mkdir()
    atomic_json(
        folders["a"] / PROGRESS, {"num_timesteps": 300, "total_steps": 1000, "host": "node-1", "pid": 1, "updated": 1e12}
    )
    atomic_json(folders["b"] / PROGRESS, {"num_timesteps": 5, "total_steps": 1000, "host": "node-2", "pid": 2, "updated": 0.0})
    with GridProgress(total=4, finished=1, enabled=False) as display:
        display.poll(folders)
        assert display.under_way() == ["a"]  # b's file is stale, c has none
        tasks = {task.description.strip(): task for task in display.progress.tasks}
        assert tasks["a (node-1)"].completed == 300 and tasks["a (node-1)"].total == 1000
        assert tasks["runs"].completed == 1 and tasks["runs"].total == 4
        display.finished("a", "a: done (1.0 min)")
        assert display.under_way() == [] and display.progress.tasks[0].completed == 2
    assert "a: done (1.0 min)" in capsys.readouterr().out
