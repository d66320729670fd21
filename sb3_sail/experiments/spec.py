"""
``RunSpec``: everything that defines one run of one method on one task, as a small,
JSON/YAML-serialisable record. It is the unit of work of ``sb3-sail train`` and of the
benchmark, so another backend can execute the same specs.
"""

from __future__ import annotations

import contextvars
import dataclasses
import inspect
import json
import math
import warnings
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from sb3_sail.experiments.choices import ALL_METHODS, VARIANTS
from sb3_sail.experiments.hyperparams import OFF_POLICY, algo_class, off_policy_kwargs, task_defaults
from sb3_sail.keywords import check_keywords
from sb3_sail.recipe import EXPERT_ACTIONS, Recipe
from sb3_sail.rewards.methods import PAPER_METHODS, REWARD_METHODS
from sb3_sail.rewards.model import SAILReward

__all__ = [
    "ALL_METHODS",
    "METHOD_LABELS",
    "PAPER_RUN_METHODS",
    "RENAMED",
    "RunSpec",
    "load_yaml",
    "migrate",
    "parse_overrides",
    "uses_discriminator",
    "uses_support",
]

#: the runner's earlier names of settings that now take the plug-in's (specs and studies written before 0.15)
RENAMED = {
    "bc_init": "clone_steps",
    "bc_reg": "pull_steps",
    "bc_reg_decay": "pull_fade",
    "raw_actions": "sampled_actions",
    "demo_actions": "expert_actions",
    "disc_rollouts": "rollouts",
    "n_g": "train_freq",  # on-policy
    "disc_every": "train_freq",  # off-policy
}


def migrate(settings: dict[str, Any]) -> dict[str, Any]:
    """
    :param settings: a spec's settings, some perhaps under the names of :data:`RENAMED`
    :return: them under the current names; ``n_g`` (on-policy) and ``disc_every`` (off-policy, 1 where
        absent, as such a run ran) both become ``train_freq``, whichever schedule the algorithm has
    """
    out = {key: value for key, value in settings.items() if key not in RENAMED}
    for old, new in RENAMED.items():
        if old in settings and old not in ("n_g", "disc_every"):
            out.setdefault(new, settings[old])
    if "train_freq" not in out and ({"n_g", "disc_every"} & set(settings)):
        off_policy = out.get("algo") in OFF_POLICY
        schedule = settings.get("disc_every", 1) if off_policy else settings.get("n_g")
        if schedule is not None:
            out["train_freq"] = schedule
    return out


#: the methods the paper compares: what a benchmark without ``methods`` runs
PAPER_RUN_METHODS = ("bc", *PAPER_METHODS)
METHOD_LABELS = {"bc": "BC", **{name: method.label for name, method in REWARD_METHODS.items()}}


def uses_support(method: str) -> bool:
    """:return: whether a run of ``method`` (BC included) has a support estimator"""
    return method in REWARD_METHODS and REWARD_METHODS[method].uses_support


def uses_discriminator(method: str) -> bool:
    """:return: whether a run of ``method`` (BC included) has a discriminator"""
    return method in REWARD_METHODS and REWARD_METHODS[method].uses_discriminator


ALGOS = ("trpo", "ppo", *OFF_POLICY)
#: whether a spec made now refuses an algorithm this install lacks (:meth:`RunSpec.from_dict`'s ``installed``)
_CHECK_INSTALLED: contextvars.ContextVar[bool] = contextvars.ContextVar("check_installed", default=True)
_INT_FIELDS = (
    "seed",
    "n_trajectories",
    "subsample",
    "total_steps",
    "train_freq",
    "rollouts",
    "n_envs",
    "eval_every",
    "eval_episodes",
    "final_episodes",
    "bc_batches",
    "clone_steps",
    "pull_steps",
    "pull_fade",
)
# the integer fields that count something: at least 1 (a seed may be 0, eval_every 0 means "20 per run")
_COUNT_FIELDS = tuple(
    name
    for name in _INT_FIELDS
    if name not in ("seed", "eval_every", "clone_steps", "pull_steps", "pull_fade", "n_trajectories")
)


def task_label(task: str, variant: str) -> str:
    """:return: the task with its variant, e.g. ``LunarLander-no-terminal`` (a results.csv row's ``task`` and ``variant``)"""
    return task if variant in ("default", "") else f"{task}-{variant}"


