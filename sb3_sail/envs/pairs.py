"""The agent (observation, action) pairs a reward wrapper has rewarded, kept for the discriminator."""

from __future__ import annotations

import warnings

import numpy as np

from sb3_sail.absorbing import is_absorbing

__all__ = ["PairBuffer"]


class PairBuffer:
    """
    Pairs in the form the reward model saw them: raw observations and the actions the
    environment received. A wrapper appends; :class:`~sb3_sail.SAILCallback` reads and clears.

    Recording is off until a callback turns it on for its training run, so a wrapper used
    without one (to evaluate, or to inspect a learned reward) does not accumulate memory.

    :param first_absorbing_only: leave out the absorbing pairs after the first of each episode
        (``absorbing_pairs="once"``); each call of :meth:`add` must then hold one pair per
        environment, in the same order every step
    """

    #: pairs served with recording off (no callback) before :meth:`add` warns, once
    WARN_UNRECORDED = 10_000

    def __init__(self, first_absorbing_only: bool = False) -> None:
        self.enabled = False
        self.unrecorded = 0  # pairs rewarded while no callback was recording
        self.needs_callback = False  # set by a wrapper whose reward has a discriminator to train
        self.first_absorbing_only = first_absorbing_only
        self._was_absorbing: np.ndarray | None = None  # per environment, at its previous pair
        self._obs: list[np.ndarray] = []
        self._acts: list[np.ndarray] = []
        self._kept: list[np.ndarray | None] = []  # per add(), which of its pairs were kept (None: all)
        self._marks: list[int] = []  # where each marked segment (a rollout) starts in _obs

    def add(self, obs: np.ndarray, acts: np.ndarray) -> None:
        """:param obs: shape ``(n, *obs_shape)``; :param acts: shape ``(n, *act_shape)``"""
        keep = None
        if self.first_absorbing_only:
            # An episode's first absorbing pair follows an ordinary one; the next episode starts
            # with an ordinary observation, so the per-environment state needs no reset.
            now = is_absorbing(obs)
            keep = ~(now & self._was_absorbing) if self._was_absorbing is not None else np.ones(len(now), bool)
            self._was_absorbing = now
            obs, acts = np.asarray(obs)[keep], np.asarray(acts)[keep]
        if not self.enabled:
            self._count_unrecorded(len(obs))
            return
        self._obs.append(np.array(obs, copy=True))
        self._acts.append(np.array(acts, copy=True))
        self._kept.append(keep)

    def replace_actions(self, step_actions: np.ndarray) -> None:
        """
        Give the pairs of the last segment other actions (the policy's sampled ones, where the wrapper saw them clipped).

        :param step_actions: one row per :meth:`add` of the segment, each with one action per pair added then
            (before any was left out), shape ``(steps, n, *act_shape)``
        """
        start = self._start(1)
        if len(step_actions) != len(self._acts) - start:
            raise ValueError(f"Got actions of {len(step_actions)} steps for a segment of {len(self._acts) - start}.")
        for i, actions in enumerate(step_actions, start):
            kept, shape = self._kept[i], self._acts[i].shape
            actions = np.asarray(actions).reshape(shape[0] if kept is None else len(kept), *shape[1:])
            self._acts[i] = np.array(actions if kept is None else actions[kept], dtype=self._acts[i].dtype)

    def _count_unrecorded(self, n: int) -> None:
        self.unrecorded += n
        if self.needs_callback and self.unrecorded >= self.WARN_UNRECORDED > self.unrecorded - n:
            warnings.warn(
                f"A SAIL reward wrapper has rewarded {self.unrecorded} steps without its callback: its "
                "discriminator is never trained and the reward stays random. Train with "
                "model.learn(..., callback=env.callback()) (with your callbacks: CallbackList([env.callback(), ...])).",
                UserWarning,
                stacklevel=4,
            )

    def __len__(self) -> int:
        return sum(len(o) for o in self._obs)

    def mark(self) -> None:
        """Start a segment (a rollout) at the current end, for :meth:`since_mark` and :meth:`keep_last`."""
        self._marks.append(len(self._obs))

    def _start(self, segments: int) -> int:
        return self._marks[-segments] if len(self._marks) >= segments else 0

    def since_mark(self, segments: int = 1) -> tuple[np.ndarray, np.ndarray]:
        """:return: the pairs of the last ``segments`` segments (all pairs if there are fewer marks)"""
        start = self._start(segments)
        return self._stack(self._obs[start:], self._acts[start:])

    def keep_last(self, segments: int) -> None:
        """Drop every pair before the last ``segments`` segments."""
        start = self._start(segments)
        self._obs, self._acts, self._kept = self._obs[start:], self._acts[start:], self._kept[start:]
        self._marks = [m - start for m in self._marks if m >= start]

    def take(self) -> tuple[np.ndarray, np.ndarray]:
        """:return: all pairs, which are then removed"""
        out = self._stack(self._obs, self._acts)
        self.clear()
        return out

    def clear(self) -> None:
        self._obs, self._acts, self._kept, self._marks = [], [], [], []

    @staticmethod
    def _stack(obs: list[np.ndarray], acts: list[np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
        if not obs:
            return np.zeros((0,)), np.zeros((0,))
        return np.concatenate(obs), np.concatenate(acts)
