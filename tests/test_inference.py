import numpy as np
import pytest
import torch as th
from conftest import FAST_RED

from sb3_sail import METHODS, SAILReward
from sb3_sail.reward import combine, combine_numpy


@pytest.mark.parametrize("method", METHODS)
def test_numpy_path_equals_torch_before_and_after_training(method, random_box_demos, pendulum_env):
    red_kwargs = FAST_RED if method in ("red", "sail", "sail-b") else None
    model = SAILReward(
        pendulum_env.observation_space,
        pendulum_env.action_space,
        random_box_demos,
        method=method,
        red_kwargs=red_kwargs,
        seed=0,
    )
    rng = np.random.default_rng(0)
    obs, acts = rng.normal(0, 3, size=(200, 3)), rng.uniform(-3, 3, size=(200, 1))
    for _ in range(3):
        np.testing.assert_allclose(model(obs, acts), model.components(obs, acts)["reward"], rtol=2e-4, atol=1e-6)
        model.train_discriminator(obs + 0.5, acts)  # the numpy copy must follow the new weights


def test_numpy_combine_equals_torch_for_extreme_logits():
    logits = np.array([-1e4, -80.0, -1.0, 0.0, 3.0, 80.0, 1e4], dtype=np.float32)
    r_red = np.linspace(0, 1, len(logits), dtype=np.float32)
    for method in METHODS:
        ours = combine_numpy(method, logits, r_red)
        theirs = combine(method, th.as_tensor(logits), th.as_tensor(r_red)).numpy()
        assert np.isfinite(ours).all()
        np.testing.assert_allclose(ours, theirs, rtol=1e-5, atol=1e-7)


@pytest.mark.parametrize(
    "archs",
    [((64, 64), (64,)), ((64,), ()), ((), (32, 32)), ((), ())],
    ids=["default-like", "linear-predictor", "linear-target", "both-linear"],
)
def test_numpy_path_equals_torch_for_any_support_architecture(archs, random_box_demos, pendulum_env):
    target_arch, predictor_arch = archs
    red_kwargs = dict(FAST_RED, target_arch=target_arch, predictor_arch=predictor_arch)
    model = SAILReward(
        pendulum_env.observation_space, pendulum_env.action_space, random_box_demos, "sail-b", red_kwargs=red_kwargs, seed=0
    )
    rng = np.random.default_rng(1)
    for n in (1, 8, 64):
        obs, acts = rng.normal(0, 3, size=(n, 3)), rng.uniform(-3, 3, size=(n, 1))
        np.testing.assert_allclose(model(obs, acts), model.components(obs, acts)["reward"], rtol=2e-4, atol=1e-6)


def test_numpy_path_clips_extreme_inputs_as_torch_does(random_box_demos, pendulum_env):
    model = SAILReward(pendulum_env.observation_space, pendulum_env.action_space, random_box_demos, "sail-b", seed=0)
    model.train_discriminator(np.zeros((32, 3)), np.zeros((32, 1)))
    obs = np.array([[1e30, -1e30, 0.0], [np.inf, -np.inf, 1e3], [3e38, 1.0, -2.0], [1e4, -1e4, 5.0]])
    acts = np.array([[1e30], [-np.inf], [0.5], [-7.0]])
    ours, theirs = model(obs, acts), model.components(obs, acts)
    assert np.isfinite(ours).all()
    np.testing.assert_allclose(ours, theirs["reward"], rtol=2e-4, atol=1e-6)
    np.testing.assert_allclose(model._numpy.logits(model.inputs(obs, acts)), theirs["logits"], rtol=2e-4, atol=1e-4)
