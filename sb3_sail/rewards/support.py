"""
Random Expert Distillation (RED): support estimation of the expert policy.

Wang et al., "Random Expert Distillation: Imitation Learning via Expert Policy Support
Estimation", ICML 2019 (https://arxiv.org/abs/1905.06750); authors' code
https://github.com/RuohanW/RED.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np
import torch as th
from torch import nn

from sb3_sail.rewards.networks import mlp

__all__ = ["SupportEstimator"]


class SupportEstimator(nn.Module):
    """
    ``r_red(s, a) = exp(-sigma * err(s, a))`` where ``err`` is the mean over output units of
    ``(f_hat(s, a) - f(s, a))^2``, ``f`` a frozen random target network and ``f_hat`` a predictor
    fitted to it on expert pairs only. Inputs are the concatenated preprocessed ``(s, a)``,
    standardised with the expert pairs' mean and standard deviation.

    ``sigma="auto"`` calibrates sigma from expert pairs the predictor has *not* seen: the
    trajectories are split into ``calibration_folds`` folds; for each, a predictor is fitted on
    the other folds and scores the held-out one. Sigma is set so that the
    ``calibration_quantile`` quantile of all the held-out errors gets reward
    ``calibration_reward``. With the defaults, 75% of the unseen expert pairs score at least 0.8
    and the pairs the final predictor is trained on (all of them) score higher still: the
    paper's rule "expert pairs mostly get reward close to 1", without a hand-picked sigma per
    task. Unseen pairs stand for the agent's pairs that are on the expert's support but not in
    the demonstrations; calibrating on the fitted pairs instead would make sigma explode when
    the predictor memorises a few hundred subsampled pairs.

    A sharp support leaves nothing to learn from: on some subsamples of the same demonstrations
    the held-out trajectories look so alike that sigma comes out 5-10x the usual value and any
    action but the expert's own earns nothing. So ``noisy_action_reward`` bounds the
    calibrated sigma from above: the expert's pairs with their continuous action moved by
    Gaussian noise of the expert actions' own standard deviation (per action feature, not
    clipped) must score a median reward of at least this. Most subsamples never reach the bound.
    The guide's "Sigma" says how these defaults were chosen.

    :param input_dim: size of the concatenated preprocessed (observation, action)
    :param target_arch: hidden sizes of the random target network (authors: 4 x 128)
    :param predictor_arch: hidden sizes of the predictor (authors: 1 x 128)
    :param output_dim: size of the random embedding (authors: 128)
    :param sigma: a positive float, or ``"auto"``
    :param calibration_quantile: see above
    :param calibration_reward: see above
    :param calibration_folds: see above; folds of whole trajectories with 3 or more of them,
        else of pairs; 1: one random 20% held out
    :param noisy_action_reward: see above; ``None``: no bound. Applies
        with ``sigma="auto"`` when :meth:`fit` is told which inputs are a continuous action
    :param epochs: passes over the expert pairs when fitting (authors: 200)
    :param batch_size: minibatch size when fitting (authors: 32)
    :param learning_rate: Adam learning rate (authors: 1e-3)
    """

    input_mean: th.Tensor
    input_std: th.Tensor
    sigma: th.Tensor

    def __init__(
        self,
        input_dim: int,
        target_arch: Sequence[int] = (128, 128, 128, 128),
        predictor_arch: Sequence[int] = (128,),
        output_dim: int = 128,
        sigma: float | str = "auto",
        calibration_quantile: float = 0.75,
        calibration_reward: float = 0.8,
        calibration_folds: int = 4,
        noisy_action_reward: float | None = 0.5,
        epochs: int = 200,
        batch_size: int = 32,
        learning_rate: float = 1e-3,
    ) -> None:
        super().__init__()
        if not (sigma == "auto" or (isinstance(sigma, (int, float)) and sigma > 0)):
            raise ValueError(f"sigma must be a positive number or 'auto', got {sigma!r}.")
        for name, value in (("epochs", epochs), ("batch_size", batch_size), ("output_dim", output_dim)):
            if not isinstance(value, int) or isinstance(value, bool) or value < 1:
                raise ValueError(f"{name} must be a positive integer, got {value!r}.")
        if not learning_rate > 0:
            raise ValueError(f"learning_rate must be > 0, got {learning_rate!r}.")
        if not isinstance(calibration_folds, int) or calibration_folds < 1:
            raise ValueError(f"calibration_folds must be a positive integer, got {calibration_folds!r}.")
        if not 0 < calibration_quantile <= 1 or not 0 < calibration_reward < 1:
            raise ValueError(
                f"Need 0 < calibration_quantile <= 1 and 0 < calibration_reward < 1, got "
                f"{calibration_quantile} and {calibration_reward}."
            )
        if noisy_action_reward is not None and not 0 < noisy_action_reward < 1:
            raise ValueError(f"noisy_action_reward must be in (0, 1) or None, got {noisy_action_reward!r}.")
        self.config: dict[str, Any] = dict(
            input_dim=input_dim,
            target_arch=list(target_arch),
            predictor_arch=list(predictor_arch),
            output_dim=output_dim,
            sigma=sigma,
            calibration_quantile=calibration_quantile,
            calibration_reward=calibration_reward,
            calibration_folds=calibration_folds,
            noisy_action_reward=noisy_action_reward,
            epochs=epochs,
            batch_size=batch_size,
            learning_rate=learning_rate,
        )
        self.target = mlp(input_dim, target_arch, output_dim, nn.LeakyReLU)
        self.predictor = mlp(input_dim, predictor_arch, output_dim, nn.LeakyReLU)
        self.target.requires_grad_(False)
        self.register_buffer("input_mean", th.zeros(input_dim))
        self.register_buffer("input_std", th.ones(input_dim))
        self.register_buffer("sigma", th.tensor(float(sigma) if sigma != "auto" else 1.0))
        #: the held-out calibration's sigma and the noisy-action bound, after :meth:`fit` (not saved)
        self.calibration: dict[str, float] = {}

    def _standardise(self, x: th.Tensor) -> th.Tensor:
        # Clipping keeps err finite for any finite input; clipped points are far off-support anyway.
        return ((x - self.input_mean) / self.input_std).clamp(-100.0, 100.0)

    def error(self, x: th.Tensor) -> th.Tensor:
        """:return: ``err(s, a)`` for preprocessed inputs ``x`` of shape ``(N, input_dim)``, shape ``(N,)``"""
        z = self._standardise(x)
        return (self.predictor(z) - self.target(z)).pow(2).mean(dim=1)

    def forward(self, x: th.Tensor) -> th.Tensor:
        """:return: ``r_red`` in ``[0, 1]``, shape ``(N,)``"""
        return th.exp(-self.sigma * self.error(x))

    def _fit_predictor(self, x: th.Tensor, rng: np.random.Generator) -> None:
        cfg = self.config
        optimizer = th.optim.Adam(self.predictor.parameters(), lr=cfg["learning_rate"])
        z = self._standardise(x)
        with th.no_grad():
            target = self.target(z)
        for _ in range(cfg["epochs"]):
            order = th.as_tensor(rng.permutation(len(z)))
            for start in range(0, len(z), cfg["batch_size"]):
                mb = order[start : start + cfg["batch_size"]]
                loss = (self.predictor(z[mb]) - target[mb]).pow(2).mean()
                optimizer.zero_grad()
                loss.backward()
                optimizer.step()

    def _reset_predictor(self) -> None:
        for module in self.predictor.modules():
            if isinstance(module, nn.Linear):
                module.reset_parameters()

    def fit(
        self,
        expert_inputs: th.Tensor,
        seed: int | None = None,
        lengths: Sequence[int] | np.ndarray | None = None,
        calibrate_on: np.ndarray | None = None,
        action_inputs: int = 0,
    ) -> SupportEstimator:
        """
        Fit the predictor on expert pairs (and calibrate sigma if ``"auto"``), then freeze it.

        :param expert_inputs: preprocessed expert pairs, shape ``(N, input_dim)``
        :param seed: seed of the minibatch order and the calibration split
        :param lengths: pairs per trajectory; with 3 or more trajectories, calibration holds out
            whole trajectories (pairs of one trajectory are correlated, so a random split of
            pairs would flatter the predictor)
        :param calibrate_on: mask of the pairs calibration may score (e.g. not absorbing ones)
        :param action_inputs: how many of the last input features are a continuous action (0: none,
            e.g. one-hot or no action), for the ``noisy_action_reward`` bound
        """
        rng = np.random.default_rng(seed)
        x = expert_inputs.float()
        self.input_mean.copy_(x.mean(0))
        # The floor keeps constant features (a one-hot action the expert never takes) finite;
        # leaving such a value then gives a large error, i.e. off-support, as it should.
        self.input_std.copy_(x.std(0, unbiased=False).clamp_min(1e-3) if len(x) > 1 else th.ones_like(x[0]))
        self.predictor.requires_grad_(True)
        auto = self.config["sigma"] == "auto"
        if auto:
            self.calibration = {"held_out_sigma": self._calibrate(x, rng, lengths, calibrate_on)}
            self.sigma.fill_(self.calibration["held_out_sigma"])
            self._reset_predictor()
        self._fit_predictor(x, rng)
        self.predictor.requires_grad_(False)
        if auto and action_inputs > 0 and self.config["noisy_action_reward"] is not None:
            bound = self._noisy_action_bound(x if calibrate_on is None else x[th.as_tensor(calibrate_on)], action_inputs, seed)
            self.calibration["noisy_action_bound"] = bound
            self.sigma.fill_(min(float(self.sigma), bound))
        return self

    @th.no_grad()
    def _noisy_action_bound(self, x: th.Tensor, action_inputs: int, seed: int | None, copies: int = 10) -> float:
        """:return: the sigma at which the median of ``x`` with noisy actions scores ``noisy_action_reward``"""
        if not 0 < action_inputs <= x.shape[1]:
            raise ValueError(f"action_inputs must be in [1, {x.shape[1]}], got {action_inputs}.")
        # Its own generator: the predictor's fit draws the same numbers with or without the bound.
        generator = th.Generator()
        generator.manual_seed(seed) if seed is not None else generator.seed()
        noisy = x.repeat(copies, 1)
        noise = th.randn(len(noisy), action_inputs, generator=generator)
        noisy[:, -action_inputs:] += noise * self.input_std[-action_inputs:]
        median = float(self.error(noisy).median())
        return -math.log(self.config["noisy_action_reward"]) / max(median, 1e-12)

    def _calibrate(
        self, x: th.Tensor, rng: np.random.Generator, lengths: Sequence[int] | np.ndarray | None, eligible: np.ndarray | None
    ) -> float:
        if len(x) < 5:
            raise ValueError(f"sigma='auto' needs at least 5 expert pairs to hold some out, got {len(x)}; pass a sigma.")
        errors = np.concatenate(
            [self._held_out_errors(x, rng, mask, eligible) for mask in self._calibration_masks(len(x), rng, lengths)]
        )
        scale = float(np.quantile(errors, self.config["calibration_quantile"]))
        return -math.log(self.config["calibration_reward"]) / max(scale, 1e-12)

    def _calibration_masks(
        self, n: int, rng: np.random.Generator, lengths: Sequence[int] | np.ndarray | None
    ) -> list[np.ndarray]:
        """:return: the held-out masks: one random 20% split, or ``calibration_folds`` folds that each hold out once"""
        folds = self.config["calibration_folds"]
        # Pairs of one trajectory are correlated: with 3 or more trajectories, hold out whole ones.
        if lengths is not None and len(lengths) >= 3:
            units, group = len(lengths), np.repeat(np.arange(len(lengths)), lengths)
        else:
            units, group = n, np.arange(n)
        order = rng.permutation(units)
        if folds == 1:
            chunks = [order[: max(1, round(0.2 * units))]]
        else:
            chunks = [c for c in np.array_split(order, min(folds, units)) if len(c)]
        return [np.isin(group, chunk) for chunk in chunks]

    def _held_out_errors(
        self, x: th.Tensor, rng: np.random.Generator, mask: np.ndarray, eligible: np.ndarray | None
    ) -> np.ndarray:
        scored = mask if eligible is None or not (mask & eligible).any() else mask & eligible
        held_out, kept = x[th.as_tensor(scored)], x[th.as_tensor(~mask)]
        self._reset_predictor()
        self._fit_predictor(kept, rng)
        with th.no_grad():
            return self.error(held_out).double().numpy()
