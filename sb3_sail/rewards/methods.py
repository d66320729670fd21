"""
The reward methods, one entry each: what a method is made of and how its reward is computed.

Let ``l(s, a)`` be the discriminator's logit, expert is high, so the paper's ``D = sigmoid(-l)``
(the probability of the *agent*). A method's reward is its adversarial term, times ``r_red``
when it uses the support estimate, minus ``D`` when it is signed:

=========== ========================= =====================================
method      reward                    computed as
=========== ========================= =====================================
``gail``    ``-log D``                ``softplus(l)``
``gail-b``  ``1 - D``                 ``sigmoid(l)``
``red``     ``r_red``                 ``exp(-sigma * err(s, a))``
``sail``    ``r_red * (-log D)``      ``r_red * softplus(l)``
``sail-b``  ``r_red * (1 - D)``       ``r_red * sigmoid(l)``
``gail-s``  ``(1 - D) - D``           ``sigmoid(l) - sigmoid(-l)``
``sail-s``  ``r_red * (1 - D) - D``   ``r_red * sigmoid(l) - sigmoid(-l)``
=========== ========================= =====================================

The first five are the paper's (:data:`PAPER_METHODS`). ``gail-s`` and ``sail-s`` are not: they
are signed, their reward minus ``D``, so a pair the discriminator attributes to the agent costs.
Every reward of the paper is positive on every step, which pays an agent for making its
episodes long; where the task's success ends the episode (LunarLander: the lander comes to
rest), that pays for hovering instead of landing. ``sail-s`` weights only what expert-likeness
pays by the support estimate, not what agent-likeness costs: ``r_red * (1 - 2D)`` would make a
pair off the expert's support cost nothing, a refuge from the cost of looking like the agent.
They are options, not defaults (the guide's "Survival bias" has what they did).

Adding a method is one entry of :data:`REWARD_METHODS`; the torch and numpy rewards, the
wrappers, the runner, the CLI's choices and the reports' labels follow from it.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:  # torch is imported where a reward is computed: the names alone (the CLI's choices) need none
    import torch as th

__all__ = ["ADVERSARIAL_TERMS", "METHODS", "PAPER_METHODS", "REWARD_METHODS", "AdversarialTerm", "RewardMethod", "get_method"]


@dataclass(frozen=True)
class AdversarialTerm:
    """
    A reward from the discriminator's logit ``l`` (expert is high), in a stable form.

    :param formula: in the paper's ``D`` (agent's probability), e.g. ``"-log D"``
    :param torch: the term on a tensor of logits
    :param numpy: the same on an array, without overflow for any finite logit
    """

    formula: str
    torch: Callable[[th.Tensor], th.Tensor]
    numpy: Callable[[np.ndarray], np.ndarray]


def _softplus(logits: th.Tensor) -> th.Tensor:
    import torch.nn.functional as F

    return F.softplus(logits)


def _sigmoid(logits: th.Tensor) -> th.Tensor:
    return logits.sigmoid()


ADVERSARIAL_TERMS: dict[str, AdversarialTerm] = {
    # -log D = -log sigmoid(-l) = softplus(l)
    "-log D": AdversarialTerm("-log D", _softplus, lambda logits: np.logaddexp(0.0, logits)),
    # 1 - D = sigmoid(l); tanh's form has no exp to overflow
    "1 - D": AdversarialTerm("1 - D", _sigmoid, lambda logits: 0.5 * (1.0 + np.tanh(0.5 * logits))),
}


@dataclass(frozen=True)
class RewardMethod:
    """
    One reward method.

    :param name: the name users pass as ``method=``
    :param label: the name in tables and figures, as the paper writes it
    :param uses_support: the reward is multiplied by the support estimate ``r_red`` (RED)
    :param adversarial: the key of its term in :data:`ADVERSARIAL_TERMS`, ``None`` without a
        discriminator
    :param signed: the reward minus ``D``, the discriminator's probability of the agent, after the
        support weighting (``gail-s``, ``sail-s``); needs ``adversarial="1 - D"``
    :param paper: one of the paper's methods (a benchmark without ``methods`` runs these)
    """

    name: str
    label: str
    uses_support: bool
    adversarial: str | None
    signed: bool = False
    paper: bool = True

    def __post_init__(self) -> None:
        if self.adversarial is not None and self.adversarial not in ADVERSARIAL_TERMS:
            raise ValueError(
                f"{self.name}: unknown adversarial term {self.adversarial!r}; expected one of {', '.join(ADVERSARIAL_TERMS)}."
            )
        if not self.uses_support and self.adversarial is None:
            raise ValueError(f"{self.name}: a reward needs the support estimate, a discriminator, or both.")
        if self.signed and self.adversarial != "1 - D":
            raise ValueError(f"{self.name}: signed=True subtracts D from the term 1 - D; got {self.adversarial!r}.")

    @property
    def uses_discriminator(self) -> bool:
        return self.adversarial is not None

    @property
    def formula(self) -> str:
        """:return: the reward in the paper's notation, e.g. ``"r_red * (1 - D)"``"""
        if self.adversarial is None:
            return "r_red"
        if self.signed:
            return "r_red * (1 - D) - D" if self.uses_support else "(1 - D) - D"
        return f"r_red * ({self.adversarial})" if self.uses_support else self.adversarial

    def torch(self, logits: th.Tensor | None, r_red: th.Tensor | None) -> th.Tensor:
        """
        :param logits: the discriminator's logits (expert is high), shape ``(N,)``; ``None`` without a discriminator
        :param r_red: the support estimate, shape ``(N,)``; ``None`` without one
        :return: the reward, shape ``(N,)``
        """
        return self._combine(logits, r_red, "torch")

    def numpy(self, logits: np.ndarray | None, r_red: np.ndarray | None) -> np.ndarray:
        """:meth:`torch` in numpy, with the same stable forms."""
        return self._combine(logits, r_red, "numpy")

    def _combine(self, logits: Any, r_red: Any, backend: str) -> Any:  # tensors or arrays alike
        if self.adversarial is not None and logits is None:
            raise ValueError(f"{self.name} needs the discriminator's logits.")
        if self.uses_support and r_red is None:
            raise ValueError(f"{self.name} needs r_red, the support estimate.")
        if self.adversarial is None:
            return r_red
        term: Callable[[Any], Any] = getattr(ADVERSARIAL_TERMS[self.adversarial], backend)
        adversarial = term(logits)
        reward = r_red * adversarial if self.uses_support else adversarial
        # D(l) = (1 - D)(-l): the same stable form
        return reward - term(-logits) if self.signed else reward