@dataclass(frozen=True)
class RunSpec:
    """
    One run. Build it with :meth:`for_task` to get the paper's defaults for the task.

    :param task: environment id (``"LunarLander"`` resolves to the installed version)
    :param env_kwargs: keyword arguments of ``gymnasium.make`` for the task, in training and evaluation
        alike (rl-baselines3-zoo's ``env_kwargs``), e.g. ``{use_contact_forces: true}`` on ``Ant-v4``
    :param method: ``"bc"``, ``"red"``, ``"gail"``, ``"gail-b"``, ``"sail"`` or ``"sail-b"``
    :param seed: seed of the demonstrations' subsampling (unless ``demo_seed`` is set), the reward model, the environments
        and the algorithm
    :param demos: the demonstrations file
    :param n_trajectories: use the first ``n_trajectories`` trajectories of ``demos``; 0: all of them
    :param subsample: keep every ``subsample``-th pair (random offset per trajectory)
    :param demo_seed: seed of those offsets, to hold the demonstrations fixed while ``seed``
        varies (or the other way round); ``None``: ``seed``
    :param total_steps: environment steps of the learner
    :param gamma: discount factor
    :param disc_lr: the discriminator's learning rate (the paper's ``l_D``)
    :param train_freq: on-policy, policy iterations per discriminator update (the paper's ``n_G``,
        :class:`~sb3_sail.SAILCallback`'s ``train_freq``); off-policy, environment steps between
        discriminator steps (:class:`~sb3_sail.SAILReplayCallback`'s ``train_freq``; :meth:`for_task`
        gives them 1, DAC's)
    :param rollouts: on-policy: the latest rollouts each discriminator update trains on, one gradient
        step per rollout: ``train_freq``, all of them (:meth:`for_task`'s default); 1 as the paper
        (OpenAI baselines' GAIL), a discriminator ``train_freq`` times slower
        (:class:`~sb3_sail.SAILReplayCallback`'s ``train_freq``); 1: DAC's schedule, one per
        environment step. On-policy, ``train_freq`` and ``rollouts`` set the schedule
    :param normalize: normalise the policy's observations (``VecNormalize``, reward untouched)
    :param algo: ``"trpo"`` (sb3-contrib, the paper's settings), ``"ppo"`` (SB3 defaults), or
        off-policy ``"sac"``, ``"td3"``, ``"crossq"`` (sb3-contrib >= 2.6), or SBX's ``"sbx-sac"``,
        ``"sbx-tqc"``, ``"sbx-crossq"`` (``pip install sbx-rl``) (rl-zoo's MuJoCo settings, rewards relabelled at
        sampling time by :class:`~sb3_sail.SAILReplayBuffer`, the discriminator trained by
        :class:`~sb3_sail.SAILReplayCallback` with DAC's schedule; :meth:`for_task` gives them
        one environment, no observation normalisation and no cloned start)
    :param n_envs: environments stepped together (``DummyVecEnv``); TRPO's batch stays 1024
    :param algo_kwargs: more keyword arguments of the algorithm (override the paper's)
    :param reward_kwargs: more keyword arguments of :class:`~sb3_sail.SAILReward`
        (``red_kwargs``, ``disc_kwargs``)
    :param eval_every: environment steps between evaluations (the training curve)
    :param eval_episodes: deterministic episodes per evaluation
    :param final_episodes: deterministic episodes of the final and best policies at the end
    :param bc_batches: gradient steps of BC (batches of 32)
    :param clone_steps: gradient steps of behavioural cloning of the policy's mean action before
        adversarial training (:func:`~sb3_sail.pretrain.pretrain_policy`); 0: none, as the paper.
        :meth:`for_task` gives adversarial methods 1000; the field's own default, 0, is what a
        spec written without the field ran with
    :param pull_steps: gradient steps of behavioural cloning after each policy update
        (:class:`~sb3_sail.BCRegularizer`, its defaults otherwise); 0: none. :meth:`for_task` gives
        runs with a cloned start on the MuJoCo tasks 10; the field's own default is 0
    :param pull_fade: environment steps over which ``pull_steps``'s learning rate falls linearly
        to 0 (``BCRegularizer``'s ``decay_steps``); 0: it stays. :meth:`for_task` gives 200,000
        where it gives ``pull_steps``
    :param variant: LunarLander's terminal variant to train on: ``"default"``, ``"no-terminal"``
        or ``"goal-terminal"`` (:mod:`sb3_sail.experiments.lunar_lander`); evaluation always uses the default
    :param absorbing: use absorbing states (:mod:`sb3_sail.absorbing`); not with BC or no-terminal
    :param sampled_actions: the reward model sees the policy's sampled Box actions before they are
        clipped to the action space (:class:`~sb3_sail.UnclippedActions`), as
        the paper's OpenAI baselines code did; the environment still gets them clipped, and
        evaluations are unchanged. :meth:`for_task` turns it on for on-policy runs of the methods
        with a support term (RED, SAIL, SAIL-b) on the MuJoCo tasks; the field's own default, off,
        is what a spec written without the field ran with
    :param expert_actions: with ``sampled_actions``, the expert's actions the reward sees (and the
        cloned start learns): ``"executed"``, clipped to the bounds, as the environment ran them
        (:meth:`for_task`'s default), or ``"recorded"``, as the file holds them, which may lie
        beyond the bounds (the paper's code; the field's own default, what a spec written without
        the field ran with). Without ``sampled_actions`` the reward clips both sides anyway
    :param crash_flag: append LunarLander's crash indicator to the observations
        (:class:`~sb3_sail.experiments.lunar_lander.CrashFlag`), in training and evaluation alike; the
        demonstrations get 0 (they precede any crash)
    """

    task: str
    method: str
    env_kwargs: dict[str, Any] = field(default_factory=dict)
    seed: int = 0
    demos: str = ""
    n_trajectories: int = 4
    subsample: int = 20
    demo_seed: int | None = None
    total_steps: int = 1_000_000
    gamma: float = 0.99
    disc_lr: float = 3e-4
    train_freq: int = 3
    rollouts: int = 3
    normalize: bool = True
    algo: str = "trpo"
    n_envs: int = 8
    algo_kwargs: dict[str, Any] = field(default_factory=dict)
    reward_kwargs: dict[str, Any] = field(default_factory=dict)
    eval_every: int = 0
    eval_episodes: int = 5
    final_episodes: int = 50
    bc_batches: int = 10_000
    clone_steps: int = 0
    pull_steps: int = 0
    pull_fade: int = 0
    variant: str = "default"
    absorbing: bool = False
    crash_flag: bool = False
    sampled_actions: bool = False
    expert_actions: str = "recorded"

    def __post_init__(self) -> None:
        for name in _INT_FIELDS:  # 2e5 from YAML or the command line is a float
            value = getattr(self, name)
            if isinstance(value, float) and value.is_integer():
                object.__setattr__(self, name, int(value))
            elif not isinstance(value, int) or isinstance(value, bool):
                raise ValueError(f"{name} must be an integer, got {value!r}.")
        demo_seed: Any = self.demo_seed  # whatever a YAML file or the command line gave
        if demo_seed is not None and (not isinstance(demo_seed, int) or isinstance(demo_seed, bool)):
            if isinstance(demo_seed, float) and demo_seed.is_integer():
                object.__setattr__(self, "demo_seed", int(demo_seed))
            else:
                raise ValueError(f"demo_seed must be an integer or null, got {demo_seed!r}.")
        if self.seed < 0 or (self.demo_seed is not None and self.demo_seed < 0):
            name = "seed" if self.seed < 0 else "demo_seed"
            raise ValueError(f"{name} must be >= 0 (numpy's and torch's seeds are), got {getattr(self, name)}.")
        for name in ("gamma", "disc_lr"):
            value = getattr(self, name)
            if not isinstance(value, (int, float)) or isinstance(value, bool) or not math.isfinite(value):
                raise ValueError(f"{name} must be a number, got {value!r}.")
        if not 0 < self.gamma <= 1:
            raise ValueError(f"gamma must be in (0, 1], got {self.gamma}.")
        if self.disc_lr <= 0:
            raise ValueError(f"disc_lr must be > 0, got {self.disc_lr}.")
        for name in ("normalize", "absorbing", "crash_flag", "sampled_actions"):
            if not isinstance(getattr(self, name), bool):
                raise ValueError(f"{name} must be true or false, got {getattr(self, name)!r}.")
        for name in ("task", "method", "demos", "algo", "variant", "expert_actions"):
            if not isinstance(getattr(self, name), str):
                raise ValueError(f"{name} must be a string, got {getattr(self, name)!r}.")
        for name in ("algo_kwargs", "reward_kwargs", "env_kwargs"):
            if not isinstance(getattr(self, name), dict):
                raise ValueError(f"{name} must be a mapping, e.g. {name}={{key: value}}, got {getattr(self, name)!r}.")
        if self.method not in ALL_METHODS:
            raise ValueError(f"Unknown method {self.method!r}; expected one of {', '.join(ALL_METHODS)}.")
        # the reward model's own checks (SAILReward.check_settings), on the settings a spec can give it
        known_reward = [name for name in inspect.signature(SAILReward.check_settings).parameters if name != "method"]
        unknown_reward = set(self.reward_kwargs) - set(known_reward)
        if unknown_reward:
            raise ValueError(
                f"reward_kwargs: unknown key(s) {', '.join(sorted(unknown_reward))}; expected {', '.join(known_reward)}."
            )
        if self.algo not in ALGOS:
            raise ValueError(f"Unknown algo {self.algo!r}; expected one of {', '.join(ALGOS)}.")
        # refuses, saying what to install, an algorithm this install lacks (not for a finished run's spec)
        if _CHECK_INSTALLED.get():
            check_keywords("algo_kwargs", self.algo_kwargs, algo_class(self.algo))
        if self.method == "bc":  # a grid's reward settings are every method's: BC ignores those it may
            networks = [name for name in ("red_kwargs", "disc_kwargs") if self.reward_kwargs.get(name)]
            if networks:
                raise ValueError(f"reward_kwargs: {networks[0]} given, but bc has no learned reward.")
        else:
            try:
                SAILReward.check_settings(self.method, **self.reward_kwargs)
            except ValueError as error:
                raise ValueError(f"reward_kwargs: {error}") from None
        for name in _COUNT_FIELDS:
            if getattr(self, name) < 1:
                raise ValueError(f"{name} must be >= 1, got {getattr(self, name)}.")
        if self.rollouts > self.train_freq and not self.off_policy:
            raise ValueError(
                f"rollouts ({self.rollouts}) cannot exceed train_freq "
                f"({self.train_freq}): an update sees the rollouts since the last one."
            )
        if self.clone_steps < 0:
            raise ValueError(f"clone_steps must be >= 0 (0: no behavioural-cloning initialisation), got {self.clone_steps}.")
        if self.off_policy and (self.clone_steps or self.method == "bc"):
            raise ValueError(
                f"{self.algo} runs train a learned reward from scratch: no clone_steps, and BC is its own method (algo trpo)."
            )
        if self.pull_steps < 0:
            raise ValueError(f"pull_steps must be >= 0 (0: no cloning steps after the policy updates), got {self.pull_steps}.")
        if self.pull_steps and (self.off_policy or self.method == "bc"):
            raise ValueError(
                "pull_steps pulls an on-policy adversarial run's policy to the demonstrations: not BC or off-policy."
            )
        if self.pull_fade < 0 or (self.pull_fade and not self.pull_steps):
            raise ValueError(
                f"pull_fade must be >= 0 and needs pull_steps > 0 (0: the pull does not fade), "
                f"got pull_fade={self.pull_fade} with pull_steps={self.pull_steps}."
            )
        if self.clone_steps and self.method == "bc":
            raise ValueError("clone_steps initialises an adversarial run's policy; BC itself has bc_batches.")
        if self.n_trajectories < 0:
            raise ValueError(f"n_trajectories must be >= 0 (0: every trajectory of the file), got {self.n_trajectories}.")
        if self.eval_every < 0:
            raise ValueError(f"eval_every must be >= 0 (0: every total_steps / 20 steps), got {self.eval_every}.")
        if not self.demos:
            raise ValueError(f"No demonstrations file for {self.task!r}: set demos (a .npz path).")
        if self.variant not in VARIANTS:
            raise ValueError(f"Unknown variant {self.variant!r}; expected one of {', '.join(VARIANTS)}.")
        if self.variant != "default" and not self.task.startswith("LunarLander"):
            raise ValueError(f"The {self.variant} variant is LunarLander's; {self.task} has only the default.")
        if self.crash_flag and not self.task.startswith("LunarLander"):
            raise ValueError(f"crash_flag is LunarLander's crash indicator; {self.task} has none.")
        if self.sampled_actions and (self.method == "bc" or self.off_policy):
            raise ValueError(
                "sampled_actions gives an on-policy learned reward the actions as sampled; "
                f"{'BC has no learned reward' if self.method == 'bc' else self.algo + ' squashes its actions to the bounds'}."
            )
        if self.expert_actions not in EXPERT_ACTIONS:
            raise ValueError(f"expert_actions must be one of {', '.join(EXPERT_ACTIONS)}, got {self.expert_actions!r}.")
        if self.absorbing and (self.method == "bc" or self.variant == "no-terminal"):
            raise ValueError(
                "Absorbing states apply to learned rewards on environments with terminal states: "
                f"not to {'BC' if self.method == 'bc' else 'the no-terminal variant'}."
            )
        if "absorbing_state" in self.reward_kwargs:
            if not self.absorbing:
                raise ValueError("reward_kwargs: absorbing_state given, but the run has no absorbing states (absorbing).")
            if self.off_policy and self.reward_kwargs["absorbing_state"] != "zeros":
                raise ValueError(f"{self.algo}'s replay buffer stores DAC's absorbing state: absorbing_state 'zeros' only.")

    def check_budget(self) -> None:
        """
        Refuse, before a run starts, an off-policy run too short to pass its random steps (a spec
        that is only read, of a run made before, is not checked).

        :raises ValueError: naming the steps, ``learning_starts`` and the fix
        """
        if not self.off_policy:
            return
        starts = self.algo_kwargs.get("learning_starts", off_policy_kwargs(self.algo, self.total_steps)["learning_starts"])
        if self.total_steps <= starts:
            raise ValueError(
                f"total_steps={self.total_steps:,} does not pass {self.algo}'s learning_starts={starts:,}: the run "
                "would make no policy or discriminator update. Give more steps, or fewer random ones first "
                "(--set 'algo_kwargs={learning_starts: N}')."
            )

    @classmethod
    def for_task(cls, task: str, method: str, seed: int = 0, **overrides: Any) -> RunSpec:
        """
        :return: a spec with the paper's defaults for ``task`` (:mod:`sb3_sail.experiments.hyperparams`), then
            ``overrides``
        """
        for old in sorted(set(overrides) & set(RENAMED)):  # one line each, naming the new name
            warnings.warn(f"{old} is now {RENAMED[old]}, the plug-in's name: set {RENAMED[old]}.", UserWarning, stacklevel=2)
        overrides = migrate(overrides)
        unknown = set(overrides) - {f.name for f in dataclasses.fields(cls)}
        if unknown:
            raise ValueError(
                f"Unknown setting(s) {', '.join(sorted(unknown))}; known: "
                f"{', '.join(f.name for f in dataclasses.fields(cls))}."
            )
        # The task's settings (the paper's, or those for a task it has none for), then the plug-in's
        # recipe for the task, method and algorithm: the cloned start, the pull, the actions the reward sees.
        defaults = task_defaults(task)
        off_policy = overrides.get("algo") in OFF_POLICY
        recipe = Recipe.for_task(task, method, on_policy=not off_policy)
        defaults["clone_steps"] = recipe.clone_steps
        pulled = overrides.get("clone_steps", recipe.clone_steps) > 0 and recipe.pull_steps > 0
        defaults["pull_steps"] = recipe.pull_steps if pulled else 0
        defaults["pull_fade"] = recipe.pull_fade if pulled and overrides.get("pull_steps", recipe.pull_steps) > 0 else 0
        defaults["sampled_actions"] = recipe.sampled_actions
        defaults["expert_actions"] = recipe.expert_actions
        if off_policy:  # DAC's setting: one environment, raw observations, a discriminator step every step
            defaults.update(n_envs=1, normalize=False, train_freq=1)
        # on-policy, the discriminator trains on every rollout since its last update
        defaults["rollouts"] = overrides.get("train_freq", defaults.get("train_freq", 3))
        return cls(task=task, method=method, seed=seed, **{**defaults, **overrides})

    @property
    def off_policy(self) -> bool:
        """:return: whether the algorithm is off-policy (rewards relabelled in its replay buffer)"""
        return self.algo in OFF_POLICY

    @property
    def subsample_seed(self) -> int:
        """:return: the seed of the demonstrations' subsample offsets"""
        return self.seed if self.demo_seed is None else self.demo_seed

    @property
    def eval_interval(self) -> int:
        """:return: steps between evaluations (``eval_every``, or 20 evaluations per run)"""
        return self.eval_every or max(self.total_steps // 20, 1)

    @property
    def task_label(self) -> str:
        """:return: the task with its variant, e.g. ``LunarLander-no-terminal``"""
        return task_label(self.task, self.variant)

    @property
    def method_label(self) -> str:
        """:return: the method, ``+as`` with absorbing states, e.g. ``sail-b+as``"""
        return self.method + ("+as" if self.absorbing else "")

    @property
    def name(self) -> str:
        """
        :return: ``task_label/method_label/seed_N``, the run's folder in a benchmark, with the algorithm
            after the method where it is not TRPO (``Hopper-v4/sail-b-sac/seed_0``), so runs of two
            algorithms never share a folder
        """
        algo = "" if self.algo == "trpo" else f"-{self.algo}"
        return f"{self.task_label}/{self.method_label}{algo}/seed_{self.seed}"

    def to_dict(self) -> dict[str, Any]:
        """:return: the fields as JSON would give them back (tuples become lists), so specs compare after a round trip"""
        return json.loads(json.dumps(dataclasses.asdict(self)))

    @classmethod
    def from_dict(cls, data: dict[str, Any], installed: bool = True) -> RunSpec:
        """
        :param data: :meth:`to_dict`'s mapping (or an earlier version's: :func:`migrate`)
        :param installed: refuse an algorithm this install lacks; ``False`` for a finished run's
            spec read to report it (an SBX run reported where SBX is not installed)
        :return: the spec; a ``ValueError`` for anything else
        """
        if not isinstance(data, dict):
            raise ValueError(f"A run spec is a mapping of settings, got {type(data).__name__}.")
        data = migrate(data)  # a spec written under the runner's earlier names
        fields = {f.name for f in dataclasses.fields(cls)}
        unknown, missing = sorted(set(data) - fields), sorted({"task", "method"} - set(data))
        if unknown or missing:
            raise ValueError(f"Not a run spec: unknown setting(s) {unknown}, missing {missing}.")
        token = _CHECK_INSTALLED.set(installed)
        try:
            return cls(**data)
        finally:
            _CHECK_INSTALLED.reset(token)


def parse_overrides(items: list[str]) -> dict[str, Any]:
    """
    Parse ``key=value`` settings from the command line; values are read as YAML
    (``normalize=false``, ``algo_kwargs={target_kl: 0.02}``), and ``1e-4`` or ``2e5``, which YAML
    1.1 reads as strings, as numbers.
    """
    out: dict[str, Any] = {}
    for item in items:
        key, sep, value = item.partition("=")
        if not sep or not key:
            raise ValueError(f"Expected key=value, got {item!r}.")
        out[key.strip().replace("-", "_")] = _number_or_text(yaml.safe_load(value))
    return out


def load_yaml(path: str | Path) -> dict[str, Any]:
    """:return: the settings of a YAML file (a mapping of :class:`RunSpec` fields)"""
    if not Path(path).is_file():
        raise FileNotFoundError(f"{path}: no such settings file.")
    try:
        data = yaml.safe_load(Path(path).read_text()) or {}
    except yaml.YAMLError as error:
        raise ValueError(f"{path}: not valid YAML: {' '.join(str(error).split())}") from error
    if not isinstance(data, dict):
        raise ValueError(f"{path} must hold a mapping of settings, got {type(data).__name__}.")
    # YAML 1.1 reads 2e5 and 1e-4 as strings: numbers, as on the command line
    return {key: _number_or_text(value) for key, value in data.items()}


def _number_or_text(value: Any) -> Any:
    """``value`` with every string that reads as a number a number, in nested mappings and lists too"""
    if isinstance(value, dict):  # reward_kwargs={disc_kwargs: {learning_rate: 1e-4}}
        return {key: _number_or_text(inner) for key, inner in value.items()}
    if isinstance(value, list):
        return [_number_or_text(inner) for inner in value]
    if isinstance(value, str):
        try:
            return float(value)
        except ValueError:
            return value
    return value
