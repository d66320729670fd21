import gymnasium as gym
import pytest

from sb3_sail.experiments.bc import make_bc_policy, make_bc_trainer
from sb3_sail.experiments.evaluation import evaluate

pytest.importorskip("imitation")


def test_bc_clones_a_scripted_expert_from_subsampled_pairs(cartpole_demos):
    env = gym.make("CartPole-v1")
    demos = cartpole_demos.take(2).subsample(5, seed=0)
    trainer = make_bc_trainer(demos, env.observation_space, env.action_space, seed=0)
    before = evaluate(lambda: gym.make("CartPole-v1"), lambda o: trainer.policy.predict(o, deterministic=True)[0], 5, seed=1)
    trainer.train(n_batches=1500, progress_bar=False)
    after = evaluate(lambda: gym.make("CartPole-v1"), lambda o: trainer.policy.predict(o, deterministic=True)[0], 5, seed=1)
    assert before.mean() < 100
    assert after.mean() > 400


def test_bc_policy_is_the_papers_network():
    env = gym.make("Pendulum-v1")
    policy = make_bc_policy(env.observation_space, env.action_space)
    sizes = [m.out_features for m in policy.mlp_extractor.policy_net if hasattr(m, "out_features")]
    assert sizes == [100, 100]


def test_bad_demos_are_refused(random_box_demos):
    env = gym.make("CartPole-v1")
    with pytest.raises(ValueError):
        make_bc_trainer(random_box_demos, env.observation_space, env.action_space, seed=0)
