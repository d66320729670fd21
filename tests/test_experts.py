import json

import gymnasium as gym
import numpy as np
import pytest
from conftest import StopAt
from sb3_contrib import TRPO

from sb3_sail.experiments.experts import (
    EXPERT_HYPERPARAMS,
    expert_folder,
    load_expert,
    train_expert,
)

pytest.importorskip("mujoco")


def test_resume_continues_from_the_checkpoint_step_count(tmp_path):
    first = train_expert(
        "Hopper-v4", tmp_path, total_steps=8192, checkpoint_every_steps=4096, callback=StopAt(4096), eval_every=None
    )
    saved = json.loads((tmp_path / "checkpoint" / "state.json").read_text())["num_timesteps"]
    assert saved == first.num_timesteps and 4096 <= saved < 8192

    second = train_expert("Hopper-v4", tmp_path, total_steps=8192, checkpoint_every_steps=4096, eval_every=None)
    assert second.num_timesteps == 8192
    assert json.loads((tmp_path / "checkpoint" / "state.json").read_text())["num_timesteps"] == 8192

    policy = load_expert(tmp_path, "Hopper-v4")
    env = gym.make("Hopper-v4")
    obs, _ = env.reset(seed=0)
    action = policy(obs)
    assert env.action_space.contains(np.asarray(action, dtype=np.float32))


def test_an_expert_of_another_size_and_its_unclipped_actions(tmp_path):
    train_expert("Hopper-v4", tmp_path, total_steps=2048, eval_every=None, policy_kwargs={"net_arch": [32, 32]})
    clipped, raw = load_expert(tmp_path, "Hopper-v4"), load_expert(tmp_path, "Hopper-v4", clip=False)
    env = gym.make("Hopper-v4")
    obs, _ = env.reset(seed=0)
    observations = [obs]
    for _ in range(200):
        obs, *_ = env.step(env.action_space.sample())
        observations.append(obs)
    sampled_actions = np.array([raw(o) for o in observations])
    # the clipped policy is the unclipped one cut to the bounds
    np.testing.assert_allclose([clipped(o) for o in observations], np.clip(sampled_actions, -1, 1), atol=1e-6)
    assert sampled_actions.shape == (201, 3)
    model = TRPO.load(tmp_path / "checkpoint" / "model.zip")
    assert model.policy_kwargs["net_arch"] == [32, 32] and model.policy.mlp_extractor.policy_net[0].out_features == 32


def test_every_mujoco_task_has_zoo_hyperparameters():
    assert set(EXPERT_HYPERPARAMS) == {"Hopper-v4", "Reacher-v4", "HalfCheetah-v4", "Walker2d-v4", "Ant-v4", "Humanoid-v4"}
    for spec in EXPERT_HYPERPARAMS.values():
        assert spec["batch"] == 2048 and spec["kwargs"]["n_critic_updates"] == 20


def test_unknown_task():
    with pytest.raises(ValueError, match="No expert hyperparameters"):
        train_expert("CartPole-v1", "unused")


def test_best_policy_is_kept_and_preferred(tmp_path):
    train_expert("Hopper-v4", tmp_path, total_steps=6144, eval_every=2048, eval_episodes=2)
    best = json.loads((tmp_path / "best" / "state.json").read_text())
    assert best["num_timesteps"] in (2048, 4096, 6144) and best["eval_episodes"] == 2
    assert np.isfinite(best["eval_return_mean"])
    assert expert_folder(tmp_path) == tmp_path / "best"
    # a resumed run keeps the earlier best unless it beats it
    train_expert("Hopper-v4", tmp_path, total_steps=8192, eval_every=2048, eval_episodes=2)
    assert json.loads((tmp_path / "best" / "state.json").read_text())["eval_return_mean"] >= best["eval_return_mean"]
    assert expert_folder(tmp_path / "nothing") == tmp_path / "nothing" / "checkpoint"


def test_offpolicy_expert_resumes_with_a_refilled_buffer(tmp_path, monkeypatch):
    from sb3_sail.experiments import experts

    monkeypatch.setitem(
        experts.OFFPOLICY_EXPERT_HYPERPARAMS, "Pendulum-v1", dict(total_steps=0, kwargs=dict(learning_starts=50))
    )
    first = experts.train_offpolicy_expert("Pendulum-v1", tmp_path, 200, seed=0, eval_every=100, eval_episodes=1)
    assert first.num_timesteps == 200
    resumed = experts.train_offpolicy_expert("Pendulum-v1", tmp_path, 400, seed=0, refill_steps=80, eval_every=None)
    # the refill's 80 steps of the policy count as steps of the run; the buffer holds them and what followed
    assert resumed.num_timesteps == 400 and resumed.replay_buffer.size() == 200
    assert (resumed.replay_buffer.actions[:80] <= 1).all() and (resumed.replay_buffer.actions[:80] >= -1).all()
    policy = experts.load_expert(tmp_path, "Pendulum-v1")  # SAC, read from the checkpoint's state
    assert policy(np.zeros(3, dtype=np.float32)).shape == (1,)
