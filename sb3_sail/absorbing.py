"""
The absorbing-state technique of Discriminator-Actor-Critic (Kostrikov et al., 2019,
https://arxiv.org/abs/1809.02925), for on-policy algorithms.

An adversarial reward that is never negative makes ending an episode the worst thing an agent
can do (survival bias). With absorbing states, a true termination does not end the episode:
the episode goes on in a virtual absorbing state until the time limit, and the discriminator
learns a reward for that state from expert trajectories that terminated, padded the same way.

- :class:`AbsorbingStateWrapper` adds an indicator feature to the observations (0 in ordinary
  states, 1 in the absorbing state, whose other features are 0) and, on a true termination
  (``terminated`` and not ``truncated``), replaces the terminal observation by the absorbing
  state and keeps the episode going there (environment reward 0, the inner environment no
  longer stepped) until ``max_episode_steps``, where it truncates.
- :func:`pad_absorbing` adds the indicator to expert demonstrations and pads every trajectory
  that terminated with absorbing pairs up to the time limit.
- ``SAILReward(..., absorbing=True)`` does that padding itself and ignores the action in the
  absorbing state (its action features are set to 0, for expert and agent alike), so the
  learned reward of the absorbing state is ``r(s_a)``.
- What the absorbing state looks like (``absorbing_state``): ``"zeros"`` (default) is
  Discriminator-Actor-Critic's single state ``[0, ..., 0, 1]``, the same whichever way an
  episode ended; ``"last"`` (not in DAC) holds the episode's last observation, the one its
  terminating action was taken in, with the indicator set, so that each way of ending is its own
  absorbing state and the learned reward can pay a landing and not a crash (LunarLander, where
  both end the episode). The demonstrations hold no observation after their last action, so
  both sides use the last one before it.
- What the reward model learns from (``absorbing_pairs``): ``"time-limit"`` (default) pads the
  expert's trajectories to the time limit and trains on every absorbing pair of the agent's
  rollouts, so both sides weigh the absorbing state by the time spent in it; ``"once"`` keeps one
  absorbing pair per terminated trajectory on both sides, as Discriminator-Actor-Critic's replay
  buffers do, so that an expert that ends early does not make the absorbing state most of its
  data. The agent's episodes run on to the time limit either way; only the discriminator's and
  the support estimate's data differ.

The time limit must be known and the environment must have terminal states: the technique
does not apply to LunarLander's ``no-terminal`` variant, which is refused.
"""

from __future__ import annotations

from typing import Any, SupportsFloat

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from sb3_sail.demos.demonstrations import Demonstrations

__all__ = [
    "ABSORBING_PAIRS",
    "ABSORBING_STATES",
    "AbsorbingIndicatorWrapper",
    "AbsorbingStateWrapper",
    "absorbing_observation",
    "absorbing_observation_space",
    "is_absorbing",
    "ordinary_observation",
    "pad_absorbing",
    "unpad_absorbing",
]

#: What the reward model learns from in the absorbing state (see the module's docstring)
ABSORBING_PAIRS = ("time-limit", "once")

#: What the absorbing state looks like (see the module's docstring)
ABSORBING_STATES = ("zeros", "last")

#: ``info`` key holding the real terminal observation when the absorbing state replaces it
TERMINAL_OBS_KEY = "terminal_observation_env"


def absorbing_observation_space(space: spaces.Space) -> spaces.Box:
    """:return: ``space`` (a flat ``Box``) with one more feature in ``[0, 1]``, the absorbing indicator"""
    if not isinstance(space, spaces.Box) or len(space.shape) != 1:
        raise ValueError(f"Absorbing states need a flat Box observation space, got {space}.")
    low = np.append(space.low, 0.0).astype(np.float32)
    high = np.append(space.high, 1.0).astype(np.float32)
    return spaces.Box(low, high, dtype=np.float32)


def ordinary_observation(obs: np.ndarray) -> np.ndarray:
    """:return: a flat observation with the absorbing indicator appended, 0 (an ordinary state), float32"""
    return np.append(np.asarray(obs, dtype=np.float32), np.float32(0.0))


def absorbing_observation(size: int) -> np.ndarray:
    """:return: the absorbing state of observations of ``size`` features, indicator included: ``[0, ..., 0, 1]``"""
    obs = np.zeros(size, dtype=np.float32)
    obs[-1] = 1.0
    return obs


