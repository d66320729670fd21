import json
import shutil

import gymnasium as gym
import numpy as np
import pytest
from stable_baselines3 import PPO
from stable_baselines3.common.env_util import make_vec_env
from stable_baselines3.common.vec_env import VecNormalize

from sb3_sail.experiments.checkpoint import (
    RunCheckpointCallback,
    complete_generation,
    load_policy,
    read_state,
    recover,
    restore_normalizer,
    save_checkpoint,
)


def test_checkpoint_round_trip_with_normalizer(tmp_path):
    venv = VecNormalize(make_vec_env("Pendulum-v1", n_envs=2, seed=0))
    model = PPO("MlpPolicy", venv, n_steps=64, batch_size=64, policy_kwargs={"net_arch": [8]}, seed=0)
    model.learn(128)
    save_checkpoint(model, tmp_path, extra=lambda f: (f / "extra.txt").write_text("x"), note="hi")
    assert read_state(tmp_path) == {"num_timesteps": 128, "note": "hi"} and (tmp_path / "extra.txt").exists()
    assert not list(tmp_path.glob("*.tmp*"))  # every file renamed into place

    fresh = VecNormalize(make_vec_env("Pendulum-v1", n_envs=2, seed=1))
    assert restore_normalizer(fresh, tmp_path)
    np.testing.assert_array_equal(fresh.obs_rms.mean, venv.obs_rms.mean)
    obs = np.array([0.5, -0.5, 1.0], dtype=np.float32)
    policy = load_policy(tmp_path, PPO, lambda: gym.make("Pendulum-v1"))
    expected, _ = model.predict(venv.normalize_obs(obs), deterministic=True)
    np.testing.assert_allclose(policy(obs), expected)  # the loaded policy normalises raw observations itself


def test_incomplete_checkpoint(tmp_path):
    (tmp_path / "model.zip").write_bytes(b"half")
    assert read_state(tmp_path) is None
    with pytest.raises(FileNotFoundError, match="No complete checkpoint"):
        load_policy(tmp_path, PPO, lambda: gym.make("Pendulum-v1"))


def test_callback_saves_every_n_steps_and_at_the_end(tmp_path):
    model = PPO(
        "MlpPolicy", make_vec_env("CartPole-v1", n_envs=1, seed=0), n_steps=64, batch_size=64, policy_kwargs={"net_arch": [8]}
    )
    callback = RunCheckpointCallback(tmp_path, every_steps=64, state=lambda: {"k": 1})
    model.learn(192, callback=callback)
    assert callback.n_saved == 3  # between rollouts at 64 and 128, and at the end (192)
    assert json.loads((tmp_path / "state.json").read_text()) == {"num_timesteps": 192, "k": 1}


def test_run_missing_runs_only_what_the_file_lacks_and_keeps_each_result_at_once(tmp_path, capsys):
    from sb3_sail.experiments.checkpoint import read_json, run_missing

    path = tmp_path / "not yet" / "results.json"  # the folder is made, the first result is not lost
    calls = []

    def job(key, fail=False):
        def run():
            calls.append(key)
            if fail:
                raise RuntimeError("stopped")
            return {"value": key}

        return run

    with pytest.raises(RuntimeError, match="stopped"):
        run_missing(path, {"a": job("a"), "b": job("b", fail=True)})
    assert read_json(path) == {"a": {"value": "a"}}  # saved before the next job started
    done = run_missing(path, {"a": job("a"), "b": job("b")}, show=lambda result: result["value"].upper())
    assert done == {"a": {"value": "a"}, "b": {"value": "b"}} and calls == ["a", "b", "b"]
    assert capsys.readouterr().out.splitlines()[-1] == "b: B"


def _tree(folder):
    return {p.relative_to(folder): p.read_bytes() for p in sorted(folder.rglob("*")) if p.is_file()}


def test_readers_move_and_delete_nothing_of_a_swap_in_progress(tmp_path):
    model = PPO("MlpPolicy", make_vec_env("Pendulum-v1", n_envs=1, seed=0), n_steps=64, batch_size=64, seed=0)
    checkpoint = tmp_path / "checkpoint"
    save_checkpoint(model, checkpoint, note="old")
    # a trainer writing its next generation: checkpoint.new is half-written, checkpoint/ is complete
    (tmp_path / "checkpoint.new").mkdir()
    (tmp_path / "checkpoint.new" / "model.zip").write_bytes(b"half a model")
    before = _tree(tmp_path)
    assert read_state(checkpoint)["note"] == "old"
    load_policy(checkpoint, PPO, lambda: gym.make("Pendulum-v1"))
    assert _tree(tmp_path) == before  # the trainer's checkpoint.new is where it left it
    # stopped between the two renames: only checkpoint.old is complete; readers find it there, move nothing
    shutil.rmtree(tmp_path / "checkpoint.new")
    (tmp_path / "checkpoint").rename(tmp_path / "checkpoint.old")
    before = _tree(tmp_path)
    assert read_state(checkpoint)["note"] == "old" and complete_generation(checkpoint) == tmp_path / "checkpoint.old"
    load_policy(checkpoint, PPO, lambda: gym.make("Pendulum-v1"))
    assert _tree(tmp_path) == before
    recover(checkpoint)  # the trainer, under its lock, puts it back
    assert (checkpoint / "state.json").exists() and not (tmp_path / "checkpoint.old").exists()


def test_a_truncated_normaliser_file_is_one_value_error(tmp_path):
    venv = VecNormalize(make_vec_env("Pendulum-v1", n_envs=1, seed=0))
    model = PPO("MlpPolicy", venv, n_steps=64, batch_size=64, seed=0)
    save_checkpoint(model, tmp_path / "checkpoint")
    path = tmp_path / "checkpoint" / "vecnormalize.npz"
    path.write_bytes(path.read_bytes()[:100])
    with pytest.raises(ValueError, match=r"vecnormalize\.npz: cannot read the normaliser's statistics: .*truncated"):
        restore_normalizer(venv, tmp_path / "checkpoint")
