"""
Expert demonstrations: a container of (observation, action) pairs with trajectory boundaries.

The ``.npz`` format (loaded with ``allow_pickle=False``; demonstrations are data, never code):

========== ======================== ===========================================================
key        shape / dtype            meaning
========== ======================== ===========================================================
``obs``    ``(N, *obs_shape)``      observation of each pair, as the environment returned it
``acts``   ``(N, *act_shape)``      action of each pair, as the environment received it
``lengths````(n_traj,)`` int        pairs per trajectory, in order; sums to ``N``
``terminal````(n_traj,)`` bool      optional: trajectory ended in a true terminal state (not a
                                    time-limit truncation); default all False
``returns````(n_traj,)`` float      optional: environment return of each (full) trajectory
``metadata``0-d str                 optional: a JSON object (env id, seed, versions, ...)
========== ======================== ===========================================================
"""

from __future__ import annotations

import dataclasses
import json
import math
import os
import re
import warnings
import zipfile
import zlib
from collections.abc import Iterator, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any, Union

import numpy as np
from gymnasium import spaces

from sb3_sail.data import SHIPPED_PREFIX, shipped_demos

__all__ = ["Demonstrations", "check_demos_task", "load_demos"]

PathLike = Union[str, "os.PathLike[str]"]


def _as_float32(x: np.ndarray) -> np.ndarray:
    with np.errstate(over="ignore"):
        return x.astype(np.float32)


def _first_bad(values: np.ndarray) -> int | None:
    bad = ~np.isfinite(values.reshape(len(values), -1)).all(axis=1)
    return int(np.argmax(bad)) if bad.any() else None


