import dataclasses
from pathlib import Path

import pytest

from sb3_sail.experiments.spec import RunSpec, load_yaml, migrate, parse_overrides


def test_for_task_takes_the_papers_defaults_then_overrides():
    spec = RunSpec.for_task("Ant-v4", "sail-b", seed=3, total_steps=1000)
    assert (
        spec.reward.disc_lr,
        spec.reward.train_freq,
        spec.demos.n_trajectories,
        spec.demos.subsample,
        spec.run.total_steps,
    ) == (1e-4, 3, 4, 20, 1000)
    assert spec.reward.rollouts == 3 and spec.recipe.clone_steps == 1000  # every rollout since the last update; BC init
    assert (
        RunSpec.for_task("Ant-v4", "bc").recipe.clone_steps == 0
        and RunSpec.for_task("Humanoid-v4", "gail").reward.rollouts == 5
    )
    # another train_freq: the discriminator still trains on every rollout since its last update
    assert RunSpec.for_task("Ant-v4", "gail", train_freq=2).reward.rollouts == 2
    assert RunSpec.for_task("Ant-v4", "gail", train_freq=2, rollouts=1).reward.rollouts == 1
    assert spec.demos.path == "shipped:Ant-v4" and spec.name == "Ant-v4/sail-b/seed_3"
    # runs of another algorithm get their own folder, never one beside the TRPO seeds
    assert RunSpec.for_task("Ant-v4", "sail-b", seed=3, algo="sac").name == "Ant-v4/sail-b-sac/seed_3"
    assert spec.eval_interval == 50 and RunSpec.for_task("Ant-v4", "gail", eval_every=7).eval_interval == 7


def test_runs_with_a_cloned_start_on_mujoco_are_pulled_back_to_the_clone_until_200k_steps():
    for method in ("sail-b", "gail", "red"):
        spec = RunSpec.for_task("Walker2d-v4", method)
        assert (spec.recipe.clone_steps, spec.recipe.pull_steps, spec.recipe.pull_fade) == (1000, 10, 200_000)
    assert RunSpec.for_task("Hopper-v4", "sail-b", pull_steps=3).recipe.pull_fade == 200_000
    # taking the pull out, or the clone it keeps, leaves a valid spec with neither
    assert RunSpec.for_task("Hopper-v4", "sail-b", pull_steps=0).recipe.pull_fade == 0
    assert RunSpec.for_task("Hopper-v4", "sail-b", clone_steps=0).recipe.pull_steps == 0
    assert RunSpec.for_task("Hopper-v4", "sail-b", pull_fade=0).recipe.pull_steps == 10  # a pull that stays
    # on LunarLander a pull that stays (its studies' setting); not where there is no clone to keep
    lander = RunSpec.for_task("LunarLander-v3", "sail-b")
    assert (lander.recipe.clone_steps, lander.recipe.pull_steps, lander.recipe.pull_fade) == (1000, 10, 0)
    assert RunSpec.for_task("Pendulum-v1", "sail-b", demos="x.npz").recipe.pull_steps == 0
    assert RunSpec.for_task("Hopper-v4", "bc").recipe.pull_steps == 0
    assert RunSpec.for_task("Hopper-v4", "sail-b", algo="sac").recipe.pull_steps == 0
    # a spec written before the default reads as what it ran with
    assert RunSpec.from_dict({"task": "Hopper-v4", "method": "sail-b", "demos": "x.npz"}).recipe.pull_steps == 0


def test_round_trip_through_json_types():
    spec = RunSpec.for_task("Hopper-v4", "sail", reward_kwargs={"red_kwargs": {"target_arch": (8, 8)}})
    again = RunSpec.from_dict(spec.to_dict())
    assert again.to_dict() == spec.to_dict() and again.reward.kwargs == {"red_kwargs": {"target_arch": [8, 8]}}


@pytest.mark.parametrize(
    "kwargs, message",
    [
        (dict(method="dagger"), "Unknown method 'dagger'"),
        (dict(method="gail", algo="dqn"), "Unknown algo 'dqn'"),
        (dict(method="gail", total_steps=0), "total_steps must be >= 1, got 0"),
        (dict(method="gail", demos=""), "No demonstrations file"),
        (dict(method="gail", gammma=0.9), "Unknown setting\\(s\\) gammma"),
        (dict(method="gail", rollouts=4), "rollouts \\(4\\) cannot exceed train_freq \\(3\\)"),
        (dict(method="gail", rollouts=0), "rollouts must be >= 1"),
        (dict(method="gail", reward_kwargs={"absorbing_state": "last"}), "no absorbing states"),
        (dict(method="gail", absorbing=True, reward_kwargs={"absorbing_state": "end"}), "Unknown absorbing_state 'end'"),
        (dict(method="gail", absorbing=True, algo="sac", reward_kwargs={"absorbing_state": "last"}), "'zeros' only"),
    ],
)
def test_bad_settings_are_named(kwargs, message):
    with pytest.raises(ValueError, match=message):
        RunSpec.for_task("Hopper-v4", **kwargs)


