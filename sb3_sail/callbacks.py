"""
The callbacks of sb3-sail, as SB3's ``common/callbacks.py``: :class:`SAILCallback` trains the
discriminator of a reward wrapper from an on-policy algorithm's rollouts,
:class:`SAILReplayCallback` trains it from an off-policy algorithm's replay buffer, and
:class:`BCRegularizer` takes behavioural-cloning steps after each policy update.
"""

from __future__ import annotations

import dataclasses
import math
import warnings
from typing import Any, Protocol

import gymnasium as gym
import numpy as np
import torch as th
from stable_baselines3.common.callbacks import BaseCallback
from stable_baselines3.common.off_policy_algorithm import OffPolicyAlgorithm
from stable_baselines3.common.on_policy_algorithm import OnPolicyAlgorithm
from stable_baselines3.common.utils import obs_as_tensor
from stable_baselines3.common.vec_env import (
    DummyVecEnv,
    SubprocVecEnv,
    VecCheckNan,
    VecEnv,
    VecEnvWrapper,
    VecExtractDictObs,
    VecFrameStack,
    VecNormalize,
    VecTransposeImage,
)

from sb3_sail.buffers import SAILReplayBuffer
from sb3_sail.collapse import CollapseMonitor, CollapseWarning
from sb3_sail.demos import Demonstrations, load_demos
from sb3_sail.pretrain import PolicyCloner, clone_at_training_start
from sb3_sail.recipe import Recipe, replay_reward_kwargs
from sb3_sail.rewards import SAILReward
from sb3_sail.sb3_internals import last_episode_starts, last_observations

__all__ = ["BCRegularizer", "RewardRecorder", "SAILCallback", "SAILReplayCallback", "WatchEvaluations", "find_reward_wrapper"]


class RolloutPairs(Protocol):
    """The pairs a reward wrapper rewarded, by rollout (:class:`~sb3_sail.envs.pairs.PairBuffer`)."""

    def __len__(self) -> int: ...
    def mark(self) -> None: ...
    def since_mark(self, segments: int = 1) -> tuple[np.ndarray, np.ndarray]: ...
    def keep_last(self, segments: int) -> None: ...
    def replace_actions(self, step_actions: np.ndarray) -> None: ...
    def take(self) -> tuple[np.ndarray, np.ndarray]: ...
    def clear(self) -> None: ...


class RewardRecorder(Protocol):
    """
    What :class:`SAILCallback` needs of a reward wrapper (:class:`~sb3_sail.SAILWrapper`,
    :class:`~sb3_sail.VecSAILWrapper`): its reward model, the pairs it rewarded, and the switches
    of its recording. The wrapper owns that state; the callback only calls these.
    """

    reward_model: SAILReward
    env_id: str | None
    sampled_from_rollouts: bool

    @property
    def clone_demos(self) -> Demonstrations: ...
    @property
    def pairs(self) -> RolloutPairs: ...
    def start_recording(self) -> None: ...
    def stop_recording(self) -> None: ...
    def defer_rewards(self) -> None: ...
    def take_deferred(self) -> tuple[np.ndarray, np.ndarray] | None: ...


def _wrappers(venv: VecEnv) -> list[object]:
    """:return: every wrapper of ``venv``, outermost first, with those of a ``DummyVecEnv``'s environments"""
    found: list[object] = []
    while isinstance(venv, VecEnvWrapper):
        found.append(venv)
        venv = venv.venv
    if isinstance(venv, DummyVecEnv):
        for env in venv.envs:
            while isinstance(env, gym.Wrapper):
                found.append(env)
                env = env.env
    return found


def _contains(venv: VecEnv, wrapper: RewardRecorder) -> bool:
    return any(found is wrapper for found in _wrappers(venv))


_SUBPROCESSES = (
    "SAILWrapper runs inside SubprocVecEnv's worker processes, where its discriminator cannot be trained. "
    "Wrap the vectorised env instead: VecSAILWrapper(SubprocVecEnv(...), demos)."
)


def _in_subprocesses(venv: VecEnv) -> bool:
    while isinstance(venv, VecEnvWrapper):
        venv = venv.venv
    return isinstance(venv, SubprocVecEnv)


def _is_recorder(wrapper: object) -> bool:
    # looked up on the class: gymnasium's wrappers forward unknown attributes to the env they wrap
    return all(callable(getattr(type(wrapper), name, None)) for name in ("start_recording", "take_deferred", "defer_rewards"))


