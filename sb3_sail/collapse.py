"""
Telling the user when a learned reward has stopped teaching.

An adversarial run can fail without an error: the support estimate scores the agent's pairs
near 0 and the discriminator takes most of what is left, so the policy has no gradient worth
following; or the learned reward fades after a good start; or the environment's return, having
risen, falls and stays down; or training ends with a policy far below the demonstrations.
:class:`CollapseMonitor` watches these signals and says so once each; the callbacks
(:class:`~sb3_sail.SAILCallback`, :class:`~sb3_sail.SAILReplayCallback`) feed it and turn what
it says into a :class:`CollapseWarning` and a line in SB3's logger.
"""

from __future__ import annotations

import math
from collections import deque
from collections.abc import Iterable
from typing import Any

import numpy as np

__all__ = ["COLLAPSE_KINDS", "CollapseMonitor", "CollapseWarning"]

#: what :class:`CollapseMonitor` reports that is a collapse (``"unscored"``, a run it could not judge, is not)
COLLAPSE_KINDS = ("support", "reward", "return", "unlearned")


class CollapseWarning(UserWarning):
    """The learned reward, or the environment's return, has collapsed, or training ended without learning the task."""


class CollapseMonitor:
    """
    Four conditions:

    - **the agent is off the expert's support and not moving towards it** (methods with a
      support estimate): from ``support_after`` steps on, the median of the last ``window``
      checks' mean ``r_red`` on the agent's pairs is below ``support_threshold`` and has risen by
      less than ``support_rise`` over the last ``patience`` steps. ``r_red`` is calibrated on the
      expert's own unseen pairs (most of them score 0.8 or more), so the threshold means the
      same on every task. A policy cloned from the demonstrations starts with its initial noise
      and is off the support at first: the condition waits for ``support_after`` steps;
    - **the learned reward has faded**: the median of the last ``window`` checks' mean reward on
      the agent's pairs is below ``reward_fraction`` of the highest such median so far (medians
      from the third check on, so a reward that fades within the first window still has its
      peak), or, from ``support_after`` steps on, below ``reward_floor`` (a reward near 0 from the
      start; before then a cloned start's pairs may still be off the support). A signed reward
      (``gail-s``, ``sail-s``, in ``[-1, 1]``) is measured from its floor of -1, where the
      discriminator is sure every pair is the agent's: ``reward + 1``;
    - **the return has fallen after a peak**: the mean environment return of the last
      ``episodes`` episodes has lost more than ``1 - return_fraction`` of what it had gained, from
      the first such mean to the best one, and both the gain and the fall exceed ``return_noise``
      standard errors of the difference of two such means (from the episodes' own spread): a
      noisy return that never changed has peaks and troughs of its own.

    The last two must hold for ``patience`` environment steps in a row.

    - **training ended without learning the task** (where the policy is evaluated,
      :meth:`evaluation`): at each end of training (:meth:`finish`, which the callbacks call at
      the end of every ``learn``, so a run trained in chunks is judged after each chunk that had
      a new evaluation), the latest evaluation scores below ``learned_fraction`` of the
      demonstrations, as ``(R - random_return) / (expert_return - random_return)``. Evaluations,
      not training episodes, because the policy a user keeps is the deterministic one: training
      returns come from the noisy policy, and on some tasks from another environment (a goal
      that ends the episode, say). Where the score cannot be computed (either return unknown, or
      the demonstrations no better than a random policy) it says so instead, once.

    Each of the first three conditions is reported once.

    :param support_threshold: see above; 0 turns the support condition off
    :param support_rise: see above
    :param support_after: see above
    :param reward_fraction: see above; 0 turns the reward condition off
    :param reward_floor: see above; 0 turns the floor off
    :param return_fraction: see above; 0 turns the return condition off
    :param return_noise: see above
    :param patience: environment steps a condition must hold before it is reported
    :param window: checks (rollouts, on-policy) whose median is the reward's current level
    :param episodes: episodes whose mean is the return's current level
    :param learned_fraction: see above; 0 turns the end-of-training condition off
    :param expert_return: the demonstrations' return; ``None``: unknown (the callbacks take it
        from their demonstrations' returns, where they have them)
    :param random_return: the return of a random policy, the score's zero; ``None``: unknown
        (:class:`~sb3_sail.WatchEvaluations` measures it on the evaluation environment)
    :param method: the reward's method (``"sail-b"``, ``"gail"``, ...), so that the end-of-training
        advice names another; ``None``: unknown (the callbacks take it from their reward model)
    """

    def __init__(
        self,
        support_threshold: float = 0.2,
        support_rise: float = 0.05,
        support_after: int = 200_000,
        reward_fraction: float = 0.1,
        reward_floor: float = 1e-3,
        return_fraction: float = 0.5,
        return_noise: float = 3.0,
        patience: int = 100_000,
        window: int = 10,
        episodes: int = 20,
        learned_fraction: float = 0.5,
        expert_return: float | None = None,
        random_return: float | None = None,
        method: str | None = None,
    ) -> None:
        if not (0 <= reward_fraction < 1 and 0 <= return_fraction < 1):
            raise ValueError(
                f"reward_fraction and return_fraction must be in [0, 1), got {reward_fraction}, {return_fraction}."
            )
        if patience < 0 or window < 1 or episodes < 1:
            raise ValueError(f"Need patience >= 0, window >= 1, episodes >= 1; got {patience}, {window}, {episodes}.")
        if not 0 <= support_threshold < 1 or support_rise < 0 or support_after < 0:
            raise ValueError(
                "Need support_threshold in [0, 1), support_rise >= 0, support_after >= 0; "
                f"got {support_threshold}, {support_rise}, {support_after}."
            )
        if not (0 <= reward_floor < 1 and 0 <= return_noise < math.inf):
            raise ValueError(
                f"Need reward_floor in [0, 1) and a finite return_noise >= 0; got {reward_floor}, {return_noise}."
            )
        if not 0 <= learned_fraction < 1:
            raise ValueError(f"learned_fraction must be in [0, 1), got {learned_fraction}.")
        self.learned_fraction, self.expert_return, self.random_return = learned_fraction, expert_return, random_return
        self.method = method
        #: ``(steps, mean return)`` of the policy's evaluations, as :meth:`evaluation` got them
        self.evaluations: list[tuple[int, float]] = []
        self.support_threshold, self.support_rise, self.support_after = support_threshold, support_rise, support_after
        self._supports: deque[float] = deque(maxlen=window)
        #: ``(steps, median r_red)`` of the last ``patience`` steps, for the rise
        self._support_history: deque[tuple[int, float]] = deque()
        self.support_level = math.nan
        self.reward_fraction, self.return_fraction = reward_fraction, return_fraction
        self.reward_floor, self.return_noise = reward_floor, return_noise
        #: evaluations judged by the last :meth:`finish` (a later end judges only newer ones)
        self._judged = 0
        self.patience, self.window, self.episodes = patience, window, episodes
        self._rewards: deque[float] = deque(maxlen=window)
        self._returns: deque[float] = deque(maxlen=episodes)
        #: highest median of the reward so far, its current median, and their ratio
        self.reward_peak, self.reward_level = -math.inf, math.nan
        #: the first, best and current mean return over ``episodes`` episodes
        self.return_start, self.return_peak, self.return_level = math.nan, -math.inf, math.nan
        #: the standard error of a mean over ``episodes`` episodes, from their spread
        self.return_error = math.nan
        #: per condition, the step since which it has held (``None``: it does not hold now)
        self._low_since: dict[str, int | None] = {}
        #: what has been reported: ``{"kind": "support", "reward" or "return", "at": steps, "message": ...}``
        self.reports: list[dict[str, Any]] = []

    @property
    def reported(self) -> set[str]:
        """
        :return: the kinds reported so far: ``"support"``, ``"reward"``, ``"return"``, ``"unlearned"``
            (and ``"unscored"``: the end of training could not be judged, which is no collapse)
        """
        return {report["kind"] for report in self.reports}

    def restore(self, reports: Iterable[dict[str, Any]]) -> None:
        """Take the reports of an earlier part of the run (a resumed run does not report them again)."""
        self.reports = [dict(report) for report in reports]

    @property
    def reward_ratio(self) -> float:
        """:return: the reward's current level over its peak (NaN before the first full window)"""
        if not math.isfinite(self.reward_level) or self.reward_peak <= 0:
            return math.nan
        return self.reward_level / self.reward_peak

    @property
    def signed(self) -> bool:
        """:return: whether the watched reward is signed (``gail-s``, ``sail-s``), so measured from its floor of -1"""
        from sb3_sail.rewards.methods import REWARD_METHODS

        method = REWARD_METHODS.get(self.method) if self.method is not None else None
        return method is not None and method.signed

    @property
    def return_kept(self) -> float:
        """:return: the share of the return's gain (first mean to best mean) the current mean keeps"""
        gain = self.return_peak - self.return_start
        if not math.isfinite(self.return_level) or not gain > 0:
            return math.nan
        return (self.return_level - self.return_start) / gain

    def update(
        self,
        num_timesteps: int,
        reward_mean: float | None,
        returns: Iterable[float] = (),
        support_mean: float | None = None,
    ) -> list[str]:
        """
        :param num_timesteps: the algorithm's environment steps so far
        :param reward_mean: the learned reward's mean on the agent's latest pairs (``None``: not known this time)
        :param returns: the environment returns of the episodes finished since the last update
        :param support_mean: the mean ``r_red`` on the agent's latest pairs (``None``: not known, or no support term)
        :return: the messages of the conditions reported now (at most once each over the monitor's life)
        """
        messages = []
        if support_mean is not None and math.isfinite(support_mean) and self.support_threshold > 0:
            messages += self._check_support(num_timesteps, float(support_mean))
        if reward_mean is not None and math.isfinite(reward_mean):
            self._rewards.append(float(reward_mean) + (1.0 if self.signed else 0.0))
            # the peak from the third check on: a reward that fades within the first window had one
            if len(self._rewards) >= min(3, self.window):
                level = float(np.median(self._rewards))
                self.reward_peak = max(self.reward_peak, level)
                if len(self._rewards) == self.window:
                    self.reward_level = level
        # from support_after on, as the support condition: a cloned start is off the support at first, its reward near 0
        floored = self.reward_floor > 0 and num_timesteps >= self.support_after and self.reward_level < self.reward_floor
        faded = self.reward_fraction > 0 and (self.reward_ratio < self.reward_fraction or floored)
        held = self._sustained("reward", num_timesteps, faded)
        if held is not None:
            measured = " (measured from the signed reward's floor of -1: reward + 1)" if self.signed else ""
            messages += self._report(
                "reward",
                num_timesteps,
                f"The learned reward on the agent's pairs has faded: its median over the last {self.window} "
                f"updates is {self.reward_level:.3g}{measured}, {self.reward_ratio:.1%} of its peak of "
                f"{self.reward_peak:.3g}, for {held:,} steps (at {num_timesteps:,} steps). The policy gets almost no "
                "reward to follow. Try: the expert's actions as the environment executed them (the wrappers' "
                "expert_actions='executed'), or GAIL's reward (method='gail').",
            )
        for value in returns:
            self._returns.append(float(value))
            if len(self._returns) == self.episodes:
                level = float(np.mean(self._returns))
                if math.isnan(self.return_start):
                    self.return_start = level
                self.return_level, self.return_peak = level, max(self.return_peak, level)
                spread = float(np.std(self._returns, ddof=1)) if self.episodes > 1 else 0.0
                self.return_error = spread / math.sqrt(self.episodes)
        kept = self.return_kept
        # two means of `episodes` episodes differ by sqrt(2) standard errors by chance alone
        noise = self.return_noise * math.sqrt(2) * self.return_error
        fallen = (
            self.return_fraction > 0
            and kept < self.return_fraction
            and self.return_peak - self.return_start > noise
            and self.return_peak - self.return_level > noise
        )
        held = self._sustained("return", num_timesteps, fallen)
        if held is not None:
            messages += self._report(
                "return",
                num_timesteps,
                f"The environment's return has fallen after a peak: {self.return_level:.4g} over the last "
                f"{self.episodes} episodes, against a best of {self.return_peak:.4g} and {self.return_start:.4g} at "
                f"the start ({kept:.0%} of the gain kept), for {held:,} steps (at {num_timesteps:,} steps). "
                "The best checkpoint may be better than the final policy.",
            )
        return messages

    def score(self, value: float) -> float:
        """:return: ``value`` as a share of the demonstrations' return over a random policy's (NaN where unknown)"""
        from sb3_sail.scores import normalised_score

        return normalised_score(value, self.expert_return, self.random_return)

    def evaluation(self, num_timesteps: int, mean_return: float) -> None:
        """
        Take an evaluation of the policy, on the task's own environment (SB3's ``EvalCallback``
        gives one to :class:`~sb3_sail.callbacks.WatchEvaluations`).

        :param num_timesteps: the algorithm's environment steps when it was evaluated
        :param mean_return: its mean return
        """
        self.evaluations.append((int(num_timesteps), float(mean_return)))

    def unscored_reason(self) -> str | None:
        """:return: why an evaluation cannot be scored against the demonstrations, ``None`` if it can"""
        if self.expert_return is None or not math.isfinite(self.expert_return):
            return "the demonstrations' return is unknown (CollapseMonitor(expert_return=...))"
        if self.random_return is None or not math.isfinite(self.random_return):
            return (
                "a random policy's return is unknown (CollapseMonitor(random_return=...), or WatchEvaluations "
                "under SB3's EvalCallback, which measures it)"
            )
        if not self.expert_return > self.random_return:
            return (
                f"the demonstrations' return ({self.expert_return:.4g}) is not above a random policy's "
                f"({self.random_return:.4g})"
            )
        return None

    def finish(self, num_timesteps: int) -> list[str]:
        """
        Judge an end of training: the end-of-training condition, on the latest evaluation, if one
        came since the last end that was judged (a run trained in several ``learn`` calls is
        judged at the end of each).

        :param num_timesteps: the algorithm's environment steps so far
        :return: the message, if the condition is reported now
        """
        if len(self.evaluations) <= self._judged or self.learned_fraction == 0:
            return []
        self._judged = len(self.evaluations)
        at, last = self.evaluations[-1]
        reason = self.unscored_reason()
        if reason is not None:
            if "unscored" in self.reported:
                return []
            return self._report(
                "unscored",
                num_timesteps,
                f"Training ended with a latest evaluation (at {at:,} steps) of {last:.4g}, which cannot be scored: "
                f"{reason}. Whether the policy learned the task is not judged.",
            )
        score = self.score(last)
        if not score < self.learned_fraction:
            return []
        best_at, best = max(self.evaluations, key=lambda e: e[1])
        hint = (
            f" Its best evaluation had: {best:.4g} at {best_at:,} steps ({self.score(best):.2f}); keep that policy "
            "(SB3's EvalCallback saves it with best_model_save_path)."
            if self.score(best) >= self.learned_fraction
            else ""
        )
        message = (
            f"Training ended with the policy at {score:.2f} of the demonstrations' return: its latest evaluation "
            f"(at {at:,} steps) returned {last:.4g}, against the demonstrations' {self.expert_return:.4g} and a random "
            f"policy's {self.random_return:.4g}. It has not learned the task.{hint} Try another seed, more steps, or "
            f"{self._other_method()}."
        )
        return self._report("unlearned", num_timesteps, message)

    def _other_method(self) -> str:
        if self.method in ("gail", "gail-b"):
            return "SAIL-b's reward (method='sail-b')"
        if self.method is not None:
            return "GAIL's reward (method='gail')"
        return "another method (method='sail-b' or 'gail')"

    def _check_support(self, num_timesteps: int, support_mean: float) -> list[str]:
        self._supports.append(support_mean)
        if len(self._supports) < self.window:
            return []
        self.support_level = level = float(np.median(self._supports))
        history = self._support_history
        history.append((num_timesteps, level))
        while len(history) > 1 and history[1][0] <= num_timesteps - self.patience:
            history.popleft()
        then, before = history[0]
        if (
            "support" in self.reported
            or num_timesteps < self.support_after
            or num_timesteps - then < self.patience
            or level >= self.support_threshold
            or level - before >= self.support_rise
        ):
            return []
        message = (
            f"The agent's pairs are off the expert's support and not moving towards it: their median r_red over "
            f"the last {self.window} updates is {level:.3g} (the expert's unseen pairs mostly score 0.8 or more), "
            f"against {before:.3g} {num_timesteps - then:,} steps earlier (at {num_timesteps:,} steps). The learned reward "
            "has little to teach from here. Try: the expert's actions as the environment executed them (the "
            "wrappers' expert_actions='executed'), or GAIL's reward (method='gail')."
        )
        return self._report("support", num_timesteps, message)

    def _sustained(self, kind: str, now: int, holds: bool) -> int | None:
        """:return: for how many steps condition ``kind`` has held, if for at least ``patience`` and not reported yet"""
        previous = self._low_since.get(kind)
        since = (now if previous is None else previous) if holds else None
        self._low_since[kind] = since
        if since is None or now - since < self.patience or kind in self.reported:
            return None
        return now - since

    def _report(self, kind: str, now: int, message: str) -> list[str]:
        self.reports.append({"kind": kind, "at": now, "message": message})
        return [message]
