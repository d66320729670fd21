import pytest
import torch as th

from sb3_sail.experiments.threads import torch_threads


def test_threads_are_set_inside_and_restored_after():
    before = th.get_num_threads()
    with torch_threads(1):
        assert th.get_num_threads() == 1
    assert th.get_num_threads() == before
    with torch_threads(0):  # 0: torch's own setting, untouched
        assert th.get_num_threads() == before


def test_negative_threads_are_refused():
    with pytest.raises(ValueError, match="threads must be >= 0"):
        with torch_threads(-1):
            pass


def test_train_runs_on_one_thread_by_default(monkeypatch, cartpole_demos, tmp_path):
    from test_runner import tiny_spec

    import sb3_sail.experiments.runner as runner

    seen = []
    monkeypatch.setattr(runner, "_train", lambda *args: seen.append(th.get_num_threads()))
    path = tmp_path / "d.npz"
    cartpole_demos.save(path)
    runner.train(tiny_spec(path, "gail"), tmp_path / "run")
    assert seen == [1]