def held_absorbing_observation(last_obs: np.ndarray) -> np.ndarray:
    """:return: the absorbing state of ``absorbing_state="last"``: ``last_obs`` (without the indicator) and 1"""
    return np.append(np.asarray(last_obs, dtype=np.float32), np.float32(1.0))


def check_absorbing_state(absorbing_state: str) -> None:
    """:raises ValueError: for a name not in :data:`ABSORBING_STATES`"""
    if absorbing_state not in ABSORBING_STATES:
        raise ValueError(f"Unknown absorbing_state {absorbing_state!r}; expected one of {', '.join(ABSORBING_STATES)}.")


def is_absorbing(obs: np.ndarray) -> np.ndarray:
    """:return: for observations with the indicator feature last, whether each is the absorbing state"""
    return np.asarray(obs)[..., -1] > 0.5


def _time_limit(env: gym.Env) -> int | None:
    spec = env.spec
    return spec.max_episode_steps if spec is not None else None


def _has_terminal_states(env: gym.Env) -> bool:
    while isinstance(env, gym.Wrapper):
        if getattr(type(env), "has_terminal_states", True) is False:
            return False
        env = env.env
    return True


class AbsorbingStateWrapper(gym.Wrapper):
    """
    Continue every truly terminated episode in an absorbing state until the time limit.

    Example::

        env = AbsorbingStateWrapper(gym.make("LunarLander-v2"))   # the time limit comes from the spec
        obs, _ = env.reset(seed=0)                                 # obs[-1] == 0
        # ... after a crash: obs == [0, ..., 0, 1] until step 1000, then truncated=True

    :param env: the environment, with terminal states and a time limit
    :param max_episode_steps: the time limit; default: ``env.spec.max_episode_steps``
    :param absorbing_state: ``"zeros"`` (``[0, ..., 0, 1]``, DAC's) or ``"last"`` (the last
        observation before the termination, held, with the indicator 1); see :mod:`sb3_sail.absorbing`
    """

    def __init__(self, env: gym.Env, max_episode_steps: int | None = None, absorbing_state: str = "zeros") -> None:
        check_absorbing_state(absorbing_state)
        if not _has_terminal_states(env):
            raise ValueError(
                "Absorbing states apply to environments with terminal states; this one has none "
                "(e.g. LunarLander's no-terminal variant), so every episode already runs to the time limit."
            )
        limit = max_episode_steps or _time_limit(env)
        if not limit:
            raise ValueError(
                "Absorbing states need the environment's time limit: make it with gym.make(..., max_episode_steps=N) "
                "or pass AbsorbingStateWrapper(env, max_episode_steps=N)."
            )
        super().__init__(env)
        self.observation_space = absorbing_observation_space(env.observation_space)
        self.max_episode_steps = int(limit)
        self.absorbing_state = absorbing_state
        self._absorbing_obs = absorbing_observation(self.observation_space.shape[0])
        self._last_obs: np.ndarray = np.zeros(self.observation_space.shape[0] - 1, dtype=np.float32)
        self._steps = 0
        self._absorbed = False

    def reset(self, **kwargs: Any) -> tuple[np.ndarray, dict[str, Any]]:
        obs, info = self.env.reset(**kwargs)
        self._steps, self._absorbed, self._last_obs = 0, False, obs
        return ordinary_observation(obs), info

    def step(self, action: Any) -> tuple[np.ndarray, SupportsFloat, bool, bool, dict[str, Any]]:
        self._steps += 1
        truncated_here = self._steps >= self.max_episode_steps
        if self._absorbed:
            return self._absorbing_obs.copy(), 0.0, False, truncated_here, {}
        obs, reward, terminated, truncated, info = self.env.step(action)
        truncated = truncated or truncated_here
        if terminated and not truncated:
            self._absorbed = True
            info[TERMINAL_OBS_KEY] = obs
            if self.absorbing_state == "last":
                self._absorbing_obs = held_absorbing_observation(self._last_obs)
            return self._absorbing_obs.copy(), reward, False, False, info
        self._last_obs = obs
        return ordinary_observation(obs), reward, terminated, truncated, info