#: every reward method by its name (``method=``): the paper's five, then the signed two
REWARD_METHODS: dict[str, RewardMethod] = {
    method.name: method
    for method in (
        RewardMethod("red", "RED", uses_support=True, adversarial=None),
        RewardMethod("gail", "GAIL", uses_support=False, adversarial="-log D"),
        RewardMethod("gail-b", "GAIL-b", uses_support=False, adversarial="1 - D"),
        RewardMethod("sail", "SAIL", uses_support=True, adversarial="-log D"),
        RewardMethod("sail-b", "SAIL-b", uses_support=True, adversarial="1 - D"),
        RewardMethod("gail-s", "GAIL-s", uses_support=False, adversarial="1 - D", signed=True, paper=False),
        RewardMethod("sail-s", "SAIL-s", uses_support=True, adversarial="1 - D", signed=True, paper=False),
    )
}
#: the names of the reward methods, the paper's first in its order
METHODS: tuple[str, ...] = tuple(REWARD_METHODS)
#: the paper's reward methods, in its order
PAPER_METHODS: tuple[str, ...] = tuple(name for name, method in REWARD_METHODS.items() if method.paper)


def get_method(name: str) -> RewardMethod:
    """:return: the registered method ``name``; a ``ValueError`` that lists the known ones otherwise"""
    try:
        return REWARD_METHODS[name]
    except (KeyError, TypeError):
        raise ValueError(f"Unknown method {name!r}; expected one of {', '.join(METHODS)} (bc has no reward).") from None