def test_overrides_and_yaml(tmp_path):
    assert parse_overrides(["n_envs=4", "disc-lr=1e-4", "algo_kwargs={target_kl: 0.02}", "normalize=false"]) == {
        "n_envs": 4,
        "disc_lr": 1e-4,
        "algo_kwargs": {"target_kl": 0.02},
        "normalize": False,
    }
    assert RunSpec.for_task("Hopper-v4", "gail", **parse_overrides(["total_steps=2e5"])).run.total_steps == 200_000
    # YAML 1.1's 1e-4 is a string at any depth: a nested one reached the discriminator as text
    nested = parse_overrides(["reward_kwargs={disc_kwargs: {learning_rate: 1e-4}, red_kwargs: {sizes: [1e2]}}"])
    assert nested == {"reward_kwargs": {"disc_kwargs": {"learning_rate": 1e-4}, "red_kwargs": {"sizes": [100.0]}}}
    with pytest.raises(ValueError, match="n_envs must be an integer, got 'four'"):
        RunSpec.for_task("Hopper-v4", "gail", **parse_overrides(["n_envs=four"]))
    with pytest.raises(ValueError, match="Expected key=value"):
        parse_overrides(["n_envs"])
    path = tmp_path / "c.yaml"
    path.write_text("total_steps: 5000\nseeds: [0, 1]\n")
    assert load_yaml(path) == {"total_steps": 5000, "seeds": [0, 1]}
    path.write_text("- 1\n")
    with pytest.raises(ValueError, match="mapping"):
        load_yaml(path)


@pytest.mark.parametrize(
    "setting, message",
    [
        ({"gamma": 1.5}, "gamma must be in"),
        ({"gamma": -1}, "gamma must be in"),
        ({"normalize": "maybe"}, "normalize must be true or false"),
        ({"disc_lr": 0}, "disc_lr must be > 0"),
        ({"reward_kwargs": {"red": {}}}, "unknown key"),
        ({"algo_kwargs": "x"}, "algo_kwargs must be a mapping"),
    ],
)
def test_each_field_is_checked_with_its_name(setting, message):
    with pytest.raises(ValueError, match=message):
        RunSpec.for_task("CartPole-v1", "sail-b", demos="d.npz", **setting)


def test_kwargs_of_a_network_the_method_lacks_are_refused():
    with pytest.raises(ValueError, match="gail has no support estimator"):
        RunSpec.for_task("CartPole-v1", "gail", demos="d.npz", reward_kwargs={"red_kwargs": {"sigma": 1.0}})
    with pytest.raises(ValueError, match="red has no discriminator"):
        RunSpec.for_task("CartPole-v1", "red", demos="d.npz", reward_kwargs={"disc_kwargs": {"ent_coef": 0.0}})


def test_yaml_reads_2e5_as_a_number_as_the_command_line_does(tmp_path):
    path = tmp_path / "c.yaml"
    path.write_text("total_steps: 2e5\ndisc_lr: 1e-4\ntask: Hopper-v4\n")
    settings = load_yaml(path)
    assert settings == {"total_steps": 200000.0, "disc_lr": 1e-4, "task": "Hopper-v4"}
    assert RunSpec.for_task("Hopper-v4", "gail", total_steps=settings["total_steps"]).run.total_steps == 200_000


def test_raw_actions_are_refused_where_no_on_policy_reward_samples_them():
    with pytest.raises(ValueError, match="squashes"):
        RunSpec.for_task("Pendulum-v1", "gail", demos="x.npz", algo="sac", sampled_actions=True)
    with pytest.raises(ValueError, match="BC"):
        RunSpec.for_task("Pendulum-v1", "bc", demos="x.npz", sampled_actions=True)


def test_the_expert_actions_are_seen_as_executed_by_default_and_as_recorded_on_request():
    assert RunSpec.for_task("Hopper-v4", "sail-b").recipe.expert_actions == "executed"
    assert RunSpec.for_task("Hopper-v4", "sail-b", expert_actions="recorded").recipe.expert_actions == "recorded"
    # a spec written before the field ran with the file's actions
    assert RunSpec.from_dict({"task": "Hopper-v4", "method": "sail-b", "demos": "x.npz"}).recipe.expert_actions == "recorded"
    with pytest.raises(ValueError, match="expert_actions must be one of executed, recorded, got 'clipped'"):
        RunSpec.for_task("Hopper-v4", "sail-b", expert_actions="clipped")


