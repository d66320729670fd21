import numpy as np
import torch as th

from sb3_sail.rewards.networks import RunningNorm, mlp, moments, pooled


def test_running_norm_matches_full_batch_statistics():
    rng = np.random.default_rng(0)
    data = rng.normal(3.0, 2.0, size=(500, 4))
    norm = RunningNorm(4)
    for chunk in np.array_split(data, 7):
        norm.update(th.as_tensor(chunk))
    np.testing.assert_allclose(norm.mean.numpy(), data.mean(0), rtol=1e-5)
    np.testing.assert_allclose(norm.var.numpy(), data.var(0), rtol=1e-4)
    z = norm(th.as_tensor(data, dtype=th.float32)).numpy()
    np.testing.assert_allclose(z.mean(0), 0.0, atol=1e-3)


def test_pooled_moments_are_those_of_both_batches_together():
    rng = np.random.default_rng(1)
    a, b = th.as_tensor(rng.normal(0.0, 1.0, (256, 3))), th.as_tensor(rng.normal(5.0, 3.0, (8000, 3)))
    mean, var, n = pooled(moments(a), moments(b))
    whole_mean, whole_var, whole_n = moments(th.cat([a, b]))
    assert n == whole_n == 8256
    np.testing.assert_allclose(mean.numpy(), whole_mean.numpy(), rtol=1e-12)
    np.testing.assert_allclose(var.numpy(), whole_var.numpy(), rtol=1e-12)
    one, other = RunningNorm(3), RunningNorm(3)
    one.update(th.cat([a, b]))
    other.update_moments(mean, var, n)
    np.testing.assert_allclose(other.var.numpy(), one.var.numpy(), rtol=1e-12)


def test_running_norm_clips_extreme_inputs():
    norm = RunningNorm(2, clip=10.0)
    norm.update(th.randn(100, 2))
    out = norm(th.tensor([[1e30, -1e30]]))
    assert th.equal(out, th.tensor([[10.0, -10.0]]))


def test_mlp_shape():
    net = mlp(5, [7, 7], 3, th.nn.Tanh)
    assert net(th.zeros(2, 5)).shape == (2, 3)
    assert sum(isinstance(m, th.nn.Linear) for m in net) == 3
