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
from sb3_sail.recipe import Recipe
from sb3_sail.rewards.methods import PAPER_METHODS, REWARD_METHODS
from sb3_sail.rewards.model import SAILReward

__all__ = [
    "ALL_METHODS",
    "METHOD_LABELS",
    "NO_RECIPE",
    "PAPER_RUN_METHODS",
    "RENAMED",
    "SETTINGS",
    "AlgoSpec",
    "DemoSpec",
    "RewardSpec",
    "RunSettings",
    "RunSpec",
    "TaskSpec",
    "load_yaml",
    "migrate",
    "parse_overrides",
    "run_settings",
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
class TaskSpec:
    """
    The task a run trains on (``task``, ``env_kwargs``, ``variant``, ``crash_flag`` in the settings).

    :param id: environment id (``"LunarLander"`` resolves to the installed version)
    :param env_kwargs: keyword arguments of ``gymnasium.make`` for the task, in training and evaluation
        alike (rl-baselines3-zoo's ``env_kwargs``), e.g. ``{use_contact_forces: true}`` on ``Ant-v4``
    :param variant: LunarLander's terminal variant to train on: ``"default"``, ``"no-terminal"``
        or ``"goal-terminal"`` (:mod:`sb3_sail.experiments.lunar_lander`); evaluation always uses the default
    :param crash_flag: append LunarLander's crash indicator to the observations
        (:class:`~sb3_sail.experiments.lunar_lander.CrashFlag`), in training and evaluation alike; the
        demonstrations get 0 (they precede any crash)
    """

    id: str
    env_kwargs: dict[str, Any] = field(default_factory=dict)
    variant: str = "default"
    crash_flag: bool = False


@dataclass(frozen=True)
class DemoSpec:
    """
    The demonstrations a run learns from (``demos``, ``n_trajectories``, ``subsample``, ``demo_seed``).

    :param path: the demonstrations file (or ``shipped:<name>``)
    :param n_trajectories: use the first ``n_trajectories`` trajectories of the file; 0: all of them
    :param subsample: keep every ``subsample``-th pair (random offset per trajectory)
    :param seed: seed of those offsets, to hold the demonstrations fixed while the run's seed
        varies (or the other way round); ``None``: the run's seed
    """

    path: str = ""
    n_trajectories: int = 4
    subsample: int = 20
    seed: int | None = None


@dataclass(frozen=True)
class AlgoSpec:
    """
    The learner (``algo``, ``algo_kwargs``, ``n_envs``, ``normalize``, ``gamma``, ``bc_batches``).

    :param name: ``"trpo"`` (sb3-contrib, the paper's settings), ``"ppo"`` (SB3 defaults), or
        off-policy ``"sac"``, ``"td3"``, ``"crossq"`` (sb3-contrib >= 2.6), or SBX's ``"sbx-sac"``,
        ``"sbx-tqc"``, ``"sbx-crossq"`` (``pip install sbx-rl``) (rl-zoo's MuJoCo settings, rewards
        relabelled at sampling time by :class:`~sb3_sail.SAILReplayBuffer`, the discriminator trained by
        :class:`~sb3_sail.SAILReplayCallback`; :meth:`RunSpec.for_task` gives them one environment and
        no observation normalisation)
    :param kwargs: more keyword arguments of the algorithm (override the paper's)
    :param n_envs: environments stepped together (``DummyVecEnv``); TRPO's batch stays 1024
    :param normalize: normalise the policy's observations (``VecNormalize``, reward untouched)
    :param gamma: discount factor
    :param bc_batches: gradient steps of the BC method (batches of 32)
    """

    name: str = "trpo"
    kwargs: dict[str, Any] = field(default_factory=dict)
    n_envs: int = 8
    normalize: bool = True
    gamma: float = 0.99
    bc_batches: int = 10_000


@dataclass(frozen=True)
class RewardSpec:
    """
    The learned reward and its schedule (``reward_kwargs``, ``disc_lr``, ``train_freq``, ``rollouts``, ``absorbing``).

    :param kwargs: more keyword arguments of :class:`~sb3_sail.SAILReward` (``red_kwargs``, ``disc_kwargs``, ...)
    :param disc_lr: the discriminator's learning rate (the paper's ``l_D``)
    :param train_freq: on-policy, policy iterations per discriminator update (the paper's ``n_G``,
        :class:`~sb3_sail.SAILCallback`'s ``train_freq``); off-policy, environment steps between
        discriminator steps (:class:`~sb3_sail.SAILReplayCallback`'s; :meth:`RunSpec.for_task` gives 1, DAC's)
    :param rollouts: on-policy, the latest rollouts each discriminator update trains on, one gradient
        step per rollout (:meth:`RunSpec.for_task`: ``train_freq``, all of them; 1 as the paper)
    :param absorbing: use absorbing states (:mod:`sb3_sail.absorbing`); not with BC or no-terminal
    """

    kwargs: dict[str, Any] = field(default_factory=dict)
    disc_lr: float = 3e-4
    train_freq: int = 3
    rollouts: int = 3
    absorbing: bool = False


@dataclass(frozen=True)
class RunSettings:
    """
    How long a run trains and how it is evaluated (``total_steps``, ``eval_every``, ``eval_episodes``, ``final_episodes``).

    :param total_steps: environment steps of the learner
    :param eval_every: environment steps between evaluations (the training curve); 0: 20 per run
    :param eval_episodes: deterministic episodes per evaluation
    :param final_episodes: deterministic episodes of the final and best policies at the end
    """

    total_steps: int = 1_000_000
    eval_every: int = 0
    eval_episodes: int = 5
    final_episodes: int = 50


#: what a run does beyond the paper where a spec says nothing (nothing): what a spec written before
#: the recipe ran with, and :meth:`RunSpec.for_task`'s starting point before the recipe's own
NO_RECIPE = Recipe(clone_steps=0, pull_steps=0, pull_fade=0, sampled_actions=False, expert_actions="recorded")

_GROUPS: dict[str, type] = {
    "task": TaskSpec,
    "demos": DemoSpec,
    "algo": AlgoSpec,
    "reward": RewardSpec,
    "recipe": Recipe,
    "run": RunSettings,
}
#: every setting of a run by its one name (``--set``, a YAML config, :meth:`RunSpec.for_task`'s
#: overrides), with the group and field that hold it; ``None``: the spec's own field
SETTINGS: dict[str, tuple[str | None, str]] = {
    "task": ("task", "id"),
    "env_kwargs": ("task", "env_kwargs"),
    "variant": ("task", "variant"),
    "crash_flag": ("task", "crash_flag"),
    "method": (None, "method"),
    "seed": (None, "seed"),
    "demos": ("demos", "path"),
    "n_trajectories": ("demos", "n_trajectories"),
    "subsample": ("demos", "subsample"),
    "demo_seed": ("demos", "seed"),
    "algo": ("algo", "name"),
    "algo_kwargs": ("algo", "kwargs"),
    "n_envs": ("algo", "n_envs"),
    "normalize": ("algo", "normalize"),
    "gamma": ("algo", "gamma"),
    "bc_batches": ("algo", "bc_batches"),
    "reward_kwargs": ("reward", "kwargs"),
    "disc_lr": ("reward", "disc_lr"),
    "train_freq": ("reward", "train_freq"),
    "rollouts": ("reward", "rollouts"),
    "absorbing": ("reward", "absorbing"),
    **{f.name: ("recipe", f.name) for f in dataclasses.fields(Recipe)},
    "total_steps": ("run", "total_steps"),
    "eval_every": ("run", "eval_every"),
    "eval_episodes": ("run", "eval_episodes"),
    "final_episodes": ("run", "final_episodes"),
}


@dataclass(frozen=True)
class RunSpec:
    """
    One run, in groups: the task, the method and seed, the demonstrations, the algorithm, the
    reward, the recipe (:class:`~sb3_sail.Recipe`) and the run's length and evaluations. Build it
    with :meth:`for_task`, which gives the paper's settings for the task and the recipe's for the
    task, method and algorithm, under the settings' names (:data:`SETTINGS`: ``total_steps``,
    ``clone_steps``, ...), the names ``--set`` takes; :meth:`settings` gives them back.

    :param task: the task (:class:`TaskSpec`)
    :param method: ``"bc"``, ``"red"``, ``"gail"``, ``"gail-b"``, ``"sail"`` or ``"sail-b"`` (or the signed ``-s``)
    :param seed: seed of the demonstrations' subsampling (unless ``demos.seed`` is set), the reward
        model, the environments and the algorithm
    :param demos: the demonstrations (:class:`DemoSpec`)
    :param algo: the learner (:class:`AlgoSpec`)
    :param reward: the learned reward (:class:`RewardSpec`)
    :param recipe: what the run does beyond the paper (:class:`~sb3_sail.Recipe`); the field's own
        default, :data:`NO_RECIPE`, is what a spec written before the recipe ran with. The
        gradient penalty applies where the method has a discriminator, under ``reward_kwargs``'
        ``disc_kwargs``; ``sampled_actions`` needs an on-policy run of a learned reward
    :param run: the run's length and evaluations (:class:`RunSettings`)
    """

    task: TaskSpec
    method: str
    seed: int = 0
    demos: DemoSpec = field(default_factory=DemoSpec)
    algo: AlgoSpec = field(default_factory=AlgoSpec)
    reward: RewardSpec = field(default_factory=RewardSpec)
    recipe: Recipe = NO_RECIPE
    run: RunSettings = field(default_factory=RunSettings)

    def __post_init__(self) -> None:
        for part, cls in _GROUPS.items():
            if not isinstance(getattr(self, part), cls):
                raise ValueError(f"{part} must be a {cls.__name__}, got {getattr(self, part)!r}.")
        for name in _INT_FIELDS:  # 2e5 from YAML or the command line is a float
            group, attr = SETTINGS[name]
            holder = self if group is None else getattr(self, group)
            value = getattr(holder, attr)
            if isinstance(value, float) and value.is_integer():
                object.__setattr__(holder, attr, int(value))
            elif not isinstance(value, int) or isinstance(value, bool):
                raise ValueError(f"{name} must be an integer, got {value!r}.")
        self._check(self.settings())

    def settings(self) -> dict[str, Any]:
        """:return: every setting under its name in :data:`SETTINGS`, e.g. ``{"task": "Hopper-v4", "total_steps": ...}``"""
        return {
            name: getattr(self if group is None else getattr(self, group), attr) for name, (group, attr) in SETTINGS.items()
        }

    @classmethod
    def from_settings(cls, settings: dict[str, Any]) -> RunSpec:
        """
        :param settings: settings by their names in :data:`SETTINGS` (``task`` and ``method`` at least);
            the others take their groups' defaults
        :return: the spec; a ``ValueError`` for an unknown or missing setting, or a bad value
        """
        unknown, missing = sorted(set(settings) - set(SETTINGS)), sorted({"task", "method"} - set(settings))
        if unknown or missing:
            known = ", ".join(SETTINGS)
            raise ValueError(f"Unknown setting(s) {', '.join(unknown)}; known: {known}." if unknown else f"Missing {missing}.")
        grouped: dict[str, dict[str, Any]] = {group: {} for group in _GROUPS}
        top: dict[str, Any] = {}
        for name, value in settings.items():
            group, attr = SETTINGS[name]
            if name in _INT_FIELDS and isinstance(value, float) and value.is_integer():
                value = int(value)  # 2e5 from YAML or the command line
            (top if group is None else grouped[group])[attr] = value
        recipe = dataclasses.replace(NO_RECIPE, **grouped.pop("recipe"))
        parts = {group: _GROUPS[group](**values) for group, values in grouped.items()}
        return cls(**parts, **top, recipe=recipe)

    def with_settings(self, **settings: Any) -> RunSpec:
        """:return: this spec with ``settings`` (by their names in :data:`SETTINGS`) changed"""
        return self.from_settings({**self.settings(), **migrate(settings)})

    def _check(self, s: dict[str, Any]) -> None:
        """Refuse settings that do not make a run, naming them as :data:`SETTINGS` does."""
        demo_seed: Any = s["demo_seed"]  # whatever a YAML file or the command line gave
        if demo_seed is not None and (not isinstance(demo_seed, int) or isinstance(demo_seed, bool)):
            if isinstance(demo_seed, float) and demo_seed.is_integer():
                object.__setattr__(self.demos, "seed", int(demo_seed))
                s["demo_seed"] = int(demo_seed)
            else:
                raise ValueError(f"demo_seed must be an integer or null, got {demo_seed!r}.")
        if s["seed"] < 0 or (s["demo_seed"] is not None and s["demo_seed"] < 0):
            name = "seed" if s["seed"] < 0 else "demo_seed"
            raise ValueError(f"{name} must be >= 0 (numpy's and torch's seeds are), got {s[name]}.")
        for name in ("gamma", "disc_lr"):
            value = s[name]
            if not isinstance(value, (int, float)) or isinstance(value, bool) or not math.isfinite(value):
                raise ValueError(f"{name} must be a number, got {value!r}.")
        if not 0 < s["gamma"] <= 1:
            raise ValueError(f"gamma must be in (0, 1], got {s['gamma']}.")
        if s["disc_lr"] <= 0:
            raise ValueError(f"disc_lr must be > 0, got {s['disc_lr']}.")
        for name in ("normalize", "absorbing", "crash_flag", "sampled_actions"):
            if not isinstance(s[name], bool):
                raise ValueError(f"{name} must be true or false, got {s[name]!r}.")
        for name in ("task", "method", "demos", "algo", "variant", "expert_actions"):
            if not isinstance(s[name], str):
                raise ValueError(f"{name} must be a string, got {s[name]!r}.")
        for name in ("algo_kwargs", "reward_kwargs", "env_kwargs"):
            if not isinstance(s[name], dict):
                raise ValueError(f"{name} must be a mapping, e.g. {name}={{key: value}}, got {s[name]!r}.")
        method, algo, reward_kwargs = s["method"], s["algo"], s["reward_kwargs"]
        if method not in ALL_METHODS:
            raise ValueError(f"Unknown method {method!r}; expected one of {', '.join(ALL_METHODS)}.")
        # the reward model's own checks (SAILReward.check_settings), on the settings a spec can give it
        known_reward = [name for name in inspect.signature(SAILReward.check_settings).parameters if name != "method"]
        unknown_reward = set(reward_kwargs) - set(known_reward)
        if unknown_reward:
            raise ValueError(
                f"reward_kwargs: unknown key(s) {', '.join(sorted(unknown_reward))}; expected {', '.join(known_reward)}."
            )
        if algo not in ALGOS:
            raise ValueError(f"Unknown algo {algo!r}; expected one of {', '.join(ALGOS)}.")
        # refuses, saying what to install, an algorithm this install lacks (not for a finished run's spec)
        if _CHECK_INSTALLED.get():
            check_keywords("algo_kwargs", s["algo_kwargs"], algo_class(algo))
        if method == "bc":  # a grid's reward settings are every method's: BC ignores those it may
            networks = [name for name in ("red_kwargs", "disc_kwargs") if reward_kwargs.get(name)]
            if networks:
                raise ValueError(f"reward_kwargs: {networks[0]} given, but bc has no learned reward.")
        else:
            try:
                SAILReward.check_settings(method, **reward_kwargs)
            except ValueError as error:
                raise ValueError(f"reward_kwargs: {error}") from None
        for name in _COUNT_FIELDS:
            if s[name] < 1:
                raise ValueError(f"{name} must be >= 1, got {s[name]}.")
        off_policy = algo in OFF_POLICY
        if s["rollouts"] > s["train_freq"] and not off_policy:
            raise ValueError(
                f"rollouts ({s['rollouts']}) cannot exceed train_freq "
                f"({s['train_freq']}): an update sees the rollouts since the last one."
            )
        if off_policy and (s["clone_steps"] or method == "bc"):
            raise ValueError(
                f"{algo} runs train a learned reward from scratch: no clone_steps, and BC is its own method (algo trpo)."
            )
        if s["pull_steps"] and (off_policy or method == "bc"):
            raise ValueError(
                "pull_steps pulls an on-policy adversarial run's policy to the demonstrations: not BC or off-policy."
            )
        if s["pull_fade"] and not s["pull_steps"]:
            raise ValueError(
                f"pull_fade needs pull_steps > 0 (0: the pull does not fade), "
                f"got pull_fade={s['pull_fade']} with pull_steps={s['pull_steps']}."
            )
        if s["clone_steps"] and method == "bc":
            raise ValueError("clone_steps initialises an adversarial run's policy; BC itself has bc_batches.")
        if s["n_trajectories"] < 0:
            raise ValueError(f"n_trajectories must be >= 0 (0: every trajectory of the file), got {s['n_trajectories']}.")
        if s["eval_every"] < 0:
            raise ValueError(f"eval_every must be >= 0 (0: every total_steps / 20 steps), got {s['eval_every']}.")
        if not s["demos"]:
            raise ValueError(f"No demonstrations file for {s['task']!r}: set demos (a .npz path).")
        if s["variant"] not in VARIANTS:
            raise ValueError(f"Unknown variant {s['variant']!r}; expected one of {', '.join(VARIANTS)}.")
        if s["variant"] != "default" and not s["task"].startswith("LunarLander"):
            raise ValueError(f"The {s['variant']} variant is LunarLander's; {s['task']} has only the default.")
        if s["crash_flag"] and not s["task"].startswith("LunarLander"):
            raise ValueError(f"crash_flag is LunarLander's crash indicator; {s['task']} has none.")
        if s["sampled_actions"] and (method == "bc" or off_policy):
            raise ValueError(
                "sampled_actions gives an on-policy learned reward the actions as sampled; "
                f"{'BC has no learned reward' if method == 'bc' else algo + ' squashes its actions to the bounds'}."
            )
        if s["absorbing"] and (method == "bc" or s["variant"] == "no-terminal"):
            raise ValueError(
                "Absorbing states apply to learned rewards on environments with terminal states: "
                f"not to {'BC' if method == 'bc' else 'the no-terminal variant'}."
            )
        if "absorbing_state" in reward_kwargs:
            if not s["absorbing"]:
                raise ValueError("reward_kwargs: absorbing_state given, but the run has no absorbing states (absorbing).")
            if off_policy and reward_kwargs["absorbing_state"] != "zeros":
                raise ValueError(f"{algo}'s replay buffer stores DAC's absorbing state: absorbing_state 'zeros' only.")

    def check_budget(self) -> None:
        """
        Refuse, before a run starts, an off-policy run too short to pass its random steps (a spec
        that is only read, of a run made before, is not checked).

        :raises ValueError: naming the steps, ``learning_starts`` and the fix
        """
        if not self.off_policy:
            return
        steps = self.run.total_steps
        starts = self.algo.kwargs.get("learning_starts", off_policy_kwargs(self.algo.name, steps)["learning_starts"])
        if steps <= starts:
            raise ValueError(
                f"total_steps={steps:,} does not pass {self.algo.name}'s learning_starts={starts:,}: the run "
                "would make no policy or discriminator update. Give more steps, or fewer random ones first "
                "(--set 'algo_kwargs={learning_starts: N}')."
            )

    @classmethod
    def for_task(cls, task: str, method: str, seed: int = 0, **overrides: Any) -> RunSpec:
        """
        :param overrides: settings by their names in :data:`SETTINGS`
        :return: a spec with the paper's settings for ``task`` (:mod:`sb3_sail.experiments.hyperparams`) and the
            recipe's for the task, method and algorithm (:meth:`sb3_sail.Recipe.for_task`), then ``overrides``
        """
        for old in sorted(set(overrides) & set(RENAMED)):  # one line each, naming the new name
            warnings.warn(f"{old} is now {RENAMED[old]}, the plug-in's name: set {RENAMED[old]}.", UserWarning, stacklevel=2)
        overrides = migrate(overrides)
        unknown = set(overrides) - set(SETTINGS)
        if unknown:
            raise ValueError(f"Unknown setting(s) {', '.join(sorted(unknown))}; known: {', '.join(SETTINGS)}.")
        # The task's settings (the paper's, or those for a task it has none for), then the plug-in's
        # recipe for the task, method and algorithm: the cloned start, the pull, the actions the reward sees.
        defaults = task_defaults(task)
        off_policy = overrides.get("algo") in OFF_POLICY
        recipe = Recipe.for_task(task, method, on_policy=not off_policy)
        defaults.update(dataclasses.asdict(recipe))
        pulled = overrides.get("clone_steps", recipe.clone_steps) > 0 and recipe.pull_steps > 0
        defaults["pull_steps"] = recipe.pull_steps if pulled else 0
        defaults["pull_fade"] = recipe.pull_fade if pulled and overrides.get("pull_steps", recipe.pull_steps) > 0 else 0
        if off_policy:  # DAC's setting: one environment, raw observations, a discriminator step every step
            defaults.update(n_envs=1, normalize=False, train_freq=1)
        # on-policy, the discriminator trains on every rollout since its last update
        defaults["rollouts"] = overrides.get("train_freq", defaults.get("train_freq", 3))
        return cls.from_settings({**defaults, **overrides, "task": task, "method": method, "seed": seed})

    @property
    def off_policy(self) -> bool:
        """:return: whether the algorithm is off-policy (rewards relabelled in its replay buffer)"""
        return self.algo.name in OFF_POLICY

    @property
    def subsample_seed(self) -> int:
        """:return: the seed of the demonstrations' subsample offsets"""
        return self.seed if self.demos.seed is None else self.demos.seed

    @property
    def eval_interval(self) -> int:
        """:return: steps between evaluations (``eval_every``, or 20 evaluations per run)"""
        return self.run.eval_every or max(self.run.total_steps // 20, 1)

    @property
    def task_label(self) -> str:
        """:return: the task with its variant, e.g. ``LunarLander-no-terminal``"""
        return task_label(self.task.id, self.task.variant)

    @property
    def method_label(self) -> str:
        """:return: the method, ``+as`` with absorbing states, e.g. ``sail-b+as``"""
        return self.method + ("+as" if self.reward.absorbing else "")

    @property
    def name(self) -> str:
        """
        :return: ``task_label/method_label/seed_N``, the run's folder in a benchmark, with the algorithm
            after the method where it is not TRPO (``Hopper-v4/sail-b-sac/seed_0``), so runs of two
            algorithms never share a folder
        """
        algo = "" if self.algo.name == "trpo" else f"-{self.algo.name}"
        return f"{self.task_label}/{self.method_label}{algo}/seed_{self.seed}"

    def to_dict(self) -> dict[str, Any]:
        """:return: the groups as JSON would give them back (tuples become lists), so specs compare after a round trip"""
        return json.loads(json.dumps(dataclasses.asdict(self)))

    @classmethod
    def from_dict(cls, data: dict[str, Any], installed: bool = True) -> RunSpec:
        """
        :param data: :meth:`to_dict`'s mapping, or an earlier version's flat one (its settings by
            name, perhaps under earlier names: :func:`migrate`), which reads as that run ran
        :param installed: refuse an algorithm this install lacks; ``False`` for a finished run's
            spec read to report it (an SBX run reported where SBX is not installed)
        :return: the spec; a ``ValueError`` for anything else
        """
        if not isinstance(data, dict):
            raise ValueError(f"A run spec is a mapping of settings, got {type(data).__name__}.")
        token = _CHECK_INSTALLED.set(installed)
        try:
            if not isinstance(data.get("task"), dict):  # a flat spec, written before the groups
                return cls.from_settings(_legacy(migrate(data)))
            unknown = sorted(set(data) - {f.name for f in dataclasses.fields(cls)})
            if unknown:
                raise ValueError(f"Not a run spec: unknown field(s) {unknown}.")
            parts: dict[str, Any] = {}
            for group, group_cls in _GROUPS.items():
                values = data.get(group, {})
                names = {f.name for f in dataclasses.fields(group_cls)}
                if not isinstance(values, dict) or set(values) - names:
                    raise ValueError(f"Not a run spec: {group} must be a mapping of {', '.join(sorted(names))}.")
                base = NO_RECIPE if group == "recipe" else None
                parts[group] = dataclasses.replace(base, **values) if base is not None else group_cls(**values)
            top = {name: data[name] for name in ("method", "seed") if name in data}
            return cls(**parts, **top)
        except TypeError as error:  # a group without its required field
            raise ValueError(f"Not a run spec: {error}.") from None
        finally:
            _CHECK_INSTALLED.reset(token)


def _legacy(settings: dict[str, Any]) -> dict[str, Any]:
    """
    :return: a flat spec's settings with what its run had where it says nothing: no recipe
        (:data:`NO_RECIPE`), off-policy the gradient penalty the runner always gave, and on-policy
        one discriminator step per update (before ``rollouts``, the paper's)
    """
    off_policy = settings.get("algo") in OFF_POLICY
    penalty = Recipe.for_task(None, "gail", on_policy=not off_policy).grad_penalty
    return {**dataclasses.asdict(NO_RECIPE), "grad_penalty": penalty, "rollouts": 1, **settings}


def run_settings(data: dict[str, Any]) -> dict[str, Any]:
    """
    :param data: a run's stored spec (``spec.json``, a ``result.json``'s ``spec``), of any version
    :return: its settings by name (:meth:`RunSpec.settings`), as that run ran
    """
    return RunSpec.from_dict(dict(data), installed=False).settings()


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