def test_support_rewards_see_the_sampled_actions_on_the_mujoco_tasks_by_default():
    # version 0.5: the paper's action path where it was measured; a spec without the field is 0.4's
    assert all(RunSpec.for_task(task, "sail-b").recipe.sampled_actions for task in ("Hopper-v4", "Ant-v4", "Walker2d-v5"))
    assert (
        RunSpec.for_task("Hopper-v4", "sail").recipe.sampled_actions
        and RunSpec.for_task("Hopper-v4", "red").recipe.sampled_actions
    )
    assert not RunSpec.for_task("Hopper-v4", "gail").recipe.sampled_actions  # the discriminator alone did worse with them
    assert not RunSpec.for_task("Hopper-v4", "gail-b").recipe.sampled_actions
    assert not RunSpec.for_task("Hopper-v4", "bc").recipe.sampled_actions  # no learned reward
    assert not RunSpec.for_task("Hopper-v4", "sail-b", algo="sac").recipe.sampled_actions  # SAC squashes its actions
    assert not RunSpec.for_task("LunarLander-v3", "sail-b").recipe.sampled_actions  # Discrete actions
    assert not RunSpec.for_task("Pendulum-v1", "sail-b", demos="x.npz").recipe.sampled_actions  # not measured
    assert not RunSpec.for_task("Hopper-v4", "sail-b", sampled_actions=False).recipe.sampled_actions
    assert not RunSpec.from_dict({"task": "Hopper-v4", "method": "sail-b", "demos": "x.npz"}).recipe.sampled_actions


def test_keyword_arguments_are_checked_against_what_takes_them():
    with pytest.raises(ValueError, match=r"algo_kwargs: SAC takes no argument 'learning_starts:200'.*write key: value"):
        RunSpec.for_task("Hopper-v4", "sail-b", algo="sac", algo_kwargs={"learning_starts:200": None})
    assert RunSpec.for_task("Hopper-v4", "sail-b", algo="sac", algo_kwargs={"learning_starts": 200})
    with pytest.raises(ValueError, match="red_kwargs: SupportEstimator takes no argument 'sigmaa'"):
        RunSpec.for_task("Hopper-v4", "sail-b", reward_kwargs={"red_kwargs": {"sigmaa": 1.0}})
    with pytest.raises(ValueError, match="seed must be >= 0"):
        RunSpec.for_task("Hopper-v4", "sail-b", seed=-1)


def test_a_finished_runs_spec_reads_where_its_algorithm_is_not_installed(monkeypatch):
    """A study of SBX runs is reported on a machine without SBX; only training refuses."""
    from sb3_sail.experiments import hyperparams

    monkeypatch.setitem(__import__("sys").modules, "sbx", None)  # as if not installed
    monkeypatch.delitem(hyperparams.ALGO_CLASSES, "sbx-crossq", raising=False)
    data = RunSpec.for_task("Pendulum-v1", "gail", demos="x.npz", algo="sac").to_dict()
    data["algo"]["name"] = "sbx-crossq"
    with pytest.raises(ValueError, match="pip install sbx-rl"):
        RunSpec.from_dict(data)
    spec = RunSpec.from_dict(data, installed=False)
    assert spec.algo.name == "sbx-crossq" and spec.name == "Pendulum-v1/gail-sbx-crossq/seed_0"
    with pytest.raises(ValueError, match="pip install sbx-rl"):
        RunSpec.from_dict(data)  # the check is back for the next spec


def test_an_off_policy_run_too_short_to_pass_learning_starts_is_refused():
    short = RunSpec.for_task("Pendulum-v1", "sail-b", algo="sac", demos="d.npz", total_steps=1500)  # read: fine
    with pytest.raises(ValueError, match=r"total_steps=1,500 does not pass sac's learning_starts=10,000"):
        short.check_budget()
    settings = dict(algo="sac", demos="d.npz", total_steps=1500, algo_kwargs={"learning_starts": 500})
    RunSpec.for_task("Pendulum-v1", "sail-b", **settings).check_budget()


def test_specs_written_under_the_runners_earlier_names_read_as_they_ran():
    old = {"task": "Hopper-v4", "method": "sail-b", "demos": "x.npz", "n_g": 5, "disc_rollouts": 2, "disc_every": 1}
    old.update(bc_init=1000, bc_reg=10, bc_reg_decay=200_000, raw_actions=True, demo_actions="executed")
    spec = RunSpec.from_dict(old)
    assert (
        spec.reward.train_freq,
        spec.reward.rollouts,
        spec.recipe.clone_steps,
        spec.recipe.pull_steps,
        spec.recipe.pull_fade,
    ) == (5, 2, 1000, 10, 200_000)
    assert spec.recipe.sampled_actions and spec.recipe.expert_actions == "executed"
    # off-policy, the discriminator's schedule was disc_every (1 where a spec lacks it), not n_g
    sac = {"task": "Hopper-v4", "method": "sail-b", "demos": "x.npz", "algo": "sac", "n_g": 3, "n_envs": 1}
    assert RunSpec.from_dict({**sac, "disc_every": 10}).reward.train_freq == 10
    assert RunSpec.from_dict(sac).reward.train_freq == 1
    assert migrate({"task": "Hopper-v4", "train_freq": 4, "n_g": 3}) == {"task": "Hopper-v4", "train_freq": 4}


