"""The learned reward of SAIL and of the methods it is compared with (:mod:`sb3_sail.rewards.methods` gives each formula)."""

from __future__ import annotations

import functools
import hashlib
import json
import os
import pickle
from typing import Any

import numpy as np
import torch as th
from gymnasium import spaces

from sb3_sail.absorbing import ABSORBING_PAIRS, check_absorbing_state, is_absorbing, pad_absorbing
from sb3_sail.demos.demonstrations import Demonstrations
from sb3_sail.keywords import check_keywords
from sb3_sail.rewards.discriminator import Discriminator
from sb3_sail.rewards.methods import METHODS, RewardMethod, get_method
from sb3_sail.rewards.preprocessing import action_dim, check_spaces, obs_dim, pair_features
from sb3_sail.rewards.support import SupportEstimator

__all__ = ["METHODS", "SUPPORT_INPUTS", "SAILReward", "combine"]

#: what the support estimate reads: the paper's (observation, action), or the observation alone
SUPPORT_INPUTS = ("state-action", "state")

_FORMAT = "sb3-sail-reward/1"


def combine(method: str | RewardMethod, logits: th.Tensor | None, r_red: th.Tensor | None) -> th.Tensor:
    """
    The reward of ``method`` from the discriminator's logits (expert is high) and ``r_red``.

    :param method: a :class:`~sb3_sail.RewardMethod` or the name of one (:data:`~sb3_sail.rewards.methods.METHODS`)
    :param logits: shape ``(N,)``; may be ``None`` without a discriminator
    :param r_red: shape ``(N,)``; may be ``None`` without the support estimate
    """
    return (method if isinstance(method, RewardMethod) else get_method(method)).torch(logits, r_red)


def _space_to_dict(space: spaces.Space) -> dict[str, Any]:
    if isinstance(space, spaces.Discrete):
        return {"type": "Discrete", "n": int(space.n), "start": int(space.start)}
    assert isinstance(space, spaces.Box)  # check_spaces allows Box and Discrete only
    return {"type": "Box", "low": th.as_tensor(space.low), "high": th.as_tensor(space.high)}


def _space_from_dict(data: dict[str, Any]) -> spaces.Space:
    if data["type"] == "Discrete":
        return spaces.Discrete(data["n"], start=data["start"])
    low, high = data["low"].numpy(), data["high"].numpy()
    return spaces.Box(low=low, high=high, dtype=low.dtype)


#: the payload's keys of the two checksums: of every field (files written since 0.15), of the tensors only (before)
_CHECKSUM, _TENSOR_CHECKSUM = "checksum_all", "checksum"


def _checksum(payload: dict[str, Any], every_field: bool = True) -> str:
    """
    :return: SHA-256 of every field of a saved reward model and of where it is (so a changed bit, a
        swapped tensor or an edited setting shows); ``every_field=False``: of its tensors only, as
        files before 0.15 were summed
    """
    digest = hashlib.sha256()

    def visit(value: Any, where: str) -> None:
        if isinstance(value, th.Tensor):
            digest.update(f"{where}:{value.dtype}:{tuple(value.shape)}".encode())
            digest.update(value.detach().cpu().contiguous().numpy().tobytes())
        elif isinstance(value, dict):
            for key in sorted(value, key=str):
                if where or key not in (_CHECKSUM, _TENSOR_CHECKSUM):
                    visit(value[key], f"{where}/{key}")
        elif isinstance(value, (list, tuple)) and every_field:
            digest.update(f"{where}:{type(value).__name__}{len(value)}".encode())
            for i, item in enumerate(value):
                visit(item, f"{where}[{i}]")
        elif every_field:
            digest.update(f"{where}={value!r}".encode())

    visit(payload, "")
    return digest.hexdigest()


