"""
A numpy copy of the reward networks, for rewarding one environment step at a time.

A step rewards a handful of pairs; there, the per-call overhead of each operation costs more
than its arithmetic, torch's (a few microseconds a layer) more than numpy's, so this copy
keeps the operations few and calls ufuncs directly: inputs are clipped to their bounds before
they are centred (nothing can overflow), the division by the standard deviation is folded
into the first layer's weights, the support estimator's two first layers are one matmul, and
its two output layers one matmul that gives their difference. The copy is taken after every
change of the weights and checked against torch in the tests.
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
            out.append((module.weight.detach().numpy().T.astype(np.float64), module.bias.detach().numpy().copy(), None))
        elif isinstance(module, (nn.Tanh, nn.LeakyReLU)):
            weight, bias, _ = out[-1]
            out[-1] = (weight, bias, "tanh" if isinstance(module, nn.Tanh) else float(module.negative_slope))
        else:
            raise TypeError(f"No numpy version of {module}.")
    return out


def _f32(layers: list[Layer]) -> list[Layer]:
    return [(w.astype(np.float32), b.astype(np.float32), a) for w, b, a in layers]


def _activate(x: np.ndarray, activation: str | float | None) -> None:
    """Apply ``activation`` to ``x`` in place."""
    if activation == "tanh":
        np.tanh(x, out=x)
    elif activation is not None:
        np.maximum(x, x * activation, out=x)


def _forward(layers: list[Layer], x: np.ndarray) -> np.ndarray:
    for weight, bias, activation in layers:
        x = x @ weight
        x += bias
        _activate(x, activation)
    return x


def _input_bounds(mean: np.ndarray, std: np.ndarray, clip: float) -> tuple[np.ndarray, np.ndarray]:
    """:return: the raw inputs whose standardised value is ``-clip`` and ``clip``, in float32"""
    with np.errstate(over="ignore"):
        return (mean - clip * std).astype(np.float32), (mean + clip * std).astype(np.float32)


class NumpyReward:
    """
    The logits and ``r_red`` of a discriminator and a support estimator, in float32 numpy.

    :param disc: the discriminator, or ``None``
    :param red: the support estimator, or ``None``
    """

    def __init__(self, disc: Discriminator | None, red: SupportEstimator | None) -> None:
        self.disc = None
        if disc is not None:
            n_obs = disc.obs_dim
            mean = disc.obs_norm.mean.numpy()
            std = np.sqrt(disc.obs_norm.var.numpy() + disc.obs_norm.epsilon).astype(np.float32).astype(np.float64)
            layers = _layers(disc.net)
            weight, bias, activation = layers[0]
            n_in = weight.shape[0]
            # Actions are not standardised: unbounded, centred at 0, scaled by 1.
            lo, hi = np.full(n_in, -np.inf, np.float32), np.full(n_in, np.inf, np.float32)
            lo[:n_obs], hi[:n_obs] = _input_bounds(mean, std, disc.obs_norm.clip)
            shift = np.zeros(n_in, np.float32)
            shift[:n_obs] = mean
            scale = np.ones(n_in)
            scale[:n_obs] = std
            layers[0] = (weight / scale[:, None], bias, activation)
            self.disc = (lo, hi, shift, _f32(layers))
        self.red = None
        if red is not None:
            mean, std = red.input_mean.numpy().astype(np.float64), red.input_std.numpy().astype(np.float64)
            lo, hi = _input_bounds(mean, std, 100.0)
            target, predictor = _layers(red.target), _layers(red.predictor)
            (wt, bt, at), (wp, bp, ap) = target[0], predictor[0]
            # Both networks read the same input: one matmul serves both first layers.
            first = (np.concatenate([wt, wp], axis=1) / std[:, None], np.concatenate([bt, bp]), None)
            split = wt.shape[1]
            target, predictor = target[1:], predictor[1:]
            out = None
            if target and predictor:
                # The output layers, side by side with the target's negated, give predictor - target.
                (wt, bt, _), (wp, bp, _) = target.pop(), predictor.pop()
                out = (np.concatenate([wp, -wt], axis=0).astype(np.float32), (bp - bt).astype(np.float32))
            self.red = (
                lo,
                hi,
                mean.astype(np.float32),
                _f32([first])[0],
                split,
                (at, ap),
                _f32(target),
                _f32(predictor),
                out,
                np.float32(-float(red.sigma) / red.config["output_dim"]),
            )

    def logits(self, x: np.ndarray) -> np.ndarray:
        """:param x: preprocessed pairs ``(N, obs_dim + act_dim)``; :return: logits ``(N,)``"""
        if self.disc is None:
            raise ValueError("This reward has no discriminator.")
        lo, hi, shift, layers = self.disc
        z = np.minimum(np.maximum(x, lo), hi)
        z -= shift
        return _forward(layers, z)[:, 0]

    def r_red(self, x: np.ndarray) -> np.ndarray:
        """:param x: preprocessed pairs ``(N, obs_dim + act_dim)``; :return: ``r_red`` ``(N,)``"""
        if self.red is None:
            raise ValueError("This reward has no support estimator.")
        lo, hi, mean, first, split, (at, ap), target, predictor, out, scale = self.red
        z = np.minimum(np.maximum(x, lo), hi)
        z -= mean
        hidden = _forward([first], z)
        if at == ap:
            _activate(hidden, at)
        else:
            _activate(hidden[:, :split], at)
            _activate(hidden[:, split:], ap)
        f = _forward(target, hidden[:, :split])
        f_hat = _forward(predictor, hidden[:, split:])
        if out is None:
            diff = f_hat - f
        else:
            diff = np.concatenate([f_hat, f], axis=1) @ out[0]
            diff += out[1]
        np.square(diff, out=diff)
        error = np.add.reduce(diff, axis=1)
        error *= scale
        return np.exp(error, out=error)
