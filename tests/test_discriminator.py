import numpy as np
import torch as th

from sb3_sail import Discriminator


def test_separates_two_distinguishable_batches():
    th.manual_seed(0)
    rng = np.random.default_rng(0)
    disc = Discriminator(obs_dim=3, act_dim=1, learning_rate=1e-3)
    expert = th.as_tensor(rng.normal(1.0, 0.5, size=(256, 4)), dtype=th.float32)
    agent = th.as_tensor(rng.normal(-1.0, 0.5, size=(256, 4)), dtype=th.float32)
    before = disc.loss(agent, expert)[1]["disc_loss"]
    for _ in range(100):
        stats = disc.train_on(agent, expert, rng, batch_size=64)
    assert stats["disc_loss"] < 0.2 * before
    assert stats["disc_acc_agent"] > 0.95 and stats["disc_acc_expert"] > 0.95
    with th.no_grad():
        assert (disc(expert) > 0).float().mean() > 0.95  # expert is high
        assert (disc(agent) < 0).float().mean() > 0.95


def test_cannot_separate_identical_batches():
    th.manual_seed(0)
    rng = np.random.default_rng(1)
    disc = Discriminator(obs_dim=3, act_dim=1)
    data = th.as_tensor(rng.normal(size=(512, 4)), dtype=th.float32)
    for _ in range(20):
        stats = disc.train_on(data, data, rng, batch_size=128)
    assert abs(stats["disc_loss"] - 2 * np.log(2)) < 0.05


def test_observation_normaliser_sees_both_batches():
    disc = Discriminator(obs_dim=2, act_dim=1)
    agent, expert = th.zeros(10, 3), th.full((10, 3), 2.0)
    disc.train_on(agent, expert, np.random.default_rng(0))
    np.testing.assert_allclose(disc.obs_norm.mean.numpy(), [1.0, 1.0], rtol=1e-4)


def test_entropy_bonus_is_finite_for_extreme_logits():
    disc = Discriminator(obs_dim=1, act_dim=1)
    with th.no_grad():
        disc.net[-1].bias.fill_(1e4)
    loss, stats = disc.loss(th.zeros(4, 2), th.zeros(4, 2))
    assert th.isfinite(loss) and np.isfinite(stats["disc_entropy"])


def test_gradient_penalty_keeps_the_logits_of_separable_batches_moderate():
    import pytest

    rng = np.random.default_rng(0)
    agent = th.as_tensor(rng.normal(0.0, 1.0, size=(256, 4)), dtype=th.float32)
    expert = th.as_tensor(rng.normal(3.0, 1.0, size=(256, 4)), dtype=th.float32)
    logits = {}
    for weight in (0.0, 10.0):
        th.manual_seed(0)
        disc = Discriminator(3, 1, grad_penalty=weight, learning_rate=1e-3)
        for _ in range(300):
            stats = disc.train_on(agent, expert, np.random.default_rng(1), batch_size=64)
        with th.no_grad():
            logits[weight] = disc(agent).abs().mean().item()
        assert ("disc_grad_penalty" in stats) == bool(weight)
    # both separate the batches; without the penalty the logits grow without bound
    assert logits[10.0] < 0.5 * logits[0.0]
    assert "grad_penalty" not in Discriminator(3, 1).config  # configs saved before it existed are unchanged
    with pytest.raises(ValueError, match="grad_penalty"):
        Discriminator(3, 1, grad_penalty=-1.0)