@dataclass(frozen=True)
class Demonstrations:
    """
    Expert (observation, action) pairs, grouped into trajectories.

    :param obs: observations, shape ``(N, *obs_shape)``
    :param acts: actions, shape ``(N, *act_shape)``
    :param lengths: number of pairs of each trajectory, shape ``(n_traj,)``, summing to ``N``
    :param terminal: whether each trajectory ended in a true terminal state, shape ``(n_traj,)``
    :param returns: optional environment return of each trajectory, shape ``(n_traj,)``
    :param metadata: free-form, JSON-serialisable information (env id, seed, versions, ...)
    """

    obs: np.ndarray
    acts: np.ndarray
    lengths: np.ndarray
    # None: no trajectory ended in a terminal state; __post_init__ makes it an array
    terminal: np.ndarray = None  # type: ignore[assignment]
    returns: np.ndarray | None = None
    metadata: dict[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        obs, acts = np.asarray(self.obs), np.asarray(self.acts)
        if obs.dtype == object or acts.dtype == object:
            raise ValueError("Demonstrations hold numeric arrays, got an object array.")
        if len(obs) == 0:
            raise ValueError("Demonstrations are empty: no (observation, action) pairs.")
        if len(obs) != len(acts):
            raise ValueError(f"Demonstrations have {len(obs)} observations but {len(acts)} actions.")
        lengths = np.asarray(self.lengths)
        if lengths.ndim != 1 or len(lengths) == 0 or not np.issubdtype(lengths.dtype, np.integer):
            raise ValueError(f"lengths must be a non-empty 1-d integer array, got shape {lengths.shape} {lengths.dtype}.")
        if (lengths <= 0).any():
            raise ValueError(f"Trajectory {int(np.argmax(lengths <= 0))} has length {lengths.min()}; lengths must be > 0.")
        if lengths.sum() != len(obs):
            raise ValueError(f"lengths sum to {lengths.sum()} but there are {len(obs)} pairs.")
        terminal = np.zeros(len(lengths), bool) if self.terminal is None else np.asarray(self.terminal, bool)
        if terminal.shape != lengths.shape:
            raise ValueError(f"terminal has shape {terminal.shape}, expected {lengths.shape} (one per trajectory).")
        returns = None if self.returns is None else np.asarray(self.returns)
        if returns is not None:
            if not np.issubdtype(returns.dtype, np.number) or np.issubdtype(returns.dtype, np.complexfloating):
                raise ValueError(f"returns must be real numbers, one per trajectory; got dtype {returns.dtype}.")
            returns = returns.astype(np.float64)
            if returns.shape != lengths.shape:
                raise ValueError(f"returns has shape {returns.shape}, expected {lengths.shape} (one per trajectory).")
            if not np.isfinite(returns).all():
                bad = int(np.argmax(~np.isfinite(returns)))
                raise ValueError(f"returns contain NaN or inf: trajectory {bad} has {returns[bad]}.")
        if not isinstance(self.metadata, Mapping):
            raise ValueError(f"metadata must be a JSON object (a dict), got {type(self.metadata).__name__}.")
        _check_expert_return(self.metadata)
        for name, value in (
            ("obs", obs),
            ("acts", acts),
            ("lengths", lengths.astype(np.int64)),
            ("terminal", terminal),
            ("returns", returns),
        ):
            object.__setattr__(self, name, value)
        object.__setattr__(self, "metadata", dict(self.metadata))

    # ------------------------------------------------------------------ construction
    @classmethod
    def from_arrays(
        cls,
        obs: np.ndarray,
        acts: np.ndarray,
        lengths: Sequence[int] | np.ndarray | None = None,
        **kwargs: Any,
    ) -> Demonstrations:
        """
        :param obs: observations, shape ``(N, *obs_shape)``
        :param acts: actions, shape ``(N, *act_shape)``
        :param lengths: pairs per trajectory; default: one trajectory of all ``N`` pairs
        :param kwargs: ``terminal``, ``returns``, ``metadata``
        """
        obs = np.asarray(obs)
        if lengths is None:
            lengths = [len(obs)]
        return cls(obs=obs, acts=np.asarray(acts), lengths=np.asarray(lengths, dtype=np.int64), **kwargs)

    @classmethod
    def from_minari(cls, data: Any) -> Demonstrations:
        """
        Convert a `Minari <https://minari.farama.org>`_ dataset (``minari.load_dataset(...)``) or an
        iterable of its ``EpisodeData``.

        An episode holds ``T + 1`` observations and ``T`` actions; the final observation is
        dropped. ``terminal`` is the episode's last ``terminations`` flag, so a truncated episode
        (the time limit) is not terminal and gets no absorbing state.
        """
        episodes = list(data.iterate_episodes() if hasattr(data, "iterate_episodes") else data)
        if not episodes or not all(hasattr(e, "observations") and hasattr(e, "terminations") for e in episodes):
            raise TypeError("Expected a Minari dataset or a non-empty iterable of its EpisodeData.")
        if any(isinstance(e.observations, (dict, tuple)) for e in episodes):
            raise TypeError(
                "Minari episodes with Dict or Tuple observations are not supported: sb3-sail needs Box observations."
            )
        acts = [np.asarray(e.actions) for e in episodes]
        obs = np.concatenate([np.asarray(e.observations)[: len(a)] for e, a in zip(episodes, acts, strict=True)])
        terminal = [bool(np.asarray(e.terminations)[-1]) if len(a) else False for e, a in zip(episodes, acts, strict=True)]
        returns = [float(np.sum(e.rewards)) for e in episodes]
        metadata = {"source": "minari"}
        if hasattr(data, "spec"):
            metadata["minari_dataset_id"] = str(getattr(data.spec, "dataset_id", ""))
        return cls.from_arrays(
            obs, np.concatenate(acts), [len(a) for a in acts], terminal=terminal, returns=returns, metadata=metadata
        )

    @classmethod
    def from_imitation(cls, data: Any) -> Demonstrations:
        """
        Convert ``imitation`` data: a sequence of ``Trajectory`` or a ``Transitions``.

        A ``Trajectory`` holds ``T + 1`` observations and ``T`` actions; the final observation is
        dropped. ``Transitions`` are split into trajectories at ``dones``.
        """
        if hasattr(data, "dones") and hasattr(data, "acts"):  # Transitions and subclasses
            dones = np.asarray(data.dones, bool)
            ends = np.flatnonzero(dones) + 1
            if len(ends) == 0 or ends[-1] != len(dones):
                ends = np.append(ends, len(dones))
            lengths = np.diff(np.concatenate([[0], ends]))
            return cls.from_arrays(
                np.asarray(data.obs), np.asarray(data.acts), lengths, metadata={"source": "imitation.Transitions"}
            )
        trajectories = list(data)
        if not trajectories or not all(hasattr(t, "obs") and hasattr(t, "acts") for t in trajectories):
            raise TypeError("Expected imitation's Transitions or a non-empty sequence of Trajectory objects.")
        obs = np.concatenate([np.asarray(t.obs)[: len(t.acts)] for t in trajectories])
        acts = np.concatenate([np.asarray(t.acts) for t in trajectories])
        traj_lengths = [len(t.acts) for t in trajectories]
        terminal = [bool(getattr(t, "terminal", False)) for t in trajectories]
        rews = [getattr(t, "rews", None) for t in trajectories]
        returns = None if any(r is None for r in rews) else [float(np.sum(r)) for r in rews if r is not None]
        return cls.from_arrays(
            obs, acts, traj_lengths, terminal=terminal, returns=returns, metadata={"source": "imitation.Trajectory"}
        )

    # ------------------------------------------------------------------ access
    def __len__(self) -> int:
        return len(self.obs)

    @property
    def n_trajectories(self) -> int:
        return len(self.lengths)

    @property
    def expert_return(self) -> float | None:
        """
        :return: the demonstrator's mean return: its evaluation in the metadata
            (``expert_return_mean``, as ``collect_demos.py`` records it), else the mean of
            ``returns``; ``None`` where the file has neither
        """
        if "expert_return_mean" in self.metadata:
            return float(self.metadata["expert_return_mean"])
        return None if self.returns is None else float(np.mean(self.returns))

    @property
    def starts(self) -> np.ndarray:
        """:return: index of each trajectory's first pair, shape ``(n_traj,)``"""
        return np.concatenate([[0], np.cumsum(self.lengths)[:-1]]).astype(np.int64)

    def trajectories(self) -> Iterator[tuple[np.ndarray, np.ndarray]]:
        """:return: ``(obs, acts)`` of each trajectory, in order"""
        for start, length in zip(self.starts, self.lengths, strict=False):
            yield self.obs[start : start + length], self.acts[start : start + length]

    def _select(self, index: np.ndarray, lengths: np.ndarray, traj: np.ndarray, **metadata: Any) -> Demonstrations:
        return Demonstrations(
            obs=self.obs[index],
            acts=self.acts[index],
            lengths=lengths,
            terminal=self.terminal[traj],
            returns=None if self.returns is None else self.returns[traj],
            metadata={**self.metadata, **metadata},
        )

    def take(self, n: int) -> Demonstrations:
        """
        :param n: number of trajectories to keep, from the first one
        :return: the first ``n`` trajectories
        """
        if not 1 <= n <= self.n_trajectories:
            raise ValueError(f"Cannot take {n} trajectories: there are {self.n_trajectories}.")
        end = int(self.lengths[:n].sum())
        return self._select(np.arange(end), self.lengths[:n], np.arange(n))

    def select(self, trajectories: Sequence[int] | np.ndarray) -> Demonstrations:
        """
        :param trajectories: indices of the trajectories to keep, in the order given
        :return: those trajectories
        """
        traj = np.asarray(trajectories, dtype=np.int64).reshape(-1)
        if len(traj) == 0 or traj.min() < -self.n_trajectories or traj.max() >= self.n_trajectories:
            raise ValueError(
                f"Trajectory indices {traj.tolist()} are empty or out of range for {self.n_trajectories} trajectories."
            )
        starts = self.starts
        index = np.concatenate([np.arange(starts[t], starts[t] + self.lengths[t]) for t in traj])
        return self._select(index, self.lengths[traj], traj)

    def subsample(self, every: int = 20, seed: int | None = 0) -> Demonstrations:
        """
        Keep every ``every``-th pair of each trajectory from a random offset in ``[0, every)``,
        drawn per trajectory (the protocol of Ho & Ermon that the paper follows).

        :param every: keep one pair in ``every``; 1 keeps everything
        :param seed: seed of the offsets
        """
        if every < 1:
            raise ValueError(f"every must be >= 1, got {every}.")
        rng = np.random.default_rng(seed)
        index, lengths = [], []
        for start, length in zip(self.starts, self.lengths, strict=False):
            offset = int(rng.integers(0, min(every, length)))
            kept = np.arange(start + offset, start + length, every)
            index.append(kept)
            lengths.append(len(kept))
        previous = int(self.metadata.get("subsample_every", 1))
        return self._select(
            np.concatenate(index), np.asarray(lengths), np.arange(self.n_trajectories), subsample_every=previous * every
        )

    def clip_actions(self, action_space: spaces.Box) -> Demonstrations:
        """
        :param action_space: the environment's own bounds
        :return: the same pairs with each Box action clipped to the bounds: what the environment
            executed, whatever the expert's policy produced
        """
        if not isinstance(action_space, spaces.Box):
            raise TypeError(f"clip_actions needs a Box action space, got {action_space}.")
        acts = self.acts.reshape(len(self), *action_space.shape)
        clipped = np.clip(acts, action_space.low, action_space.high).astype(self.acts.dtype).reshape(self.acts.shape)
        return dataclasses.replace(self, acts=clipped, metadata={**self.metadata, "actions_clipped": True})

    # ------------------------------------------------------------------ checks
    def validate(
        self, observation_space: spaces.Space, action_space: spaces.Space, real_bounds: spaces.Box | None = None
    ) -> Demonstrations:
        """
        Check the pairs against an environment's spaces. Every place where demonstrations meet a
        model (the reward wrappers, :class:`~sb3_sail.SAILReward`, :func:`~sb3_sail.pretrain_policy`,
        :class:`~sb3_sail.BCRegularizer`) runs this check.

        Box actions outside the bounds are accepted (they are clipped to the bounds, as the
        environment executes them), with a warning when more than
        :attr:`OUT_OF_BOUNDS_WARNING` of the pairs have one: demonstrations in other units would
        otherwise read as actions always at the bound.

        :param observation_space: the environment's
        :param action_space: the environment's, as the reward wrapper sees it
        :param real_bounds: the environment's own action bounds where ``action_space`` declares
            wider ones (:class:`~sb3_sail.UnclippedActions`): out-of-bounds actions are counted
            against these
        :raises ValueError: naming the demonstrations, the field and both shapes or spaces: shape,
            dtype, NaN or inf, Discrete action out of range or not an integer
        :return: ``self``, for chaining
        """
        obs, acts, name = self.obs, self.acts, _capitalised(self.describe())
        if not isinstance(observation_space, spaces.Box):
            raise TypeError(f"Only Box observation spaces are supported, got {observation_space}.")
        if obs.shape[1:] != observation_space.shape:
            raise ValueError(
                f"{name}: observations have shape {obs.shape[1:]} per pair, but the observation space has shape "
                f"{observation_space.shape} ({observation_space})."
            )
        if not np.issubdtype(obs.dtype, np.number) or np.issubdtype(obs.dtype, np.complexfloating):
            raise ValueError(f"{name}: observations must be real numbers, got dtype {obs.dtype}.")
        # checked as the reward networks get them: float32, where 1e300 is inf
        bad = _first_bad(_as_float32(obs))
        if bad is not None:
            raise ValueError(
                f"{name}: observations contain NaN, inf or a value beyond float32's range at pair {bad} ({self._where(bad)})."
            )
        if not np.issubdtype(acts.dtype, np.number) or np.issubdtype(acts.dtype, np.complexfloating):
            raise ValueError(f"{name}: actions must be real numbers, got dtype {acts.dtype}.")
        bad = _first_bad(_as_float32(acts))
        if bad is not None:
            raise ValueError(
                f"{name}: actions contain NaN, inf or a value beyond float32's range at pair {bad} ({self._where(bad)})."
            )
        if isinstance(action_space, spaces.Discrete):
            if acts.shape[1:] not in ((), (1,)):
                raise ValueError(
                    f"{name}: actions have shape {acts.shape[1:]} per pair, but the action space {action_space} "
                    "takes one integer: shape (N,) or (N, 1)."
                )
            flat = acts.reshape(len(acts))
            if not np.array_equal(flat, np.round(flat)):
                bad = int(np.argmax(flat != np.round(flat)))
                raise ValueError(
                    f"{name}: action {flat[bad]} at pair {bad} ({self._where(bad)}) is not an integer, "
                    f"as the action space {action_space} needs."
                )
            low, high = int(action_space.start), int(action_space.start + action_space.n - 1)
            outside = (flat < low) | (flat > high)
            if outside.any():
                bad = int(np.argmax(outside))
                raise ValueError(
                    f"{name}: Discrete action {flat[bad]:g} at pair {bad} ({self._where(bad)}) is outside the "
                    f"action space's range [{low}, {high}]."
                )
        elif isinstance(action_space, spaces.Box):
            if acts.shape[1:] != action_space.shape:
                raise ValueError(
                    f"{name}: actions have shape {acts.shape[1:]} per pair, but the action space has shape "
                    f"{action_space.shape} ({action_space})."
                )
            self._warn_out_of_bounds(action_space)
            if real_bounds is not None:
                self._warn_out_of_bounds(real_bounds, clipped=False)
        else:
            raise TypeError(f"Only Box and Discrete action spaces are supported, got {action_space}.")
        return self

    #: the share of pairs with a Box action outside the bounds above which :meth:`validate` warns
    OUT_OF_BOUNDS_WARNING = 0.05

    def _warn_out_of_bounds(self, action_space: spaces.Box, clipped: bool = True) -> None:
        acts = self.acts.reshape(len(self.acts), -1).astype(np.float64)
        low, high = action_space.low.reshape(-1).astype(np.float64), action_space.high.reshape(-1).astype(np.float64)
        slack = 1e-6 * np.maximum(np.abs(low), np.abs(high)).clip(1.0, None)  # float32 rounding at the bound
        outside = ((acts < low - slack) | (acts > high + slack)).any(axis=1)
        share = float(outside.mean())
        if share > self.OUT_OF_BOUNDS_WARNING:
            warnings.warn(
                f"{_capitalised(self.describe())}: {share:.0%} of the pairs have an action outside the action space's bounds "
                f"({action_space}; the actions span [{acts.min():.3g}, {acts.max():.3g}]). "
                + (
                    "They are clipped to the bounds, as the environment executes them"
                    if clipped
                    else "The environment executes them clipped to those bounds, but the reward, which sees the "
                    "policy's sampled actions, sees these as recorded (expert_actions='recorded')"
                )
                + "; if the demonstrations are in other units, rescale them first.",
                UserWarning,
                stacklevel=3,
            )

    def describe(self) -> str:
        """
        :return: these demonstrations in a few words, as errors name them:
            ``the demonstrations (Hopper-v4, 8 trajectories, 8000 pairs)``
        """
        where = self.metadata.get("env_id") or self.metadata.get("minari_dataset_id") or self.metadata.get("source")
        n = len(self.lengths)
        sizes = f"{n} {'trajectory' if n == 1 else 'trajectories'}, {len(self.obs)} pairs"
        return f"the demonstrations ({where + ', ' if where else ''}{sizes})"

    def _where(self, pair: int) -> str:
        traj = int(np.searchsorted(np.cumsum(self.lengths), pair, side="right"))
        return f"trajectory {traj}, step {pair - int(self.starts[traj])}"

    # ------------------------------------------------------------------ files
    def save(self, path: PathLike) -> None:
        """Write the ``.npz`` format of this module's docstring, atomically."""
        arrays: dict[str, np.ndarray] = {
            "obs": self.obs,
            "acts": self.acts,
            "lengths": self.lengths,
            "terminal": self.terminal,
            "metadata": np.asarray(json.dumps(self.metadata)),
        }
        if self.returns is not None:
            arrays["returns"] = self.returns
        path = os.fspath(path)
        tmp = path + ".tmp.npz"
        np.savez_compressed(tmp, **arrays)  # type: ignore[arg-type]  # numpy's stub reads **kwds as allow_pickle
        os.replace(tmp, path)

    @classmethod
    def load(cls, path: PathLike) -> Demonstrations:
        """Read the ``.npz`` format of this module's docstring (never unpickles)."""
        if not os.path.exists(path):
            raise FileNotFoundError(f"{path}: no such demonstrations file.")
        if os.path.isdir(path):
            raise ValueError(f"{path} is a directory; expected a demonstrations .npz file.")
        try:
            data = np.load(os.fspath(path), allow_pickle=False)
            if not isinstance(data, np.lib.npyio.NpzFile):  # a .npy file: one array
                raise ValueError("it holds a single array (.npy); expected an .npz archive with obs, acts, lengths")
            with data:
                arrays = {key: data[key] for key in data.files}
        except ValueError as error:  # numpy refuses object arrays (pickles) without allow_pickle
            message = str(error)
            if "pickled data" in message or "allow_pickle" in message:
                message = "not an .npz archive of plain arrays (numpy would need pickle to read it)"
            raise ValueError(f"{path}: cannot read demonstrations: {message}.") from error
        except (OSError, EOFError, zipfile.BadZipFile, zlib.error, KeyError) as error:  # empty, truncated, corrupt
            raise ValueError(
                f"{path}: cannot read demonstrations: the file is empty, "
                f"truncated or corrupt ({type(error).__name__}: {error})."
            ) from error
        missing = {"obs", "acts"} - set(arrays)
        if missing:
            raise ValueError(f"{path}: missing key(s) {sorted(missing)}; found {sorted(arrays)}.")
        try:
            metadata = json.loads(str(arrays["metadata"])) if "metadata" in arrays else {}
        except json.JSONDecodeError as error:
            raise ValueError(f"{path}: metadata is not JSON ({error}).") from error
        if not isinstance(metadata, dict):
            raise ValueError(f"{path}: metadata must be a JSON object, got {type(metadata).__name__}.")
        try:
            return cls.from_arrays(
                arrays["obs"],
                arrays["acts"],
                arrays.get("lengths"),
                terminal=arrays.get("terminal"),
                returns=arrays.get("returns"),
                metadata=metadata,
            )
        except ValueError as error:
            raise ValueError(f"{path}: {error}") from error


def _check_expert_return(metadata: Mapping[str, Any]) -> None:
    """:raises ValueError: where the metadata's evaluation of the expert is not a finite number (and std >= 0)"""
    for key in ("expert_return_mean", "expert_return_std"):
        if key not in metadata:
            continue
        value = metadata[key]
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
            raise ValueError(f"metadata[{key!r}] must be a finite number, got {value!r}.")
    if metadata.get("expert_return_std", 0) < 0:
        raise ValueError(f"metadata['expert_return_std'] must be >= 0, got {metadata['expert_return_std']!r}.")


def _task_name(env_id: str) -> str:
    """:return: an environment id without its namespace and version: ``"ALE/Pong-v5"`` -> ``"Pong"``"""
    return re.sub(r"-v\d+$", "", env_id.rsplit("/", 1)[-1])


def check_demos_task(demos: Demonstrations, env_id: str | None, refuse: bool = False) -> None:
    """
    Compare the task the demonstrations were recorded on (``metadata["env_id"]``) with the one
    they are used on; versions and variants of one task (``Hopper-v4``, ``Hopper-v5``;
    ``LunarLander-v2``, ``LunarLanderNoTerminal-v0``) match.

    :param demos: the demonstrations
    :param env_id: the environment's id (``None``: unknown, nothing to compare)
    :param refuse: raise a ``ValueError`` instead of warning
    """
    recorded = demos.metadata.get("env_id")
    if not isinstance(recorded, str) or env_id is None:
        return
    mine, theirs = _task_name(env_id), _task_name(recorded)
    if mine.startswith(theirs) or theirs.startswith(mine):
        return
    message = (
        f"{_capitalised(demos.describe())} were recorded on {recorded}, but are used on {env_id}: "
        "record demonstrations of this task (collect_demos), or give the task they were recorded on."
    )
    if refuse:
        raise ValueError(message)
    warnings.warn(message, UserWarning, stacklevel=3)


def _capitalised(text: str) -> str:
    return text[:1].upper() + text[1:]


def _is_minari(source: Any) -> bool:
    if hasattr(source, "iterate_episodes"):
        return True
    first = source[0] if isinstance(source, (list, tuple)) and source else None
    return first is not None and hasattr(first, "observations") and hasattr(first, "terminations")


def load_demos(
    source: PathLike | Demonstrations | Any,
    observation_space: spaces.Space | None = None,
    action_space: spaces.Space | None = None,
) -> Demonstrations:
    """
    Load expert demonstrations.

    :param source: a path to an ``.npz`` file, ``"shipped:<name>"`` for the demonstrations the
        package ships (:mod:`sb3_sail.data`, e.g. ``"shipped:Hopper-v4"``), a
        :class:`Demonstrations`, a Minari dataset or list of its episodes
        (:meth:`Demonstrations.from_minari`), or ``imitation``'s ``Transitions`` or sequence of
        ``Trajectory``
    :param observation_space: if given with ``action_space``, validate the pairs against them
    :param action_space: see ``observation_space``
    :return: the demonstrations
    """
    if isinstance(source, Demonstrations):
        demos = source
    elif isinstance(source, str) and source.startswith(SHIPPED_PREFIX):
        demos = Demonstrations.load(shipped_demos(source))
    elif isinstance(source, (str, os.PathLike)):
        demos = Demonstrations.load(source)
    elif _is_minari(source):
        demos = Demonstrations.from_minari(source)
    else:
        demos = Demonstrations.from_imitation(source)
    if observation_space is not None and action_space is not None:
        demos.validate(observation_space, action_space)
    return demos
