import gymnasium as gym
import numpy as np
import pytest
import torch as th
from conftest import FAST_RED

from sb3_sail.rewards.methods import ADVERSARIAL_TERMS, METHODS, PAPER_METHODS, REWARD_METHODS, RewardMethod, get_method


def paper_reward(method: RewardMethod, logits: np.ndarray, r_red: np.ndarray) -> np.ndarray:
    """The method's formula written out in the paper's D (probability of the agent)."""
    d = 1.0 / (1.0 + np.exp(logits))
    terms = {None: 1.0, "-log D": -np.log(d), "1 - D": 1.0 - d}
    return (r_red if method.uses_support else 1.0) * terms[method.adversarial] - (d if method.signed else 0.0)


@pytest.mark.parametrize("name", METHODS)
def test_torch_and_numpy_agree_and_match_the_formula(name):
    method = get_method(name)
    rng = np.random.default_rng(0)
    logits, r_red = rng.normal(0, 3, size=500), rng.uniform(size=500)
    expected = paper_reward(method, logits, r_red)
    np.testing.assert_allclose(method.numpy(logits, r_red), expected, rtol=1e-6, atol=1e-9)
    np.testing.assert_allclose(method.torch(th.as_tensor(logits), th.as_tensor(r_red)).numpy(), expected, rtol=1e-6, atol=1e-9)


@pytest.mark.parametrize("name", METHODS)
def test_finite_for_extreme_logits(name):
    logits = np.array([-3e38, -1e4, -50.0, 0.0, 50.0, 1e4, 3e38], dtype=np.float32)
    r_red = np.ones_like(logits)
    method = get_method(name)
    assert np.isfinite(method.numpy(logits, r_red)).all()
    assert th.isfinite(method.torch(th.as_tensor(logits), th.as_tensor(r_red))).all()


def test_registry_names_the_papers_methods_with_their_parts():
    assert PAPER_METHODS == ("red", "gail", "gail-b", "sail", "sail-b")
    assert METHODS == (*PAPER_METHODS, "gail-s", "sail-s")
    assert {n: (m.uses_support, m.uses_discriminator) for n, m in REWARD_METHODS.items()} == {
        "red": (True, False),
        "gail": (False, True),
        "gail-b": (False, True),
        "sail": (True, True),
        "sail-b": (True, True),
        "gail-s": (False, True),
        "sail-s": (True, True),
    }
    assert get_method("sail-b").formula == "r_red * (1 - D)" and get_method("gail").formula == "-log D"
    assert get_method("sail-s").formula == "r_red * (1 - D) - D" and get_method("gail-s").formula == "(1 - D) - D"


def test_a_new_entry_is_a_complete_method():
    # what adding a method takes: one entry, and its rewards follow
    variant = RewardMethod("sail-log", "SAIL-log", uses_support=True, adversarial="-log D")
    np.testing.assert_allclose(variant.numpy(np.zeros(2), np.full(2, 0.5)), 0.5 * np.log(2.0))
    with pytest.raises(ValueError, match="unknown adversarial term"):
        RewardMethod("x", "X", uses_support=True, adversarial="log(1 - D)")
    with pytest.raises(ValueError, match="needs the support estimate, a discriminator, or both"):
        RewardMethod("x", "X", uses_support=False, adversarial=None)
    assert set(ADVERSARIAL_TERMS) == {"-log D", "1 - D"}
    with pytest.raises(ValueError, match="signed=True subtracts D"):
        RewardMethod("x", "X", uses_support=True, adversarial="-log D", signed=True)


def test_unknown_method_lists_the_known_ones():
    with pytest.raises(ValueError, match="expected one of red, gail, gail-b, sail, sail-b, gail-s, sail-s"):
        get_method("bc")


def test_missing_inputs_are_named():
    with pytest.raises(ValueError, match="needs r_red"):
        get_method("sail-b").numpy(np.zeros(2), None)


@pytest.mark.parametrize(("method", "reaches_goal"), [("sail-b", False), ("sail-s", True)])
def test_signed_reward_ends_the_episode_at_the_goal_where_the_papers_pays_to_walk_on(method, reaches_goal):
    # The survival bias in miniature: the paper's SAIL-b pays every step, so walking back and
    # forth to the time limit earns more than reaching the goal; SAIL-s charges the steps that
    # look like the agent's, and neither walks on nor crashes.
    from stable_baselines3 import PPO
    from stable_baselines3.common.vec_env import DummyVecEnv

    from sb3_sail import VecSAILWrapper
    from sb3_sail.demos.rollouts import collect_demos
    from sb3_sail.experiments.corridor import CORRIDOR_ID, corridor_expert

    def make():
        return gym.make(CORRIDOR_ID)

    demos = collect_demos(make(), corridor_expert, n_episodes=10, seed=0)
    venv = VecSAILWrapper(DummyVecEnv([make] * 4), demos, method=method, red_kwargs=FAST_RED, seed=0)
    model = PPO("MlpPolicy", venv, n_steps=128, seed=0)
    # a discriminator that keeps up with this small task: several steps on every rollout
    model.learn(8000, callback=venv.callback(train_freq=1, epochs=5, batch_size=64))
    env = make()
    obs, _ = env.reset(seed=0)
    steps, terminated, truncated = 0, False, False
    while not (terminated or truncated):
        obs, reward, terminated, truncated, _ = env.step(int(model.predict(obs, deterministic=True)[0]))
        steps += 1
    assert (terminated and reward == 1.0 and steps == 6) == reaches_goal
    assert truncated != reaches_goal  # the paper's reward: still walking at the time limit