def find_reward_wrapper(venv: VecEnv) -> RewardRecorder:
    """
    :return: the one reward wrapper (:class:`~sb3_sail.SAILWrapper`, :class:`~sb3_sail.VecSAILWrapper`)
        in ``venv``
    :raises ValueError: where there is none, or more than one
    """
    recorders = [wrapper for wrapper in _wrappers(venv) if _is_recorder(wrapper)]
    if len(recorders) == 1:
        return recorders[0]  # type: ignore[return-value]
    if recorders:
        raise ValueError(
            f"The model's environment holds {len(recorders)} reward wrappers (one SAILWrapper per environment?): "
            "wrap the VecEnv once in VecSAILWrapper, or pass the one to train, SAILCallback(wrapper)."
        )
    if _in_subprocesses(venv):
        raise ValueError(f"No reward wrapper is in reach: {_SUBPROCESSES}")
    raise ValueError(
        "The model's environment has no reward wrapper: wrap it in VecSAILWrapper(venv, demos) or "
        "SAILWrapper(env, demos) (in rl-baselines3-zoo, under vec_env_wrapper)."
    )


# VecEnv wrappers that pass each step's rewards through unchanged
_REWARD_TRANSPARENT = (VecCheckNan, VecExtractDictObs, VecFrameStack, VecTransposeImage)


def _rewards_pass_through(venv: VecEnv, wrapper: RewardRecorder) -> bool:
    """:return: whether every reward ``wrapper`` returns reaches the algorithm unchanged, one per environment step"""
    while isinstance(venv, VecEnvWrapper):
        if venv is wrapper:
            return True
        if not (isinstance(venv, _REWARD_TRANSPARENT) or (isinstance(venv, VecNormalize) and not venv.norm_reward)):
            return False
        venv = venv.venv
    return isinstance(venv, DummyVecEnv) and len(venv.envs) == 1 and venv.envs[0] is wrapper


def _make_monitor(collapse: CollapseMonitor | bool) -> CollapseMonitor | None:
    if isinstance(collapse, CollapseMonitor):
        return collapse
    if not isinstance(collapse, bool):
        raise TypeError(f"collapse must be a CollapseMonitor, True or False, got {collapse!r}.")
    return CollapseMonitor() if collapse else None


class _CollapseWatch:
    """What both callbacks do with a :class:`~sb3_sail.CollapseMonitor`: feed it, log it, warn once."""

    def __init__(self, monitor: CollapseMonitor | None) -> None:
        self.monitor = monitor
        self.returns: list[float] = []

    def start(self, reward_model: SAILReward) -> None:
        """Take the demonstrations' return and the method, where the monitor was not told them."""
        if self.monitor is None:
            return
        if self.monitor.expert_return is None:
            self.monitor.expert_return = reward_model.expert_demos.expert_return
        if self.monitor.method is None:
            self.monitor.method = reward_model.method

    def finish(self, callback: BaseCallback) -> None:
        if self.monitor is not None:
            self._say(callback, self.monitor, self.monitor.finish(callback.num_timesteps))

    @staticmethod
    def _say(callback: BaseCallback, monitor: CollapseMonitor, messages: list[str]) -> None:
        unscored = {r["message"] for r in monitor.reports if r["kind"] == "unscored"}
        for message in messages:
            # a run that cannot be scored has not collapsed: a plain UserWarning
            warnings.warn(message, UserWarning if message in unscored else CollapseWarning, stacklevel=3)
            callback.logger.log(f"sail: {message}")
        callback.logger.record("sail/collapsed", len(monitor.reported - {"unscored"}))

    def collect(self, infos: Any) -> None:
        if self.monitor is None or not infos:
            return
        for info in infos:  # Monitor sits below the reward wrapper: its episode return is the environment's
            episode = info.get("episode") if isinstance(info, dict) else None
            if episode is not None:
                self.returns.append(float(episode["r"]))

    def check(self, callback: BaseCallback, reward_mean: float | None, support_mean: float | None) -> None:
        if self.monitor is None:
            return
        returns, self.returns = self.returns, []
        messages = self.monitor.update(callback.num_timesteps, reward_mean, returns, support_mean)
        callback.logger.record("sail/reward_vs_peak", self.monitor.reward_ratio)
        self._say(callback, self.monitor, messages)