class AbsorbingIndicatorWrapper(gym.ObservationWrapper):
    """
    Add the absorbing indicator (0) to every observation and nothing else: episodes end as the
    environment ends them. For off-policy algorithms, whose
    :class:`~sb3_sail.SAILReplayBuffer` (``absorbing=True``) stores each true termination as a
    transition into the absorbing state, as Discriminator-Actor-Critic does; on-policy
    algorithms need :class:`AbsorbingStateWrapper`, which plays the absorbing state out.

    :param env: the environment, with a flat ``Box`` observation space
    """

    def __init__(self, env: gym.Env) -> None:
        super().__init__(env)
        self.observation_space = absorbing_observation_space(env.observation_space)

    def observation(self, observation: Any) -> np.ndarray:
        return ordinary_observation(observation)


def pad_absorbing(
    demos: Demonstrations,
    max_episode_steps: int,
    action_space: spaces.Space,
    once: bool = False,
    absorbing_state: str = "zeros",
) -> Demonstrations:
    """
    Add the absorbing indicator (0) to every observation and pad each trajectory that
    terminated with absorbing pairs (observation ``[0, ..., 0, 1]``, or with
    ``absorbing_state="last"`` the trajectory's last observation and 1; a zero action, which the
    reward ignores) up to ``max_episode_steps`` pairs.

    :param demos: full (not subsampled) expert demonstrations without the indicator
    :param max_episode_steps: the environment's time limit
    :param action_space: the environment's action space (for the padding actions' shape and dtype)
    :param once: pad each terminated trajectory with one absorbing pair only (``absorbing_pairs="once"``)
    :param absorbing_state: ``"zeros"`` or ``"last"``, as :class:`AbsorbingStateWrapper`'s
    :return: the padded demonstrations (``terminal`` stays as recorded)
    """
    check_absorbing_state(absorbing_state)
    if demos.obs.ndim != 2:
        raise ValueError(f"Absorbing states need flat observations, got shape {demos.obs.shape[1:]}.")
    obs_parts, act_parts, lengths = [], [], []
    pad_obs = absorbing_observation(demos.obs.shape[1] + 1)[None]
    pad_act = np.zeros((1, *demos.acts.shape[1:]), dtype=demos.acts.dtype)
    if isinstance(action_space, spaces.Discrete):
        pad_act[:] = action_space.start
    for (obs, acts), length, terminal in zip(demos.trajectories(), demos.lengths, demos.terminal, strict=False):
        if length > max_episode_steps:
            raise ValueError(f"A trajectory of {length} pairs is longer than the time limit of {max_episode_steps}.")
        # A trajectory that ends at the time limit was truncated there, as in AbsorbingStateWrapper.
        room = max_episode_steps - int(length) if terminal else 0
        n_pad = min(1, room) if once else room
        held = held_absorbing_observation(obs[-1])[None] if absorbing_state == "last" else pad_obs
        obs_parts += [
            np.concatenate([obs, np.zeros((len(obs), 1), dtype=np.float32)], axis=1),
            np.repeat(held, n_pad, axis=0),
        ]
        act_parts += [acts, np.repeat(pad_act, n_pad, axis=0)]
        lengths.append(int(length) + n_pad)
    return Demonstrations(
        obs=np.concatenate(obs_parts).astype(np.float32),
        acts=np.concatenate(act_parts),
        lengths=np.asarray(lengths),
        terminal=demos.terminal.copy(),
        returns=None if demos.returns is None else demos.returns.copy(),
        metadata={
            **demos.metadata,
            "absorbing_padding": "once" if once else max_episode_steps,
            "absorbing_state": absorbing_state,
        },
    )


def unpad_absorbing(demos: Demonstrations) -> Demonstrations:
    """
    :param demos: demonstrations with the absorbing indicator last, as :func:`pad_absorbing` returns them
    :return: their ordinary pairs, without the indicator: what the expert did (``metadata`` kept)
    """
    ordinary = ~is_absorbing(demos.obs)
    starts = np.concatenate([[0], np.cumsum(demos.lengths)])
    lengths = np.add.reduceat(ordinary.astype(np.int64), starts[:-1])
    keep = lengths > 0  # a trajectory of absorbing pairs only has nothing to clone
    index = np.flatnonzero(ordinary)
    return Demonstrations(
        obs=demos.obs[index, :-1],
        acts=demos.acts[index],
        lengths=lengths[keep],
        terminal=demos.terminal[keep],
        returns=None if demos.returns is None else demos.returns[keep],
        metadata=dict(demos.metadata),
    )