def test_an_earlier_name_in_a_new_setting_says_the_new_one_in_one_line():
    with pytest.warns(UserWarning, match=r"^bc_init is now clone_steps, the plug-in's name: set clone_steps\.$"):
        spec = RunSpec.for_task("Hopper-v4", "sail-b", bc_init=0)
    assert spec.recipe.clone_steps == 0 and spec.recipe.pull_steps == 0
    with pytest.warns(UserWarning, match="disc_every is now train_freq"):
        assert RunSpec.for_task("Hopper-v4", "sail-b", algo="sac", disc_every=5).reward.train_freq == 5


def test_a_spec_is_a_few_groups_that_take_every_setting_by_its_one_name():
    from sb3_sail import Recipe
    from sb3_sail.experiments.spec import SETTINGS, AlgoSpec, RunSettings, TaskSpec

    assert len(dataclasses.fields(RunSpec)) <= 12
    spec = RunSpec.for_task("Ant-v4", "sail-b", env_kwargs={"use_contact_forces": True}, total_steps=2e5, n_envs=4)
    assert spec.task == TaskSpec("Ant-v4", {"use_contact_forces": True})
    assert spec.run == RunSettings(total_steps=200_000) and isinstance(spec.run.total_steps, int)
    assert spec.algo == AlgoSpec(n_envs=4) and spec.recipe == Recipe.for_task("Ant-v4", "sail-b")
    settings = spec.settings()
    assert set(settings) == set(SETTINGS) and settings["total_steps"] == 200_000 and settings["disc_lr"] == 1e-4
    assert RunSpec.from_settings(settings) == spec == RunSpec.from_dict(spec.to_dict())
    assert spec.with_settings(seed=3, clone_steps=0).settings() == {**settings, "seed": 3, "clone_steps": 0}
    assert spec.to_dict()["recipe"]["clone_steps"] == 1000  # the groups, as spec.json stores them


@pytest.mark.parametrize(
    "data, message",
    [
        ({"task": {"id": "Hopper-v4"}, "method": "sail-b", "demos": {"path": "x.npz"}, "runs": {}}, "unknown field"),
        ({"task": {"id": "Hopper-v4"}, "method": "sail-b", "demos": {"file": "x.npz"}}, "demos must be a mapping of"),
        ({"task": {"env_kwargs": {}}, "method": "sail-b", "demos": {"path": "x.npz"}}, "Not a run spec"),
        ({"task": "Hopper-v4", "method": "sail-b", "demos": "x.npz", "total_stepz": 1}, "Unknown setting"),
    ],
)
def test_a_mapping_that_is_not_a_spec_is_refused_in_one_line(data, message):
    with pytest.raises(ValueError, match=message):
        RunSpec.from_dict(data)


def test_a_flat_spec_from_before_the_groups_reads_as_its_run_ran():
    """Before the recipe, a spec that said nothing of it had none; off-policy, the runner gave DAC's penalty."""
    flat = {"task": "Hopper-v4", "method": "sail-b", "demos": "x.npz", "total_steps": 1000, "n_g": 3}
    old = RunSpec.from_dict(flat)
    assert (old.recipe.clone_steps, old.recipe.sampled_actions, old.recipe.expert_actions) == (0, False, "recorded")
    assert old.recipe.grad_penalty == 0.0 and old.reward.rollouts == 1  # one discriminator step, the paper's
    sac = RunSpec.from_dict({**flat, "algo": "sac", "n_envs": 1, "normalize": False})
    assert sac.recipe.grad_penalty == 10.0 and sac.reward.train_freq == 1


@pytest.mark.parametrize("config", sorted(Path(__file__).parents[1].glob("benchmarks/studies/*.yaml")), ids=lambda p: p.stem)
def test_every_study_config_still_makes_its_specs(config):
    from sb3_sail.experiments.benchmark import grid_from_config

    settings = load_yaml(config)
    if "sbx" in str(settings.get("algo", "")):
        pytest.importorskip("sbx")
    specs = grid_from_config(settings, {"tasks": settings.get("tasks") or ["Hopper-v4"]})  # tasks from the command line
    assert specs and all(RunSpec.from_dict(spec.to_dict(), installed=False) == spec for spec in specs)