class SAILCallback(BaseCallback):
    """
    Every ``train_freq`` rollouts (the paper's ``n_G``), train the discriminator on the agent
    pairs the wrapper rewarded in the latest ``rollouts`` rollouts, against as many expert
    pairs. By default an update takes one gradient step per rollout since the previous update
    (``train_freq`` steps every ``train_freq`` policy iterations); the paper (its Algorithm 1, and
    OpenAI baselines' GAIL it ran) took one step on the latest rollout only (``rollouts=1``).

    It also applies the recipe's policy side (:class:`~sb3_sail.recipe.Recipe`, for the wrapper's
    task and method): on gymnasium's MuJoCo tasks and LunarLander, a **cloned start** when a run
    starts from nothing (the policy's mean action fitted to the demonstrations,
    :func:`~sb3_sail.pretrain_policy`) and a **pull** back to them after each policy update
    (:class:`BCRegularizer`), fading to none on MuJoCo. Pass ``clone_steps=0`` or ``pull_steps=0``
    to leave either out.

    SB3 computes returns and advantages before ``on_rollout_end``, so the updated
    discriminator rewards the *next* rollout; OpenAI baselines' GAIL, which the paper used, has
    the same one-rollout lag.

    With ``batch_rewards`` (the default), where the algorithm collects its rollouts as SB3's
    ``OnPolicyAlgorithm`` does (PPO, A2C, TRPO) and nothing between the wrapper and the
    algorithm changes rewards (``VecNormalize`` with ``norm_reward=False`` or SB3's observation
    wrappers may sit there), the wrapper's steps return 0 during a rollout and this callback
    rewards the whole rollout at its end, in one batch: it adds the learned rewards to the
    rollout buffer (which keeps SB3's bootstrap of truncated episodes) and computes the returns
    and advantages again. The rewards are those a step-by-step reward would give, with the same
    discriminator, at a fraction of the cost; other callbacks see 0 in ``locals["rewards"]``.
    Elsewhere each step is rewarded as it happens; :attr:`batches_rewards` says which applies.

    Logged under ``sail/`` (written when the algorithm dumps its logs):
    ``reward_mean`` and ``r_red_mean`` (learned reward and support estimate on the last
    rollout's pairs), and after each update ``disc_loss``, ``disc_acc_agent``,
    ``disc_acc_expert``, ``disc_entropy``, ``disc_updates``, and the agent pairs left out of it,
    ``disc_nonfinite_pairs`` (NaN or inf) and ``disc_outlier_pairs`` (beyond the expert's range).

    :param wrapper: the :class:`~sb3_sail.SAILWrapper` or :class:`~sb3_sail.VecSAILWrapper`
        whose reward is trained; it must be part of the model's environment. ``None``: the one
        reward wrapper in the model's environment, found when training starts (as in an
        rl-baselines3-zoo file, ``callback: [sb3_sail.SAILCallback]``)
    :param train_freq: rollouts between discriminator updates (paper: 3; 5 for Humanoid)
    :param batch_size: agent pairs per gradient step; ``None``: one step per rollout's worth
    :param epochs: passes over the agent pairs per update
    :param rollouts: the latest rollouts an update trains on; ``None`` (default): every rollout
        since the previous update (``train_freq`` of them, so ``train_freq`` gradient steps with
        the default ``batch_size``); 1: the paper's schedule
    :param batch_rewards: reward each rollout in one batch at its end where that is exact (see above)
    :param collapse: warn (:class:`~sb3_sail.CollapseWarning`, and a line in SB3's logger) once
        when the agent's pairs stay off the expert's support, the learned reward on them has
        faded or the environment's return has fallen after a peak, and at the end of training
        when the evaluated policy is far below the demonstrations (give it SB3's ``EvalCallback``'s
        evaluations with :class:`WatchEvaluations`), as this :class:`~sb3_sail.CollapseMonitor`
        judges them; ``True``: its defaults; ``False``: never. Logged as ``sail/reward_vs_peak``
        and ``sail/collapsed`` (how many conditions have been reported)
    :param clone_steps: Adam steps of the cloned start, taken when training starts from nothing (no
        step taken, no rollout rewarded); 0: none; ``None``: the recipe's
    :param pull_steps: cloning steps after each policy update; 0: none; ``None``: the recipe's
    :param pull_fade: environment steps over which the pull fades to none (0: it stays); ``None``: the recipe's
    :param seed: seed of the cloning minibatches; ``None``: the model's seed (0 where it has none)
    :param verbose: 1 prints each update's statistics
    """

    def __init__(
        self,
        wrapper: RewardRecorder | None = None,
        train_freq: int = 3,
        batch_size: int | None = None,
        epochs: int = 1,
        rollouts: int | None = None,
        batch_rewards: bool = True,
        collapse: CollapseMonitor | bool = True,
        clone_steps: int | None = None,
        pull_steps: int | None = None,
        pull_fade: int | None = None,
        seed: int | None = None,
        verbose: int = 0,
    ) -> None:
        super().__init__(verbose)
        for name, value in (("clone_steps", clone_steps), ("pull_steps", pull_steps), ("pull_fade", pull_fade)):
            if value is not None and (isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < 0):
                raise ValueError(f"Need {name} an integer >= 0 or None (the recipe's), got {value!r}.")
        self.clone_steps, self.pull_steps, self.pull_fade, self.seed = clone_steps, pull_steps, pull_fade, seed
        #: the pull, once training has started (``None``: none)
        self.pull: BCRegularizer | None = None
        if (
            train_freq < 1
            or epochs < 1
            or (batch_size is not None and batch_size < 1)
            or (rollouts is not None and rollouts < 1)
        ):
            raise ValueError(
                f"Need train_freq >= 1, epochs >= 1, batch_size >= 1 or None, rollouts >= 1 or None; "
                f"got {train_freq}, {epochs}, {batch_size}, {rollouts}."
            )
        self.rollouts = rollouts
        self._given = wrapper
        if wrapper is not None:
            self.wrapper: RewardRecorder = wrapper
            self.reward_model: SAILReward = wrapper.reward_model
        self.train_freq, self.batch_size, self.epochs = train_freq, batch_size, epochs
        self._rollout_size = 0
        self.batch_rewards = batch_rewards
        #: whether this training run rewards each rollout in one batch (known once training starts)
        self.batches_rewards = False
        self._watch = _CollapseWatch(_make_monitor(collapse))

    @property
    def collapse_monitor(self) -> CollapseMonitor | None:
        """:return: the monitor that judges whether the reward has collapsed (``None``: not watched)"""
        return self._watch.monitor

    def _init_callback(self) -> None:
        if isinstance(self.model, OffPolicyAlgorithm):
            raise ValueError(
                f"SAILCallback trains the discriminator on each rollout of an on-policy algorithm; "
                f"{type(self.model).__name__} is off-policy: its replay buffer would keep rewards of "
                "discriminators long gone, and each of its steps would count as a rollout. Use PPO, A2C "
                "or sb3-contrib's TRPO."
            )
        if self._given is None:
            self.wrapper = find_reward_wrapper(self.training_env)
            self.reward_model = self.wrapper.reward_model
        if _contains(self.training_env, self.wrapper):
            _seed_from_algorithm(self.reward_model, self.model)
            self._watch.start(self.reward_model)
            self._start_policy()
            self.wrapper.start_recording()
            self.batches_rewards = (
                self.batch_rewards
                and isinstance(self.model, OnPolicyAlgorithm)
                # an algorithm with its own rollout loop may not keep the locals this relies on
                and type(self.model).collect_rollouts is OnPolicyAlgorithm.collect_rollouts
                and _rewards_pass_through(self.training_env, self.wrapper)
            )
            if getattr(self.wrapper, "sampled_from_rollouts", False) and not self.batches_rewards:
                warnings.warn(
                    "The reward was to see the policy's sampled actions, which this callback takes from each rollout "
                    "where it rewards the rollout in one batch; here it cannot (see batch_rewards), so the reward sees "
                    "them clipped to the bounds. Wrap the environments in UnclippedActions below the reward wrapper instead.",
                    UserWarning,
                    stacklevel=2,
                )
            return
        if _in_subprocesses(self.training_env):
            raise ValueError(f"This {_SUBPROCESSES}")
        raise ValueError(
            "The callback's wrapper is not part of the model's environment: pass the callback of the "
            "wrapper the model trains on (model = PPO('MlpPolicy', env); model.learn(..., callback=env.callback()))."
        )

    def recipe(self) -> Recipe:
        """:return: the recipe this callback applies: the wrapper's task's, with this callback's arguments over it"""
        recipe = Recipe.for_task(getattr(self.wrapper, "env_id", None), self.reward_model.method)
        given: dict[str, Any] = {"clone_steps": self.clone_steps, "pull_steps": self.pull_steps, "pull_fade": self.pull_fade}
        return dataclasses.replace(recipe, **{name: value for name, value in given.items() if value is not None})

    def _start_policy(self) -> None:
        """The cloned start, where training starts from nothing, and the pull."""
        recipe = self.recipe()
        seed = self.seed if self.seed is not None else (self.model.seed if self.model.seed is not None else 0)
        fresh = self.model.num_timesteps == 0 and self.reward_model.n_rollouts == 0
        if recipe.clone_steps and fresh:
            loss = clone_at_training_start(self.model, self.wrapper.clone_demos, recipe.clone_steps, seed)
            self.logger.record("sail/clone_loss", loss)
            if self.verbose >= 1:
                print(f"sail: policy cloned from the demonstrations, {recipe.clone_steps} steps, loss {loss:.4f}")
        self.pull = None
        if recipe.pull_steps:  # its Adam state starts afresh in each learn(): a few steps' difference
            self.pull = BCRegularizer(
                self.wrapper.clone_demos, recipe.pull_steps, decay_steps=recipe.pull_fade or None, seed=seed
            )
            self.pull.init_callback(self.model)

    @property
    def n_rollouts(self) -> int:
        """:return: the rollouts the reward model has been trained from or scored, resumed runs included (the ``n_G`` phase)"""
        return self.reward_model.n_rollouts

    def _on_rollout_start(self) -> None:
        self.wrapper.pairs.mark()
        if self.batches_rewards:
            self.wrapper.defer_rewards()
        if self.pull is not None:
            self.pull.on_rollout_start()

    def _on_step(self) -> bool:
        self._watch.collect(self.locals.get("infos"))
        if self.pull is not None:
            self.pull.on_step()
        return True

    def _on_training_end(self) -> None:
        self.wrapper.stop_recording()
        self._watch.finish(self)

    def _reward_rollout(self) -> dict[str, np.ndarray] | None:
        """Add the rollout's learned rewards to the rollout buffer and compute its returns and advantages again."""
        deferred = self.wrapper.take_deferred()
        if deferred is None:
            return None
        obs, acts = deferred
        model = self.model
        assert isinstance(model, OnPolicyAlgorithm)
        buffer = model.rollout_buffer
        if len(obs) != buffer.rewards.size:
            raise RuntimeError(
                f"The reward wrapper served {len(obs)} pairs in a rollout of {buffer.rewards.size} steps; "
                "something steps it outside the rollout. Pass batch_rewards=False to the callback."
            )
        if getattr(self.wrapper, "sampled_from_rollouts", False):
            # the actions the policy sampled, as the buffer keeps them (SB3 clipped them for the environment)
            acts = buffer.actions.reshape(acts.shape)
            self.wrapper.pairs.replace_actions(buffer.actions)
        parts = self.reward_model.components(obs, acts)
        # Pairs come one step of every environment at a time, as the buffer's rows.
        buffer.rewards += parts["reward"].reshape(buffer.rewards.shape)
        with th.no_grad():
            last_values = model.policy.predict_values(obs_as_tensor(last_observations(model), model.device))
        buffer.compute_returns_and_advantage(last_values=last_values, dones=last_episode_starts(model))
        return parts

    def _on_rollout_end(self) -> None:
        batch = self._reward_rollout() if self.batches_rewards else None
        obs, acts = self.wrapper.pairs.since_mark()
        if len(obs) == 0:
            return
        self.reward_model.n_rollouts += 1
        self._rollout_size = len(obs)
        parts = self.reward_model.components(obs, acts) if batch is None else batch
        reward_mean = float(np.mean(parts["reward"]))
        support_mean = float(np.mean(parts["r_red"])) if "r_red" in parts else None
        self.logger.record("sail/reward_mean", reward_mean)
        if support_mean is not None:
            self.logger.record("sail/r_red_mean", support_mean)
        self._watch.check(self, reward_mean, support_mean)
        if not self.reward_model.uses_discriminator:  # red: nothing to train
            self.wrapper.pairs.clear()
            return
        if self.reward_model.n_rollouts % self.train_freq != 0:
            if self.rollouts is not None:
                self.wrapper.pairs.keep_last(self.rollouts)  # older pairs will not be used
            return
        pairs = self.wrapper.pairs
        obs, acts = pairs.take() if self.rollouts is None else pairs.since_mark(self.rollouts)
        pairs.clear()
        batch_size = self.batch_size or self._rollout_size
        stats = self.reward_model.train_discriminator(obs, acts, batch_size=batch_size, epochs=self.epochs)
        for key, value in stats.items():
            self.logger.record(f"sail/{key}", value)
        self.logger.record("sail/disc_updates", self.reward_model.n_disc_updates)
        if self.verbose >= 1:
            print(
                f"sail: discriminator update {self.reward_model.n_disc_updates}: "
                + ", ".join(f"{k}={v:.3f}" for k, v in stats.items())
            )


