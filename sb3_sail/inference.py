"""
A numpy copy of the reward networks, for rewarding one environment step at a time.

A step rewards a handful of pairs; there, torch's per-operation overhead (a few microseconds
per layer) costs more than the arithmetic, and numpy is several times faster. The copy is
taken after every change of the weights and checked against torch in the tests.
"""

from __future__ import annotations

import numpy as np
from torch import nn

from sb3_sail.discriminator import Discriminator
from sb3_sail.support import SupportEstimator

__all__ = ["NumpyReward"]


# A layer: (weight.T, bias, activation), activation "tanh", a leaky-ReLU slope, or None.
Layer = tuple[np.ndarray, np.ndarray, "str | float | None"]


def _layers(net: nn.Sequential) -> list[Layer]:
    """The ``Linear`` layers of ``net`` with the activation that follows each."""
    out: list[Layer] = []
    for module in net:
        if isinstance(module, nn.Linear):
            out.append((module.weight.detach().numpy().T.copy(), module.bias.detach().numpy().copy(), None))
        elif isinstance(module, (nn.Tanh, nn.LeakyReLU)):
            weight, bias, _ = out[-1]
            out[-1] = (weight, bias, "tanh" if isinstance(module, nn.Tanh) else float(module.negative_slope))
        else:
            raise TypeError(f"No numpy version of {module}.")
    return out


def _activate(x: np.ndarray, activation: str | float | None) -> np.ndarray:
    if activation == "tanh":
        return np.tanh(x)
    if activation is None:
        return x
    return np.maximum(x, activation * x)


def _forward(layers: list[Layer], x: np.ndarray) -> np.ndarray:
    for weight, bias, activation in layers:
        x = _activate(x @ weight + bias, activation)
    return x


class NumpyReward:
    """
    The logits and ``r_red`` of a discriminator and a support estimator, in float32 numpy.

    :param disc: the discriminator, or ``None``
    :param red: the support estimator, or ``None``
    """

    def __init__(self, disc: Discriminator | None, red: SupportEstimator | None) -> None:
        self.disc = None
        if disc is not None:
            std = np.sqrt(disc.obs_norm.var.numpy() + disc.obs_norm.epsilon)
            self.disc = (
                disc.obs_dim,
                disc.obs_norm.mean.numpy().astype(np.float32),
                std.astype(np.float32),
                np.float32(disc.obs_norm.clip),
                _layers(disc.net),
            )
        self.red = None
        if red is not None:
            target, predictor = _layers(red.target), _layers(red.predictor)
            # Both networks read the same input: one matmul serves both first layers.
            (wt, bt, at), (wp, bp, ap) = target[0], predictor[0]
            first = (np.concatenate([wt, wp], axis=1), np.concatenate([bt, bp]), wt.shape[1], at, ap)
            self.red = (
                red.input_mean.numpy().copy(),
                red.input_std.numpy().copy(),
                np.float32(red.sigma),
                first,
                target[1:],
                predictor[1:],
            )

    def logits(self, x: np.ndarray) -> np.ndarray:
        """:param x: preprocessed pairs ``(N, obs_dim + act_dim)``; :return: logits ``(N,)``"""
        if self.disc is None:
            raise ValueError("This reward has no discriminator.")
        obs_dim, mean, std, clip, layers = self.disc
        with np.errstate(over="ignore"):  # values near float32's limit: inf, then clipped
            obs = np.clip((x[:, :obs_dim] - mean) / std, -clip, clip)
        return _forward(layers, np.concatenate([obs, x[:, obs_dim:]], axis=1))[:, 0]

    def r_red(self, x: np.ndarray) -> np.ndarray:
        """:param x: preprocessed pairs ``(N, obs_dim + act_dim)``; :return: ``r_red`` ``(N,)``"""
        if self.red is None:
            raise ValueError("This reward has no support estimator.")
        mean, std, sigma, (weight, bias, split, act_target, act_predictor), target, predictor = self.red
        with np.errstate(over="ignore"):
            hidden = np.clip((x - mean) / std, -100.0, 100.0) @ weight + bias
        f = _forward(target, _activate(hidden[:, :split], act_target))
        f_hat = _forward(predictor, _activate(hidden[:, split:], act_predictor))
        return np.exp(-sigma * np.square(f_hat - f).mean(axis=1))
