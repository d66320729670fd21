"""Small torch building blocks shared by the support estimator and the discriminator."""

from __future__ import annotations

from collections.abc import Sequence

import torch as th
from torch import nn

__all__ = ["Moments", "RunningNorm", "mlp", "moments", "pooled"]


def mlp(in_dim: int, hidden: Sequence[int], out_dim: int, activation: type[nn.Module]) -> nn.Sequential:
    """:return: ``Linear -> activation`` for each hidden size, then a final ``Linear``"""
    layers: list[nn.Module] = []
    last = in_dim
    for size in hidden:
        layers += [nn.Linear(last, size), activation()]
        last = size
    layers.append(nn.Linear(last, out_dim))
    return nn.Sequential(*layers)


Moments = tuple[th.Tensor, th.Tensor, int]


def moments(x: th.Tensor) -> Moments:
    """:return: the mean and (biased) variance of the rows of ``x`` in float64, and their count"""
    x = x.to(th.float64)
    return x.mean(0), x.var(0, unbiased=False), x.shape[0]


def pooled(a: Moments, b: Moments) -> Moments:
    """:return: the :func:`moments` of the rows of two batches together (Chan et al.'s formula)"""
    (mean_a, var_a, n_a), (mean_b, var_b, n_b) = a, b
    n = n_a + n_b
    delta = mean_b - mean_a
    mean = mean_a + delta * n_b / n
    var = (var_a * n_a + var_b * n_b + delta.pow(2) * n_a * n_b / n) / n
    return mean, var, n


class RunningNorm(nn.Module):
    """
    Running mean and variance of inputs (Chan et al.'s parallel update, as SB3's
    ``RunningMeanStd``), kept as buffers so they travel with ``state_dict``.

    :param dim: input size
    :param clip: normalised values are clipped to ``[-clip, clip]``, which keeps networks
        finite for any finite input
    :param epsilon: added to the variance
    """

    mean: th.Tensor
    var: th.Tensor
    count: th.Tensor

    def __init__(self, dim: int, clip: float = 10.0, epsilon: float = 1e-8) -> None:
        super().__init__()
        self.clip, self.epsilon = clip, epsilon
        self.register_buffer("mean", th.zeros(dim, dtype=th.float64))
        self.register_buffer("var", th.ones(dim, dtype=th.float64))
        self.register_buffer("count", th.tensor(1e-4, dtype=th.float64))

    @th.no_grad()
    def update(self, x: th.Tensor) -> None:
        """:param x: a batch of rows"""
        self.update_moments(*moments(x))

    @th.no_grad()
    def update_moments(self, batch_mean: th.Tensor, batch_var: th.Tensor, batch_count: int) -> None:
        """Update with a batch given by its :func:`moments`."""
        delta = batch_mean - self.mean
        total = self.count + batch_count
        m2 = self.var * self.count + batch_var * batch_count + delta.pow(2) * self.count * batch_count / total
        self.mean += delta * batch_count / total
        self.var.copy_(m2 / total)
        self.count.copy_(th.as_tensor(total, dtype=th.float64))

    def forward(self, x: th.Tensor) -> th.Tensor:
        mean, std = self.mean.to(x.dtype), th.sqrt(self.var + self.epsilon).to(x.dtype)
        return ((x - mean) / std).clamp(-self.clip, self.clip)