class SAILReward:
    """
    A learned reward ``r(s, a)``: the support estimate (RED), the discriminator (GAIL), or the
    product of both (SAIL), on raw observations and the actions the environment received.

    The support estimator is fitted to the expert pairs when the object is made, then frozen;
    the discriminator is trained by :meth:`train_discriminator`, normally from
    :class:`~sb3_sail.SAILCallback`.

    :param observation_space: the environment's observation space (``Box``)
    :param action_space: the environment's action space (``Box`` or ``Discrete``)
    :param expert_demos: expert demonstrations (validated against the spaces)
    :param method: a name of :data:`~sb3_sail.rewards.methods.METHODS`: the paper's ``"sail-b"``, ``"sail"``,
        ``"gail"``, ``"gail-b"`` or ``"red"``, or the signed ``"sail-s"`` or ``"gail-s"``
    :param disc_kwargs: keyword arguments of :class:`~sb3_sail.rewards.discriminator.Discriminator`
        (``net_arch``, ``learning_rate`` i.e. the paper's ``l_D``, ``ent_coef``)
    :param red_kwargs: keyword arguments of :class:`~sb3_sail.rewards.support.SupportEstimator`
        (``sigma``, ``epochs``, ...)
    :param seed: seed of network initialisation and of every random draw of the reward model
    :param absorbing: observations end with the absorbing-state indicator of
        :class:`~sb3_sail.absorbing.AbsorbingStateWrapper`: the expert demonstrations (without
        the indicator) are padded to the time limit (:func:`~sb3_sail.absorbing.pad_absorbing`),
        and the action is ignored in the absorbing state
    :param max_episode_steps: the time limit, needed with ``absorbing=True``
    :param support_inputs: ``"state-action"``: ``r_red(s, a)`` as the paper (and RED); ``"state"``:
        ``r_red(s)``, a support of the expert's states that does not punish the agent's action
        noise (an option, not the paper's reward)
    :param absorbing_pairs: with ``absorbing=True``, ``"time-limit"`` (pad the expert's
        trajectories to the time limit; the wrappers record every absorbing pair of the agent)
        or ``"once"`` (one absorbing pair per terminated trajectory on both sides, as
        Discriminator-Actor-Critic); see :mod:`sb3_sail.absorbing`
    :param absorbing_state: with ``absorbing=True``, ``"zeros"`` (DAC's ``[0, ..., 0, 1]``) or
        ``"last"`` (the last observation before the termination, held; the environment's
        :class:`~sb3_sail.absorbing.AbsorbingStateWrapper` must use the same); see :mod:`sb3_sail.absorbing`
    """

    def __init__(
        self,
        observation_space: spaces.Space,
        action_space: spaces.Space,
        expert_demos: Demonstrations,
        method: str = "sail-b",
        disc_kwargs: dict[str, Any] | None = None,
        red_kwargs: dict[str, Any] | None = None,
        seed: int | None = None,
        absorbing: bool = False,
        max_episode_steps: int | None = None,
        absorbing_pairs: str = "time-limit",
        support_inputs: str = "state-action",
        absorbing_state: str = "zeros",
        _fit: bool = True,
    ) -> None:
        self.check_settings(method, disc_kwargs, red_kwargs, absorbing_pairs, support_inputs, absorbing_state)
        spec = get_method(method)
        check_spaces(observation_space, action_space)
        self.absorbing, self.max_episode_steps, self.absorbing_pairs = absorbing, max_episode_steps, absorbing_pairs
        self.absorbing_state = absorbing_state
        if absorbing and expert_demos.obs.ndim == 2 and expert_demos.obs.shape[1] == obs_dim(observation_space) - 1:
            if not max_episode_steps:
                raise ValueError("absorbing=True needs max_episode_steps (the time limit) to pad the expert trajectories.")
            expert_demos = pad_absorbing(
                expert_demos, max_episode_steps, action_space, once=absorbing_pairs == "once", absorbing_state=absorbing_state
            )
        expert_demos.validate(observation_space, action_space)
        self.observation_space, self.action_space = observation_space, action_space
        self.method, self.seed = method, seed
        #: the method's registry entry, resolved once
        self.reward_method: RewardMethod = spec
        self.expert_demos = expert_demos
        self.disc_kwargs, self.red_kwargs = dict(disc_kwargs or {}), dict(red_kwargs or {})
        self.rng = np.random.default_rng(seed)
        self.expert_inputs = self.features(expert_demos.obs, expert_demos.acts)
        in_obs, in_act = obs_dim(observation_space), action_dim(action_space)
        # the support estimate reads the pairs' first `_red_dim` features: (s, a) as the paper, or s alone
        self.support_inputs, self._red_dim = support_inputs, in_obs + (in_act if support_inputs == "state-action" else 0)
        self._build_networks(_fit)
        self.n_disc_updates = 0
        # rollouts the callback has seen: saved, so a resumed run keeps the n_G phase
        self.n_rollouts = 0

    def _build_networks(self, fit: bool) -> None:
        """Make the support estimator (fitted to the expert pairs where ``fit``) and the discriminator, under ``seed``."""
        in_obs, in_act = obs_dim(self.observation_space), action_dim(self.action_space)
        # A forked RNG gives reproducible initialisation without touching the user's global seed.
        with th.random.fork_rng():
            if self.seed is not None:
                th.manual_seed(self.seed)
            self.red = SupportEstimator(self._red_dim, **self.red_kwargs) if self.reward_method.uses_support else None
            self.disc = Discriminator(in_obs, in_act, **self.disc_kwargs) if self.reward_method.uses_discriminator else None
            if self.red is not None and fit:
                ordinary = ~is_absorbing(self.expert_demos.obs) if self.absorbing else None
                continuous = isinstance(self.action_space, spaces.Box) and self.support_inputs == "state-action"
                self.red.fit(
                    self.expert_inputs[:, : self._red_dim],
                    seed=self.seed,
                    lengths=self.expert_demos.lengths,
                    calibrate_on=ordinary,
                    action_inputs=in_act if continuous else 0,
                )

    def seed_from(self, seed: int) -> None:
        """
        Give a reward model made without a seed, and not trained yet, the seed ``seed``: it is made
        again under it (its support estimator fitted again), as if made with ``seed=seed``. The
        callbacks do this with the algorithm's seed when training starts.

        :raises ValueError: the model has a seed, or has been trained
        """
        if self.seed is not None or self.n_disc_updates or self.n_rollouts:
            raise ValueError("seed_from seeds a reward model made without a seed that has not been trained.")
        self.seed, self.rng = seed, np.random.default_rng(seed)
        self._build_networks(fit=True)

    @staticmethod
    def check_settings(
        method: str = "sail-b",
        disc_kwargs: dict[str, Any] | None = None,
        red_kwargs: dict[str, Any] | None = None,
        absorbing_pairs: str = "time-limit",
        support_inputs: str = "state-action",
        absorbing_state: str = "zeros",
    ) -> None:
        """
        Refuse settings the reward model would not take, before anything is built: what the
        constructor checks besides the spaces and the demonstrations (``sb3-sail train`` checks a
        run's settings with it before the run starts). The parameters are the constructor's.

        :raises ValueError: naming the setting and what it takes
        """
        spec = get_method(method)
        if support_inputs not in SUPPORT_INPUTS:
            raise ValueError(f"Unknown support_inputs {support_inputs!r}; expected one of {', '.join(SUPPORT_INPUTS)}.")
        if red_kwargs and not spec.uses_support:
            raise ValueError(f"red_kwargs given, but {method} has no support estimator.")
        if disc_kwargs and not spec.uses_discriminator:
            raise ValueError(f"disc_kwargs given, but {method} has no discriminator.")
        if absorbing_pairs not in ABSORBING_PAIRS:
            raise ValueError(f"Unknown absorbing_pairs {absorbing_pairs!r}; expected one of {', '.join(ABSORBING_PAIRS)}.")
        check_absorbing_state(absorbing_state)
        check_keywords("disc_kwargs", disc_kwargs or {}, Discriminator)
        check_keywords("red_kwargs", red_kwargs or {}, SupportEstimator)

    @property
    def records_each_absorbing_pair(self) -> bool:
        """:return: whether the wrappers record every absorbing pair of the agent (else only an episode's first)"""
        return not (self.absorbing and self.absorbing_pairs == "once")

    @property
    def uses_discriminator(self) -> bool:
        return self.disc is not None

    @property
    def sigma(self) -> float | None:
        """:return: the support estimator's sigma (calibrated when ``"auto"``), ``None`` without RED"""
        return None if self.red is None else float(self.red.sigma)

    def inputs(self, obs: np.ndarray, acts: np.ndarray) -> np.ndarray:
        """:return: the networks' input for raw pairs, float32 of shape ``(N, obs_dim + act_dim)``"""
        o, a = pair_features(self.observation_space, self.action_space, obs, acts)
        if self.absorbing:  # the absorbing state's reward does not depend on the action
            a = np.where(is_absorbing(o)[:, None], np.float32(0.0), a)
        return np.concatenate([o, a], axis=1)

    def features(self, obs: np.ndarray, acts: np.ndarray) -> th.Tensor:
        """:return: :meth:`inputs` as a tensor"""
        return th.from_numpy(self.inputs(obs, acts))

    @th.no_grad()
    def components(self, obs: np.ndarray, acts: np.ndarray, r_red: np.ndarray | None = None) -> dict[str, np.ndarray]:
        """
        :param r_red: the support term of these pairs, if the caller kept it from :meth:`support`
            (it does not change in training), to skip the support estimator
        :return: ``reward`` and, where the method has them, ``logits`` (expert is high) and
            ``r_red``, each of shape ``(N,)``
        """
        x = self.features(obs, acts)
        logits = self.disc(x) if self.disc is not None else None
        support = None
        if self.red is not None:
            support = self.red(x[:, : self._red_dim]) if r_red is None else th.as_tensor(r_red, dtype=th.float32)
        out = {"reward": self.reward_method.torch(logits, support).numpy()}
        if logits is not None:
            out["logits"] = logits.numpy()
        if support is not None:
            out["r_red"] = support.numpy()
        return out

    @th.no_grad()
    def support(self, obs: np.ndarray, acts: np.ndarray) -> np.ndarray:
        """
        The support term ``r_red`` of raw pairs. The support estimator is fitted once, when the
        reward model is made, so a pair's ``r_red`` stays what it was: a replay buffer computes
        it once per stored pair.

        :return: ``r_red``, float32 of shape ``(N,)``
        """
        if self.red is None:
            raise ValueError(f"{self.method} has no support estimator.")
        return self.red(self.features(obs, acts)[:, : self._red_dim]).numpy()

    @th.no_grad()
    def __call__(self, obs: np.ndarray, acts: np.ndarray) -> np.ndarray:
        """
        The learned reward of raw pairs.

        :param obs: raw observations, shape ``(N, *obs_shape)``
        :param acts: actions the environment received, shape ``(N, *act_shape)``
        :return: the learned reward, float32 of shape ``(N,)``
        """
        return self.components(obs, acts)["reward"].astype(np.float32, copy=False)  # the one forward pass

    def train_discriminator(
        self, obs: np.ndarray, acts: np.ndarray, batch_size: int | None = None, epochs: int = 1
    ) -> dict[str, float]:
        """
        One discriminator update on agent pairs against expert pairs.

        :param obs: raw agent observations, shape ``(N, *obs_shape)``
        :param acts: actions the environment received, shape ``(N, *act_shape)``
        :param batch_size: agent pairs per gradient step; ``None``: all in one step
        :param epochs: passes over the agent pairs
        :return: statistics: ``disc_loss``, ``disc_acc_agent``, ``disc_acc_expert``, ``disc_entropy``,
            ``disc_nonfinite_pairs``, the agent pairs left out because they hold NaN or inf, and
            ``disc_outlier_pairs``, those left out because an observation feature exceeds
            :attr:`OUTLIER_FACTOR` times the expert's largest magnitude of it (at least 1), as a
            physics blow-up gives; with no pair left, the update is skipped
        """
        if self.disc is None:
            return {}
        if len(obs) == 0:
            raise ValueError("train_discriminator needs at least one agent pair.")
        x = self.features(obs, acts)
        # One NaN, inf or 1e30 would corrupt the running normaliser, and every reward after it, for good.
        finite = th.isfinite(x).all(dim=1)
        ordinary = finite & (x[:, : self.disc.obs_dim].abs() <= self._outlier_limit).all(dim=1)
        counts = {"disc_nonfinite_pairs": float((~finite).sum()), "disc_outlier_pairs": float((finite & ~ordinary).sum())}
        if not ordinary.any():
            return counts
        stats = self.disc.train_on(x[ordinary], self.expert_inputs, self.rng, batch_size, epochs)
        self.n_disc_updates += 1
        return {**stats, **counts}

    #: an agent observation feature beyond this many times the expert's largest magnitude of it
    #: (at least 1) is an outlier, kept out of the discriminator's update
    OUTLIER_FACTOR = 1e3

    @functools.cached_property
    def _outlier_limit(self) -> th.Tensor:  # the expert pairs are fixed: computed at the first update
        assert self.disc is not None
        expert = self.expert_inputs[:, : self.disc.obs_dim].abs().amax(dim=0)
        return self.OUTLIER_FACTOR * expert.clamp(min=1.0)

    # ------------------------------------------------------------------ persistence
    def save(self, path: str | os.PathLike) -> None:
        """Save everything needed to resume training or inspect the reward (atomically)."""
        payload = {
            "format": _FORMAT,
            "method": self.method,
            "seed": self.seed,
            "absorbing": self.absorbing,
            "max_episode_steps": self.max_episode_steps,
            "absorbing_pairs": self.absorbing_pairs,
            "absorbing_state": self.absorbing_state,
            "disc_kwargs": {k: list(v) if isinstance(v, tuple) else v for k, v in self.disc_kwargs.items()},
            "red_kwargs": {k: list(v) if isinstance(v, tuple) else v for k, v in self.red_kwargs.items()},
            "support_inputs": self.support_inputs,
            "observation_space": _space_to_dict(self.observation_space),
            "action_space": _space_to_dict(self.action_space),
            "expert": {
                "obs": th.as_tensor(self.expert_demos.obs),
                "acts": th.as_tensor(self.expert_demos.acts),
                "lengths": th.as_tensor(self.expert_demos.lengths),
                "terminal": th.as_tensor(self.expert_demos.terminal),
                "returns": None if self.expert_demos.returns is None else th.as_tensor(self.expert_demos.returns),
                # the task they were recorded on and the expert's evaluation, for the checks of a resumed run
                "metadata": json.dumps(self.expert_demos.metadata, default=str),
            },
            "red": None if self.red is None else self.red.state_dict(),
            "disc": None if self.disc is None else self.disc.state_dict(),
            "disc_optimizer": None if self.disc is None else self.disc.optimizer.state_dict(),
            "n_disc_updates": self.n_disc_updates,
            "n_rollouts": self.n_rollouts,
            "rng": self.rng.bit_generator.state,
        }
        payload[_CHECKSUM] = _checksum(payload)
        path = os.fspath(path)
        tmp = path + ".tmp"
        th.save(payload, tmp)
        os.replace(tmp, path)

    @classmethod
    def load(cls, path: str | os.PathLike) -> SAILReward:
        """Load a reward model written by :meth:`save` (with ``weights_only=True``)."""
        if not os.path.isfile(path):
            raise FileNotFoundError(f"{path}: no such reward model file.")
        try:
            payload = th.load(os.fspath(path), map_location="cpu", weights_only=True)
        except (EOFError, RuntimeError, pickle.UnpicklingError, OSError) as error:  # empty, truncated, not torch's
            raise ValueError(
                f"{path}: cannot read the reward model: the file is empty, "
                f"truncated or corrupt ({type(error).__name__}: {error})."
            ) from error
        if not isinstance(payload, dict) or payload.get("format") != _FORMAT:
            raise ValueError(f"{path} is not an sb3-sail reward model (format {_FORMAT}).")
        # files of the first versions have no checksum, those before 0.15 one of their tensors only
        if _CHECKSUM in payload:
            if payload[_CHECKSUM] != _checksum(payload):
                raise ValueError(f"{path}: the reward model does not match its checksum: the file is corrupt.")
        elif _TENSOR_CHECKSUM in payload and payload[_TENSOR_CHECKSUM] != _checksum(payload, every_field=False):
            raise ValueError(f"{path}: the reward model's weights do not match their checksum: the file is corrupt.")
        expert = payload["expert"]
        demos = Demonstrations(
            obs=expert["obs"].numpy(),
            acts=expert["acts"].numpy(),
            lengths=expert["lengths"].numpy(),
            terminal=expert["terminal"].numpy(),
            returns=None if expert.get("returns") is None else expert["returns"].numpy(),
            metadata=json.loads(expert.get("metadata", "{}")),
        )
        model = cls(
            _space_from_dict(payload["observation_space"]),
            _space_from_dict(payload["action_space"]),
            demos,
            method=payload["method"],
            disc_kwargs=payload["disc_kwargs"],
            red_kwargs=payload["red_kwargs"],
            support_inputs=payload.get("support_inputs", "state-action"),
            seed=payload["seed"],
            absorbing=payload.get("absorbing", False),
            max_episode_steps=payload.get("max_episode_steps"),
            absorbing_pairs=payload.get("absorbing_pairs", "time-limit"),
            absorbing_state=payload.get("absorbing_state", "zeros"),
            _fit=False,
        )
        if model.red is not None:
            model.red.load_state_dict(payload["red"])
        if model.disc is not None:
            model.disc.load_state_dict(payload["disc"])
            model.disc.optimizer.load_state_dict(payload["disc_optimizer"])
        model.n_disc_updates = payload["n_disc_updates"]
        model.n_rollouts = payload.get("n_rollouts", 0)
        model.rng.bit_generator.state = payload["rng"]
        return model