def _seed_from_algorithm(reward_model: SAILReward, model: Any) -> None:
    """A reward model made without a seed, not trained yet, takes the algorithm's: one seed makes the run."""
    if reward_model.seed is None and model.seed is not None and not (reward_model.n_disc_updates or reward_model.n_rollouts):
        reward_model.seed_from(int(model.seed))


class SAILReplayCallback(BaseCallback):
    """
    Attach a reward model to the algorithm's :class:`~sb3_sail.SAILReplayBuffer` and, every
    ``train_freq`` environment steps, take ``gradient_steps`` discriminator steps, each on
    ``batch_size`` pairs sampled from the replay buffer against as many expert pairs.

    The defaults are Discriminator-Actor-Critic's schedule (Kostrikov et al., 2019, and the
    ValueDICE code that re-implements it): one discriminator step per environment step, as many
    as the actor-critic's with SAC's default ``train_freq=1, gradient_steps=1``, on uniform
    samples of the whole buffer, starting with the algorithm's ``learning_starts``. DAC also
    regularised its discriminator with a gradient penalty: a reward model this callback makes from
    ``expert_demos`` has the recipe's (:func:`~sb3_sail.recipe.replay_reward_kwargs`: DAC's penalty,
    and with an absorbing buffer one absorbing pair per terminated expert trajectory, padded up to the
    environment's time limit); one made by hand has what its ``disc_kwargs`` say (the guide's
    "Off-policy" says why).

    Logged under ``sail/``: ``reward_mean`` and ``r_red_mean`` (learned reward and its support
    term on the latest sampled batch), and
    after each update ``disc_loss``, ``disc_acc_agent``, ``disc_acc_expert``, ``disc_entropy``,
    ``disc_updates``, ``disc_nonfinite_pairs`` and ``disc_outlier_pairs``. The schedule follows
    ``model.num_timesteps``, so a resumed run keeps it.

    :param reward_model: the learned reward; a method without a discriminator (``"red"``) is
        only relabelled, never trained. ``None``: made when training starts, on the model's
        spaces, from ``expert_demos``, ``method`` and ``reward_kwargs`` (what a YAML file, such
        as rl-baselines3-zoo's, can say)
    :param expert_demos: without ``reward_model``: the demonstrations (a path, ``"shipped:<name>"``,
        :class:`~sb3_sail.Demonstrations`, ...; :func:`~sb3_sail.load_demos`)
    :param method: without ``reward_model``: the reward method (default ``"sail-b"``)
    :param reward_kwargs: without ``reward_model``: more keyword arguments of :class:`~sb3_sail.SAILReward`
        (its ``seed`` is the model's unless given)
    :param train_freq: environment steps (per environment) between discriminator updates
    :param gradient_steps: discriminator steps per update
    :param batch_size: agent pairs per discriminator step, sampled from the replay buffer
    :param recent: sample the agent's pairs from the latest ``recent`` steps only; ``None``:
        the whole buffer, as DAC
    :param learning_starts: steps before the first update; ``None``: the algorithm's ``learning_starts``
    :param collapse: as :class:`SAILCallback`'s, checked every ``check_every`` environment steps
        on the reward of the latest sampled batch
    :param check_every: environment steps between the collapse monitor's checks
    :param verbose: 1 prints each update's statistics
    """

    model: OffPolicyAlgorithm

    def __init__(
        self,
        reward_model: SAILReward | None = None,
        train_freq: int = 1,
        gradient_steps: int = 1,
        batch_size: int = 256,
        recent: int | None = None,
        learning_starts: int | None = None,
        verbose: int = 0,
        expert_demos: Any = None,
        method: str | None = None,
        reward_kwargs: dict[str, Any] | None = None,
        collapse: CollapseMonitor | bool = True,
        check_every: int = 1000,
    ) -> None:
        super().__init__(verbose)
        if reward_model is None:
            if expert_demos is None:
                raise ValueError("Pass a reward_model, or expert_demos (and method, reward_kwargs) to make one.")
        elif not isinstance(reward_model, SAILReward):
            raise TypeError(f"reward_model must be a SAILReward, got {type(reward_model).__name__}.")
        elif expert_demos is not None or method is not None or reward_kwargs:
            raise ValueError(
                "expert_demos, method and reward_kwargs make a reward model: not with reward_model, which has its own."
            )
        self._reward_settings = (expert_demos, method, dict(reward_kwargs or {}))
        self._watch = _CollapseWatch(_make_monitor(collapse))
        self.check_every, self._last_check = check_every, 0
        named = (("train_freq", train_freq), ("gradient_steps", gradient_steps), ("batch_size", batch_size))
        for name, value in (*named, ("check_every", check_every)):
            if not isinstance(value, int) or value < 1:
                raise ValueError(f"{name} must be a positive integer, got {value!r}.")
        if recent is not None and recent < 1:
            raise ValueError(f"recent must be a positive integer or None, got {recent!r}.")
        if learning_starts is not None and learning_starts < 0:
            raise ValueError(f"learning_starts must be >= 0 or None, got {learning_starts!r}.")
        if reward_model is not None:
            self.reward_model: SAILReward = reward_model
        self.train_freq, self.gradient_steps, self.batch_size = train_freq, gradient_steps, batch_size
        self.recent, self.learning_starts = recent, learning_starts

    def _init_callback(self) -> None:
        if not isinstance(self.model, OffPolicyAlgorithm):
            raise ValueError(
                f"SAILReplayCallback relabels an off-policy algorithm's replay buffer; {type(self.model).__name__} "
                "is on-policy: wrap its environment in SAILWrapper / VecSAILWrapper and use their callback."
            )
        buffer = self.model.replay_buffer
        if not isinstance(buffer, SAILReplayBuffer):
            raise ValueError(
                f"{type(self.model).__name__}'s replay buffer is a {type(buffer).__name__}: make the model with "
                "replay_buffer_class=SAILReplayBuffer, so its rewards are the learned reward of each batch."
            )
        if not hasattr(self, "reward_model"):
            self.reward_model = self._make_reward_model(buffer.absorbing)
        _seed_from_algorithm(self.reward_model, self.model)
        expected = self.reward_model.observation_space.shape
        if buffer.obs_shape != expected:
            hint = " (absorbing states add one feature: wrap the env in AbsorbingIndicatorWrapper)" if buffer.absorbing else ""
            raise ValueError(
                f"The reward model was made for observations of shape {expected}, the buffer stores {buffer.obs_shape}{hint}."
            )
        if self.reward_model.action_space != self.model.action_space:
            # a rescaled or different action space would score the agent on another scale than the expert
            raise ValueError(
                f"The reward model was made for the action space {self.reward_model.action_space}, but "
                f"{type(self.model).__name__} acts in {self.model.action_space}: build the reward on the "
                "environment the algorithm trains on (after any action wrapper)."
            )
        if buffer.absorbing != self.reward_model.absorbing:
            raise ValueError(
                f"The replay buffer has absorbing={buffer.absorbing}, the reward model "
                f"absorbing={self.reward_model.absorbing}: both or neither."
            )
        if self.reward_model.absorbing and self.reward_model.absorbing_state != "zeros":
            raise ValueError(
                "The replay buffer's absorbing state is [0, ..., 0, 1] (absorbing_state='zeros', DAC's); "
                f"the reward model has absorbing_state={self.reward_model.absorbing_state!r} (on-policy only)."
            )
        buffer.reward_model = self.reward_model
        self._watch.start(self.reward_model)

    def _make_reward_model(self, absorbing: bool) -> SAILReward:
        """:return: the reward model of ``expert_demos``, ``method`` and ``reward_kwargs``, on the model's spaces"""
        expert_demos, method, given = self._reward_settings
        method = method or "sail-b"
        reward_kwargs = replay_reward_kwargs(method, given)
        reward_kwargs.setdefault("seed", self.model.seed)  # the algorithm's seed, unless one was given
        if absorbing:  # the expert's trajectories are padded up to the time limit
            reward_kwargs.setdefault("absorbing", True)
            if not reward_kwargs.get("max_episode_steps"):
                limits = [getattr(spec, "max_episode_steps", None) for spec in self.training_env.get_attr("spec")]
                if not limits or limits[0] is None:
                    raise ValueError(
                        "An absorbing replay buffer pads the expert's trajectories up to the time limit, and the "
                        "environment has none: pass reward_kwargs={'max_episode_steps': N}."
                    )
                reward_kwargs["max_episode_steps"] = int(limits[0])
        spaces = self.model.observation_space, self.model.action_space
        return SAILReward(*spaces, load_demos(expert_demos), method, **reward_kwargs)

    def _on_training_end(self) -> None:
        self._watch.finish(self)

    @property
    def _starts(self) -> int:
        return self.model.learning_starts if self.learning_starts is None else self.learning_starts

    @property
    def collapse_monitor(self) -> CollapseMonitor | None:
        """:return: the monitor that judges whether the reward has collapsed (``None``: not watched)"""
        return self._watch.monitor

    def _on_step(self) -> bool:
        buffer = self.model.replay_buffer
        assert isinstance(buffer, SAILReplayBuffer)
        self._watch.collect(self.locals.get("infos"))
        if self.num_timesteps - self._last_check >= self.check_every:
            self._last_check = self.num_timesteps
            reward_mean, support_mean = buffer.last_reward_mean, buffer.last_r_red_mean
            self._watch.check(
                self,
                reward_mean if np.isfinite(reward_mean) else None,
                support_mean if np.isfinite(support_mean) else None,
            )
        if not self.reward_model.uses_discriminator:
            return True
        steps = self.model.num_timesteps // self.model.n_envs
        # after learning_starts, as SB3 trains the actor-critic
        if steps % self.train_freq != 0 or self.model.num_timesteps <= self._starts or buffer.size() == 0:
            return True
        totals: dict[str, float] = {}
        for _ in range(self.gradient_steps):
            obs, acts = buffer.sample_pairs(self.batch_size, self.recent)
            for key, value in self.reward_model.train_discriminator(obs, acts).items():
                totals[key] = totals.get(key, 0.0) + value / self.gradient_steps
        for key, value in totals.items():
            self.logger.record(f"sail/{key}", value)
        self.logger.record("sail/disc_updates", self.reward_model.n_disc_updates)
        if np.isfinite(buffer.last_reward_mean):
            self.logger.record("sail/reward_mean", buffer.last_reward_mean)
        if np.isfinite(buffer.last_r_red_mean):
            self.logger.record("sail/r_red_mean", buffer.last_r_red_mean)
        if self.verbose >= 1:
            print(
                f"sail: discriminator update {self.reward_model.n_disc_updates}: "
                + ", ".join(f"{k}={v:.3f}" for k, v in totals.items())
            )
        return True


