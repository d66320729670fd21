"""
Behavioural cloning beside the adversarial updates: a pull back towards the demonstrations
after each policy update, so that a policy cloned before training (:func:`~sb3_sail.pretrain_policy`)
is not driven off the expert's path while the discriminator's reward is still uninformed.
Not in the paper; the reward is untouched.
"""

from __future__ import annotations

from stable_baselines3.common.callbacks import BaseCallback

from sb3_sail.demos import Demonstrations
from sb3_sail.pretrain import PolicyCloner

__all__ = ["BCRegularizer"]


class BCRegularizer(BaseCallback):
    """
    Callback for SB3's on-policy algorithms (TRPO, PPO, A2C): before each rollout but the first,
    ``gradient_steps`` Adam steps of behavioural cloning on the policy's action network (mean
    squared error for ``Box`` actions, cross-entropy for ``Discrete``), as :func:`~sb3_sail.pretrain_policy`
    does. The steps come after the algorithm's update and before the next rollout is collected,
    so every rollout comes from the policy that the next update starts from. The learning rate
    decays linearly to 0 at ``decay_steps`` environment steps (``None``: constant), which
    leaves the later updates to the learned reward alone.

    Logs ``sail/bc_loss`` (the cloning loss over all demonstrations, before the steps) and
    ``sail/bc_learning_rate``.

    :param demos: the demonstrations, raw observations as the environment returns them
    :param gradient_steps: Adam steps after each policy update
    :param batch_size: pairs per step
    :param learning_rate: Adam's learning rate at the start
    :param decay_steps: environment steps over which the learning rate falls to 0; ``None`` keeps it
    :param seed: seed of the minibatches
    :param verbose: SB3's verbosity
    """

    def __init__(
        self,
        demos: Demonstrations,
        gradient_steps: int = 10,
        batch_size: int = 64,
        learning_rate: float = 1e-3,
        decay_steps: int | None = None,
        seed: int | None = 0,
        verbose: int = 0,
    ) -> None:
        super().__init__(verbose)
        if gradient_steps < 1:
            raise ValueError(f"Need gradient_steps >= 1, got {gradient_steps}.")
        if decay_steps is not None and decay_steps < 1:
            raise ValueError(f"Need decay_steps >= 1 or None, got {decay_steps}.")
        self.demos, self.gradient_steps, self.batch_size = demos, gradient_steps, batch_size
        self.learning_rate, self.decay_steps, self.seed = learning_rate, decay_steps, seed
        self.cloner: PolicyCloner | None = None
        self._rollouts = 0

    def _init_callback(self) -> None:
        self.cloner = PolicyCloner(self.model, self.demos, self.batch_size, self.learning_rate, self.seed, "BCRegularizer")

    def current_learning_rate(self) -> float:
        """:return: the learning rate of the next cloning steps, after ``num_timesteps`` steps"""
        if self.decay_steps is None:
            return self.learning_rate
        return self.learning_rate * max(0.0, 1.0 - self.num_timesteps / self.decay_steps)

    def _on_rollout_start(self) -> None:
        self._rollouts += 1
        learning_rate = self.current_learning_rate()
        if self._rollouts == 1 or learning_rate == 0.0 or self.cloner is None:
            return  # the first rollout comes before any policy update
        self.logger.record("sail/bc_loss", self.cloner.loss())
        self.logger.record("sail/bc_learning_rate", learning_rate)
        self.cloner.fit(self.gradient_steps, learning_rate)

    def _on_step(self) -> bool:
        return True
