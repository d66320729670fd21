"""The GAIL discriminator: a classifier of expert against agent (observation, action) pairs."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
import torch as th
import torch.nn.functional as F
from torch import nn

from sb3_sail.rewards.networks import Moments, RunningNorm, mlp, moments, pooled

__all__ = ["Discriminator"]


class Discriminator(nn.Module):
    """
    The discriminator of GAIL (Ho & Ermon, 2016, https://arxiv.org/abs/1606.03476) as in OpenAI
    baselines: an MLP on running-normalised observations and (clipped or one-hot) actions,
    trained with binary cross-entropy and a small entropy bonus.

    Sign convention: :meth:`forward` returns a logit ``l`` with ``P(expert | s, a) = sigmoid(l)``
    (expert is high, expert label 1). The paper's ``D`` is the agent's probability,
    ``D = sigmoid(-l)``.

    :param obs_dim: size of a flattened observation
    :param act_dim: size of a preprocessed action
    :param net_arch: hidden sizes (paper: 2 x 100, tanh)
    :param learning_rate: Adam learning rate, the paper's ``l_D``
    :param ent_coef: weight of the entropy bonus (baselines: 1e-3)
    :param grad_penalty: weight of a gradient penalty, ``(|grad_x l(x)| - 1)^2`` at points ``x``
        drawn between an agent and an expert input (Gulrajani et al., 2017), as
        Discriminator-Actor-Critic regularises its discriminator (10); 0: none, as the paper and
        baselines. Off-policy, where the discriminator steps as often as the critic, it keeps the
        discriminator from separating the two sides perfectly within a few thousand steps
    """

    def __init__(
        self,
        obs_dim: int,
        act_dim: int,
        net_arch: Sequence[int] = (100, 100),
        learning_rate: float = 3e-4,
        ent_coef: float = 1e-3,
        grad_penalty: float = 0.0,
    ) -> None:
        super().__init__()
        if not grad_penalty >= 0:
            raise ValueError(f"grad_penalty must be >= 0, got {grad_penalty!r}.")
        self.config: dict[str, Any] = dict(
            obs_dim=obs_dim, act_dim=act_dim, net_arch=list(net_arch), learning_rate=learning_rate, ent_coef=ent_coef
        )
        if grad_penalty:  # only when set: configs saved before it existed stay as they were
            self.config["grad_penalty"] = grad_penalty
        self.obs_dim = obs_dim
        self.obs_norm = RunningNorm(obs_dim)
        self.net = mlp(obs_dim + act_dim, net_arch, 1, nn.Tanh)
        self.optimizer = th.optim.Adam(self.net.parameters(), lr=learning_rate)
        self._expert_moments: tuple[th.Tensor, Moments] | None = None

    def forward(self, x: th.Tensor) -> th.Tensor:
        """
        :param x: concatenated preprocessed ``(obs, action)``, shape ``(N, obs_dim + act_dim)``
        :return: logits, expert is high, shape ``(N,)``
        """
        obs, acts = x[:, : self.obs_dim], x[:, self.obs_dim :]
        return self.net(th.cat([self.obs_norm(obs), acts], dim=1)).squeeze(1)

    def loss(self, agent: th.Tensor, expert: th.Tensor) -> tuple[th.Tensor, dict[str, float]]:
        """:return: the loss on one minibatch of agent and expert inputs, and its statistics"""
        agent_logits, expert_logits = self(agent), self(expert)
        bce = F.binary_cross_entropy_with_logits(
            agent_logits, th.zeros_like(agent_logits)
        ) + F.binary_cross_entropy_with_logits(expert_logits, th.ones_like(expert_logits))
        logits = th.cat([agent_logits, expert_logits])
        # Entropy of Bernoulli(sigmoid(l)), written to stay finite for large |l|.
        entropy = ((1.0 - th.sigmoid(logits)) * logits + F.softplus(-logits)).mean()
        loss = bce - self.config["ent_coef"] * entropy
        stats: dict[str, float] = {}
        weight = self.config.get("grad_penalty", 0.0)
        if weight:
            n = min(len(agent), len(expert))
            alpha = th.rand(n, 1)
            mixed = (alpha * agent[:n] + (1 - alpha) * expert[:n]).requires_grad_(True)
            (grad,) = th.autograd.grad(self(mixed).sum(), mixed, create_graph=True)
            penalty = (grad.norm(dim=1) - 1.0).pow(2).mean()
            loss = loss + weight * penalty
            stats["disc_grad_penalty"] = float(penalty.detach())
        stats |= {
            "disc_loss": float(bce.detach()),
            "disc_entropy": float(entropy.detach()),
            "disc_acc_agent": float((agent_logits < 0).float().mean()),
            "disc_acc_expert": float((expert_logits > 0).float().mean()),
        }
        return loss, stats

    def train_on(
        self,
        agent: th.Tensor,
        expert: th.Tensor,
        rng: np.random.Generator,
        batch_size: int | None = None,
        epochs: int = 1,
    ) -> dict[str, float]:
        """
        Train on agent inputs against as many expert inputs, sampled with replacement.

        The observation normaliser is first updated with both batches (as baselines does).

        :param agent: agent inputs, shape ``(N, obs_dim + act_dim)``
        :param expert: all expert inputs, shape ``(M, obs_dim + act_dim)``
        :param rng: source of the minibatch order and the expert sample
        :param batch_size: agent pairs per gradient step; ``None``: all of them in one step
        :param epochs: passes over the agent inputs
        :return: statistics averaged over the gradient steps
        """
        batch_size = len(agent) if batch_size is None else batch_size
        # the expert's moments are the same at every update: an off-policy run updates at every step
        if self._expert_moments is None or self._expert_moments[0] is not expert:
            self._expert_moments = (expert, moments(expert[:, : self.obs_dim]))
        self.obs_norm.update_moments(*pooled(moments(agent[:, : self.obs_dim]), self._expert_moments[1]))
        totals: dict[str, float] = {}
        steps = 0
        for _ in range(epochs):
            order = rng.permutation(len(agent))
            for start in range(0, len(agent), batch_size):
                mb = th.as_tensor(order[start : start + batch_size])
                expert_mb = th.as_tensor(rng.integers(0, len(expert), size=len(mb)))
                loss, stats = self.loss(agent[mb], expert[expert_mb])
                self.optimizer.zero_grad()
                loss.backward()
                self.optimizer.step()
                for key, value in stats.items():
                    totals[key] = totals.get(key, 0.0) + value
                steps += 1
        return {key: value / steps for key, value in totals.items()}