class WatchEvaluations(BaseCallback):
    """
    Give SB3's ``EvalCallback``'s evaluations to a SAIL callback's collapse monitor, which then
    says at the end of training whether the evaluated policy has learned the task
    (:class:`~sb3_sail.CollapseMonitor`'s end-of-training condition). Pass it as the
    ``EvalCallback``'s ``callback_after_eval``, as SB3's ``StopTrainingOnNoModelImprovement``::

        sail = env.callback()
        evaluations = EvalCallback(eval_env, callback_after_eval=WatchEvaluations(sail))
        model.learn(1_000_000, callback=[evaluations, sail])

    Where the monitor was not given a random policy's return (the score's zero), the first
    evaluation also measures it: as many episodes of uniformly random actions on the
    ``EvalCallback``'s environment, logged as ``sail/random_return``.

    :param watched: the :class:`SAILCallback` or :class:`SAILReplayCallback` (or a
        :class:`~sb3_sail.CollapseMonitor`) that takes the evaluations
    :param seed: seed of the random policy's actions
    """

    def __init__(self, watched: SAILCallback | SAILReplayCallback | CollapseMonitor, seed: int | None = 0) -> None:
        super().__init__()
        monitor = watched if isinstance(watched, CollapseMonitor) else watched.collapse_monitor
        if monitor is None:
            raise ValueError("That callback watches nothing (collapse=False): there is no monitor to give evaluations to.")
        self.monitor, self.seed = monitor, seed

    def _measure_random_return(self) -> None:
        from stable_baselines3.common.evaluation import evaluate_policy

        eval_env = self.parent.eval_env  # type: ignore[union-attr]
        space = eval_env.action_space
        space.seed(self.seed)

        class RandomPolicy:
            def predict(self, obs: Any, state: Any = None, episode_start: Any = None, deterministic: bool = False) -> Any:
                return np.stack([space.sample() for _ in range(eval_env.num_envs)]), None

        returns, _ = evaluate_policy(
            RandomPolicy(),
            eval_env,
            n_eval_episodes=self.parent.n_eval_episodes,  # type: ignore[union-attr]
            return_episode_rewards=True,
        )
        mean = float(np.mean(returns))
        self.monitor.random_return = mean
        self.logger.record("sail/random_return", mean)

    def _on_step(self) -> bool:
        mean = getattr(self.parent, "last_mean_reward", None)
        if mean is None:
            raise ValueError(
                "WatchEvaluations reads the evaluations of SB3's EvalCallback: pass it as "
                "EvalCallback(..., callback_after_eval=WatchEvaluations(sail_callback))."
            )
        if self.monitor.random_return is None:
            self._measure_random_return()
        self.monitor.evaluation(self.num_timesteps, float(mean))
        return True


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
        for name, value in (("gradient_steps", gradient_steps), ("batch_size", batch_size)):
            if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < 1:
                raise ValueError(f"Need {name} an integer >= 1, got {value!r}.")
        if isinstance(learning_rate, bool) or not isinstance(learning_rate, (int, float)) or not 0 < learning_rate < math.inf:
            raise ValueError(f"Need a finite learning_rate > 0, got {learning_rate!r}.")
        if decay_steps is not None and (
            isinstance(decay_steps, bool) or not isinstance(decay_steps, (int, float)) or not 1 <= decay_steps < math.inf
        ):
            raise ValueError(f"Need decay_steps a finite number >= 1, or None (no decay), got {decay_steps!r}.")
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
