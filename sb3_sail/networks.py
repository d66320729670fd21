"""Small torch building blocks shared by the support estimator and the discriminator."""

from __future__ import annotations

from collections.abc import Sequence

import torch as th
from torch import nn

__all__ = ["RunningNorm", "mlp"]


def mlp(in_dim: int, hidden: Sequence[int], out_dim: int, activation: type[nn.Module]) -> nn.Sequential:
    """:return: ``Linear -> activation`` for each hidden size, then a final ``Linear``"""
    layers: list[nn.Module] = []
    last = in_dim
    for size in hidden:
        layers += [nn.Linear(last, size), activation()]
        last = size
    layers.append(nn.Linear(last, out_dim))
    return nn.Sequential(*layers)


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
        x = x.to(th.float64)
        batch_mean, batch_var, batch_count = x.mean(0), x.var(0, unbiased=False), x.shape[0]
        delta = batch_mean - self.mean
        total = self.count + batch_count
        m2 = self.var * self.count + batch_var * batch_count + delta.pow(2) * self.count * batch_count / total
        self.mean += delta * batch_count / total
        self.var.copy_(m2 / total)
        self.count.copy_(th.as_tensor(total, dtype=th.float64))

    def forward(self, x: th.Tensor) -> th.Tensor:
        mean, std = self.mean.to(x.dtype), th.sqrt(self.var + self.epsilon).to(x.dtype)
        return ((x - mean) / std).clamp(-self.clip, self.clip)
