import gymnasium as gym
import numpy as np
import torch as th
from conftest import cartpole_expert
from stable_baselines3 import PPO
from stable_baselines3.common.env_util import make_vec_env

from sb3_sail.experiments.evaluation import EvalCurveCallback, evaluate, model_policy, random_policy


def test_evaluate_returns_the_environments_return():
    returns = evaluate(lambda: gym.make("CartPole-v1"), cartpole_expert, 3, seed=0)
    assert returns.tolist() == [500.0, 500.0, 500.0]
    rand = evaluate(lambda: gym.make("CartPole-v1"), random_policy(gym.make("CartPole-v1").action_space, 0), 5, seed=0)
    assert rand.mean() < 100
    # seeded: the same episodes again
    assert (
        evaluate(lambda: gym.make("CartPole-v1"), random_policy(gym.make("CartPole-v1").action_space, 0), 5, seed=0).tolist()
        == rand.tolist()
    )


def test_curve_every_n_steps_and_best_snapshots():
    model = PPO(
        "MlpPolicy",
        make_vec_env("CartPole-v1", n_envs=2, seed=0),
        n_steps=32,
        batch_size=64,
        policy_kwargs={"net_arch": [8]},
        seed=0,
    )
    bests = []
    callback = EvalCurveCallback(lambda: gym.make("CartPole-v1"), every=128, episodes=2, seed=0, on_best=bests.append)
    model.learn(512, callback=callback)
    assert [p[0] for p in callback.curve] == [128, 256, 384, 512]
    means = [p[1] for p in callback.curve]
    assert bests == [m for i, m in enumerate(means) if m > max(means[:i], default=-np.inf)]
    assert callback.best == max(means)


def test_model_policy_gives_the_mean_before_clipping_on_request():
    model = PPO("MlpPolicy", "Pendulum-v1", seed=0)
    with th.no_grad():
        model.policy.action_net.bias.fill_(5.0)  # a mean past the bound of 2
    obs = np.zeros(3, dtype=np.float32)
    assert model_policy(model)(obs).tolist() == [2.0]
    raw = model_policy(model, clip=False)(obs)
    assert raw.shape == (1,) and raw[0] > 4.0
    assert model_policy(model, clip=False)(np.zeros((2, 3), dtype=np.float32)).shape == (2, 1)  # vectorised
