import json
import warnings

import numpy as np
import pytest
from conftest import FAST_RED, StopAt
from sb3_contrib import TRPO
from stable_baselines3.common.callbacks import BaseCallback
from stable_baselines3.common.vec_env import unwrap_vec_wrapper

from sb3_sail import Demonstrations, SAILReward, VecSAILWrapper
from sb3_sail.experiments.environments import env_maker
from sb3_sail.experiments.evaluation import evaluate
from sb3_sail.experiments.runner import load_run_policy, machine, read_result, train
from sb3_sail.experiments.spec import ALL_METHODS, RunSpec, run_settings


def tensorboard_scalars(folder) -> dict[str, list[tuple[int, float]]]:
    from tensorboard.backend.event_processing.event_accumulator import EventAccumulator

    (events_file,) = folder.glob("*/events.out.tfevents.*")
    events = EventAccumulator(str(events_file))
    events.Reload()
    return {tag: [(e.step, e.value) for e in events.Scalars(tag)] for tag in events.Tags()["scalars"]}


def tiny_spec(demos_file, method: str, **overrides) -> RunSpec:
    settings = dict(
        demos=str(demos_file),
        n_trajectories=2,
        subsample=5,
        total_steps=2048,
        n_envs=2,
        eval_every=1024,
        eval_episodes=1,
        final_episodes=2,
        bc_batches=50,
        reward_kwargs={"red_kwargs": FAST_RED} if method in ("red", "sail", "sail-b") else {},
    )
    return RunSpec.for_task("CartPole-v1", method, **{"seed": 0, **settings, **overrides})


def tiny_lunar_spec(demos, method: str, **overrides) -> RunSpec:
    settings = dict(n_trajectories=2, total_steps=1024, n_envs=2, eval_every=1024, eval_episodes=1, final_episodes=2)
    return RunSpec.for_task(
        "LunarLander", method, 0, demos=str(demos), reward_kwargs={"red_kwargs": FAST_RED}, **settings, **overrides
    )


@pytest.fixture
def demos_file(cartpole_demos, tmp_path):
    path = tmp_path / "cartpole.npz"
    cartpole_demos.save(path)
    return path


@pytest.mark.parametrize("method", ALL_METHODS)
def test_train_then_evaluate_each_method(method, demos_file, tmp_path):
    if method == "bc":
        pytest.importorskip("imitation")
    folder = tmp_path / method
    result = train(tiny_spec(demos_file, method), folder)
    assert result == read_result(folder)
    assert result["demo_pairs"] == 200  # 2 trajectories of 500 pairs, every 5th
    # what a seed's numbers depend on besides the settings and versions: other CPU kernels, another run
    assert result["machine"] == machine() and result["machine"]["torch_cpu_capability"]
    for which in ("best", "final"):
        assert len(result[which]["returns"]) == 2
        # the runner's numbers are the environment's return: re-evaluating gives the same
        returns = evaluate(env_maker(tiny_spec(demos_file, method)), load_run_policy(folder, which), 2, seed=100_000)
        assert returns.tolist() == pytest.approx(result[which]["returns"])
    means = [p[1] for p in result["curve"]]
    assert result["best"]["at"] == result["curve"][means.index(max(means))][0]  # best/ is the best evaluation's policy
    if method != "bc":
        assert result["steps"] == 2048 and [p[0] for p in result["curve"]] == [1024, 2048]
        assert (folder / "tb").is_dir() and (folder / "best" / "reward.pt").exists()
        # the training episodes' record is what SB3 logs as rollout/ep_len_mean, ep_rew_mean
        logged = tensorboard_scalars(folder / "tb")
        assert (
            [row[0] for row in result["train_episodes"]] == [step for step, _ in logged["rollout/ep_len_mean"]] == [1024, 2048]
        )
        assert [row[1] for row in result["train_episodes"]] == pytest.approx([v for _, v in logged["rollout/ep_len_mean"]])
        assert [row[2] for row in result["train_episodes"]] == pytest.approx([v for _, v in logged["rollout/ep_rew_mean"]])
        assert all(row[1] == row[2] for row in result["train_episodes"])  # CartPole's own reward: 1 per step
    assert result["expert"]["mean"] == 500.0


def test_interrupted_run_resumes_from_its_checkpoint(demos_file, tmp_path, capsys):
    spec = tiny_spec(demos_file, "sail-b", total_steps=3072, clone_steps=1000)
    assert train(spec, tmp_path, checkpoint_every_steps=1024, callback=StopAt(2048)) is None
    state = json.loads((tmp_path / "checkpoint" / "state.json").read_text())
    assert state["num_timesteps"] == 2048 and read_result(tmp_path) is None
    assert "starts from a clone of the demonstrations (1000 steps)" in capsys.readouterr().out
    result = train(spec, tmp_path)
    out = capsys.readouterr().out
    assert "resuming CartPole-v1/sail-b/seed_0 from 2048 steps" in out
    assert "clone" not in out  # the resumed policy is not cloned again
    assert result["steps"] == 3072
    assert result["train_wall_s"] <= result["wall_s"] and "previous_wall_s" not in result
    assert [p[0] for p in result["curve"]] == [1024, 2048, 3072]  # the curve before the stop is kept
    # so are the training episodes; the rollout cut by the stop was never trained on, and
    # has no row, as SB3 logs none for it
    assert [row[0] for row in result["train_episodes"]] == [1024, 3072]


def test_folder_of_another_run_is_refused(demos_file, tmp_path):
    train(tiny_spec(demos_file, "red", total_steps=1024), tmp_path)
    with pytest.raises(ValueError, match="other settings \\(total_steps\\)"):
        train(tiny_spec(demos_file, "red", total_steps=4096), tmp_path)


def test_too_many_trajectories(demos_file, tmp_path):
    with pytest.raises(ValueError, match="has 6 trajectories; the run asks for n_trajectories=10"):
        train(tiny_spec(demos_file, "gail", n_trajectories=10), tmp_path)


@pytest.mark.parametrize("variant, absorbing", [("no-terminal", False), ("goal-terminal", True), ("default", True)])
def test_lunar_lander_variants_train_there_and_evaluate_on_the_default(variant, absorbing, lunar_demos, tmp_path):
    demos = tmp_path / "lunar.npz"
    lunar_demos.save(demos)
    # clone_steps=0: a policy cloned from the heuristic lands within 512 steps, ending a goal-terminal episode
    spec = tiny_lunar_spec(demos, "sail-b", variant=variant, absorbing=absorbing, clone_steps=0)
    assert spec.name == f"LunarLander{'' if variant == 'default' else '-' + variant}/sail-b{'+as' if absorbing else ''}/seed_0"
    result = train(spec, tmp_path / "run")
    from sb3_sail.compat import lunar_lander_id

    assert result["env_id"] == lunar_lander_id()  # evaluated on gymnasium's LunarLander
    lengths = [row[1] for row in result["train_episodes"]]
    if variant == "default":
        # with absorbing states an episode runs on to step 1000, but its length is the true one (a crash)
        assert lengths and max(lengths) < 512
    else:
        # 512 steps per environment: nothing ends there, neither a crash nor the time limit of 1000
        assert lengths == []
    returns = evaluate(env_maker(spec), load_run_policy(tmp_path / "run", "best"), 2, seed=100_000)
    assert returns.tolist() == pytest.approx(result["best"]["returns"])


def test_crash_flag_in_training_evaluation_and_demonstrations(lunar_demos, tmp_path):
    from sb3_sail.experiments.environments import training_env_maker
    from sb3_sail.experiments.run_demos import training_demos

    demos = tmp_path / "lunar.npz"
    lunar_demos.save(demos)
    spec = tiny_lunar_spec(demos, "sail", variant="goal-terminal", absorbing=True, crash_flag=True)
    env = training_env_maker(spec)()
    obs, _ = env.reset(seed=0)
    for _ in range(200):  # no-op: the lander crashes, then lies on to the time limit
        obs, *_ = env.step(0)
    assert obs.shape == (10,) and (obs[8], obs[9]) == (1.0, 0.0)  # crashed, not absorbed (goal-terminal goes on)
    assert env_maker(spec)().observation_space.shape == (9,)  # evaluation: gymnasium's LunarLander with the flag
    _, used = training_demos(spec)
    assert used.obs.shape[1] == 9 and not used.obs[:, 8].any()
    result = train(spec, tmp_path / "run")
    returns = evaluate(env_maker(spec), load_run_policy(tmp_path / "run", "best"), 2, seed=100_000)
    assert returns.tolist() == pytest.approx(result["best"]["returns"])
    with pytest.raises(ValueError, match="crash_flag is LunarLander's"):
        RunSpec.for_task("CartPole-v1", "gail", demos="x.npz", crash_flag=True)


def test_absorbing_is_refused_where_it_does_not_apply(demos_file):
    with pytest.raises(ValueError, match="not to the no-terminal variant"):
        RunSpec.for_task("LunarLander", "gail", demos="x.npz", variant="no-terminal", absorbing=True)
    with pytest.raises(ValueError, match="not to BC"):
        tiny_spec(demos_file, "bc", absorbing=True)
    with pytest.raises(ValueError, match="LunarLander's"):
        tiny_spec(demos_file, "gail", variant="goal-terminal")


def test_demonstrations_stored_subsampled_are_not_subsampled_twice(cartpole_demos, tmp_path):
    from sb3_sail.experiments.run_demos import training_demos

    stored = tmp_path / "stored.npz"
    cartpole_demos.subsample(5, seed=0).save(stored)  # metadata: subsample_every = 5
    _, used = training_demos(tiny_spec(stored, "gail", subsample=5))
    assert len(used) == 200  # 2 trajectories of 100 stored pairs, kept as they are
    _, used = training_demos(tiny_spec(stored, "gail", subsample=10))
    assert len(used) == 100
    with pytest.raises(ValueError, match="stored subsampled every 5; subsample=7"):
        training_demos(tiny_spec(stored, "gail", subsample=7))


def test_demonstrations_without_returns_finish_with_an_unknown_expert(cartpole_demos, tmp_path, capsys):
    demos = tmp_path / "no_returns.npz"
    from sb3_sail import Demonstrations

    d = cartpole_demos
    Demonstrations(obs=d.obs, acts=d.acts, lengths=d.lengths, terminal=d.terminal).save(demos)
    result = train(tiny_spec(demos, "gail", total_steps=1024), tmp_path / "run")
    assert "expert's score is unknown" in capsys.readouterr().out
    assert result["expert"] == {"mean": None, "std": None, "episodes": None}
    assert (tmp_path / "run" / "result.json").exists()


def test_a_run_that_ends_unlearned_says_so_from_its_evaluations(demos_file, tmp_path):
    from sb3_sail import CollapseWarning

    # no cloned start: 1,024 steps of GAIL leave CartPole's pole falling within a few dozen steps
    with pytest.warns(CollapseWarning, match="has not learned the task"):
        result = train(tiny_spec(demos_file, "gail", clone_steps=0, total_steps=1024), tmp_path / "run")
    [report] = [r for r in result["collapse"] if r["kind"] == "unlearned"]
    last, random = result["curve"][-1][1], result["random"]["mean"]
    assert f"at {(last - random) / (500 - random):.2f} of the demonstrations' return" in report["message"]
    assert report["at"] == 1024
    # a cloned start balances the pole: nothing to say
    with warnings.catch_warnings():
        warnings.simplefilter("error", CollapseWarning)
        learned = train(tiny_spec(demos_file, "gail"), tmp_path / "cloned")
    assert learned["curve"][-1][1] == 500 and learned["collapse"] == []


def test_absorbing_from_the_command_line_reaches_the_run(lunar_demos, tmp_path):
    from sb3_sail.experiments.cli import main

    demos = tmp_path / "lunar.npz"
    lunar_demos.save(demos)
    run = tmp_path / "run"
    settings = ["n_envs=2", "n_trajectories=2", "eval_every=512", "eval_episodes=1", "final_episodes=1", "absorbing=true"]
    assert (
        main(
            [
                "train",
                "--task",
                "LunarLander",
                "--method",
                "gail",
                "--demos",
                str(demos),
                "--steps",
                "512",
                "--out",
                str(run),
                "--no-progress",
                "--set",
                *settings,
            ]
        )
        == 0
    )
    assert run_settings(json.loads((run / "spec.json").read_text()))["absorbing"] is True


def test_demo_seed_holds_the_demonstrations_fixed_while_the_seed_varies(demos_file):
    from sb3_sail.experiments.run_demos import training_demos

    def pairs(**kwargs):
        return training_demos(tiny_spec(demos_file, "gail", subsample=10, **kwargs))[1].obs

    assert not np.array_equal(pairs(seed=0), pairs(seed=1))  # by default the seed picks the offsets
    np.testing.assert_array_equal(pairs(seed=1, demo_seed=0), pairs(seed=0))
    np.testing.assert_array_equal(pairs(seed=0, demo_seed=1), pairs(seed=1))
    with pytest.raises(ValueError, match="demo_seed must be an integer or null"):
        tiny_spec(demos_file, "gail", demo_seed="two")


def test_cloned_start_balances_before_any_adversarial_update(demos_file, tmp_path):
    # the first evaluation comes after one rollout (1024 steps): too early for the reward to
    # have taught anything, so a policy that balances then owes it to the cloned start
    cloned = train(tiny_spec(demos_file, "gail", total_steps=1024, eval_episodes=3, clone_steps=1000), tmp_path / "cloned")
    plain = train(tiny_spec(demos_file, "gail", total_steps=1024, eval_episodes=3), tmp_path / "plain")  # not on CartPole
    assert cloned["curve"][0][1] >= 400 > plain["curve"][0][1]
    with pytest.raises(ValueError, match="clone_steps initialises an adversarial run"):
        tiny_spec(demos_file, "bc", clone_steps=10)


def test_bc_reg_clones_after_each_policy_update_but_the_first_rollout(demos_file, tmp_path, monkeypatch):
    from sb3_sail.pretrain import PolicyCloner

    fits = []
    fit = PolicyCloner.fit
    monkeypatch.setattr(PolicyCloner, "fit", lambda self, steps, *args: fits.append(steps) or fit(self, steps, *args))
    cloned = {"total_steps": 2048, "eval_episodes": 1, "clone_steps": 1000, "pull_steps": 7}
    train(tiny_spec(demos_file, "gail", **cloned), tmp_path / "pulled")
    assert fits == [1000, 7]  # the cloned start, then one pull between the two rollouts
    fits.clear()
    train(tiny_spec(demos_file, "gail", **cloned, pull_fade=1024), tmp_path / "faded")
    assert fits == [1000]  # the pull's learning rate reached 0 at the second rollout's 1024 steps
    with pytest.raises(ValueError, match="pull_fade needs pull_steps > 0"):
        tiny_spec(demos_file, "gail", pull_fade=1000)
    with pytest.raises(ValueError, match="not BC or off-policy"):
        tiny_spec(demos_file, "bc", pull_steps=10)
    with pytest.raises(ValueError, match="pull_steps must be an integer >= 0"):
        tiny_spec(demos_file, "gail", pull_steps=-1)


def tiny_sac_spec(demos_file, method: str, **overrides) -> RunSpec:
    settings = dict(
        demos=str(demos_file),
        n_trajectories=3,
        subsample=5,
        total_steps=600,
        eval_every=300,
        eval_episodes=1,
        final_episodes=1,
        algo="sac",
        algo_kwargs={"learning_starts": 100, "policy_kwargs": {"net_arch": [32, 32]}},
        reward_kwargs={"red_kwargs": FAST_RED} if method in ("red", "sail", "sail-b") else {},
    )
    return RunSpec.for_task("Pendulum-v1", method, **{"seed": 0, **settings, **overrides})


@pytest.fixture
def pendulum_demos_file(pendulum_demos, tmp_path):
    path = tmp_path / "pendulum.npz"
    pendulum_demos.save(path)
    return path


def test_off_policy_run_resumes_with_its_replay_buffer_and_reward(pendulum_demos_file, tmp_path, capsys):
    spec = tiny_sac_spec(pendulum_demos_file, "sail-b")
    assert (spec.algo.n_envs, spec.algo.normalize, spec.recipe.clone_steps) == (1, False, 0)  # DAC's setting, not TRPO's
    whole = train(spec, tmp_path / "whole")
    assert train(spec, tmp_path / "cut", checkpoint_every_steps=300, callback=StopAt(300)) is None
    assert (tmp_path / "cut" / "checkpoint" / "replay_buffer.pkl").exists()
    assert not (tmp_path / "whole" / "best" / "replay_buffer.pkl").exists()  # only resuming needs it
    resumed = train(spec, tmp_path / "cut")
    assert "resuming Pendulum-v1/sail-b-sac/seed_0 from 300 steps" in capsys.readouterr().out
    # one discriminator step per environment step from learning_starts, across the stop
    assert whole["disc_updates"] == resumed["disc_updates"] == 500
    # SB3 stops before it stores or trains on the step that returned False: that one step is lost
    assert resumed["policy_updates"] == whole["policy_updates"] - 1 == 499
    assert resumed["steps"] == 600 and [p[0] for p in resumed["curve"]] == [300, 600]
    assert whole["spec"]["algo"]["name"] == "sac"
    # a row of training episodes per ended episode (Pendulum's last 200 steps), not per step
    assert [row[0] for row in whole["train_episodes"]] == [200, 400, 600]


def test_off_policy_with_absorbing_states_trains_and_evaluates(tmp_path):
    pytest.importorskip("mujoco")
    from sb3_sail import load_demos

    path = tmp_path / "hopper.npz"
    load_demos("shipped:Hopper-v4").take(3).save(path)
    spec = RunSpec.for_task(
        "Hopper-v4", "gail", 0, demos=str(path), n_trajectories=3, total_steps=400, eval_every=400, eval_episodes=1,
        final_episodes=1, algo="td3", absorbing=True, algo_kwargs={"learning_starts": 100},
    )  # fmt: skip
    result = train(spec, tmp_path / "run")
    assert result["steps"] == 400 and result["disc_updates"] == 300
    assert len(result["final"]["returns"]) == 1


def test_off_policy_refuses_cloning(pendulum_demos_file):
    with pytest.raises(ValueError, match="no clone_steps"):
        tiny_sac_spec(pendulum_demos_file, "gail", clone_steps=100)
    with pytest.raises(ValueError, match="BC is its own method"):
        tiny_sac_spec(pendulum_demos_file, "bc")


def test_off_policy_discriminator_steps_every_train_freq_environment_steps(pendulum_demos_file, tmp_path):
    assert tiny_sac_spec(pendulum_demos_file, "gail").reward.train_freq == 1  # DAC's, whatever the task's on-policy n_G
    result = train(tiny_sac_spec(pendulum_demos_file, "gail", train_freq=4), tmp_path / "run")
    # steps 101..600 after learning_starts=100; a discriminator step on every 4th
    assert result["disc_updates"] == 125 and result["policy_updates"] == 500


def test_crossq_runs_where_sb3_contrib_has_it_and_is_refused_in_one_line_where_not(pendulum_demos_file, tmp_path, monkeypatch):
    from sb3_sail.experiments import hyperparams

    if "crossq" in hyperparams.ALGO_CLASSES:  # sb3-contrib >= 2.6: CI's newest stage
        result = train(tiny_sac_spec(pendulum_demos_file, "gail", algo="crossq"), tmp_path / "run")
        assert result["spec"]["algo"]["name"] == "crossq" and result["steps"] == 600 and result["disc_updates"] == 500
        assert (tmp_path / "run" / "best" / "model.zip").exists()
        monkeypatch.delitem(hyperparams.ALGO_CLASSES, "crossq")
    with pytest.raises(ValueError, match=r"CrossQ, in sb3-contrib >= 2.6.*pip install \"sb3-contrib>=2.6\""):
        tiny_sac_spec(pendulum_demos_file, "gail", algo="crossq")


def test_sbx_crossq_trains_and_resumes_where_sbx_is_installed_and_is_refused_in_one_line_where_not(
    pendulum_demos_file, tmp_path
):
    algo = "sbx-crossq"
    try:
        import sbx
    except ImportError:  # imitation's pinned stack: CI's first stage
        with pytest.raises(ValueError, match=r"is SBX's .* \(JAX\): pip install sbx-rl"):
            tiny_sac_spec(pendulum_demos_file, "sail-b", algo=algo)
        return
    spec = tiny_sac_spec(pendulum_demos_file, "sail-b", algo=algo)
    assert train(spec, tmp_path / "run", checkpoint_every_steps=300, callback=StopAt(300)) is None
    result = train(spec, tmp_path / "run")  # resumed, its replay buffer and reward model with it
    assert result["spec"]["algo"]["name"] == algo and result["steps"] == 600
    assert result["disc_updates"] == 500  # a discriminator step per environment step from learning_starts
    assert type(sbx.CrossQ.load(tmp_path / "run" / "best" / "model.zip")).__module__.startswith("sbx")
    returns = evaluate(env_maker(RunSpec.from_dict(result["spec"])), load_run_policy(tmp_path / "run", "final"), 2, seed=0)
    assert len(returns) == 2 and np.all(np.isfinite(returns))


def test_the_reward_sees_the_sampled_action_only_with_raw_actions(pendulum_demos, tmp_path, monkeypatch):
    demos_file = tmp_path / "pendulum.npz"
    pendulum_demos.save(demos_file)
    largest, results = {}, {}
    seen = [0.0]  # the largest |action| the reward was given
    components = SAILReward.components

    def watched(self, obs, acts):
        seen[0] = max(seen[0], float(np.abs(acts).max()))
        return components(self, obs, acts)

    monkeypatch.setattr(SAILReward, "components", watched)
    for raw in (False, True):
        spec = RunSpec.for_task(
            "Pendulum-v1",
            "gail",
            demos=str(demos_file),
            sampled_actions=raw,
            n_trajectories=2,
            subsample=5,
            total_steps=1024,
            n_envs=2,
            eval_every=1024,
            eval_episodes=1,
            final_episodes=2,
            clone_steps=0,
            algo_kwargs={"policy_kwargs": {"log_std_init": 1.5}},  # std 4.5 against Pendulum's bound of 2
        )
        seen[0] = 0.0
        results[raw] = train(spec, tmp_path / f"raw_{raw}")
        largest[raw] = seen[0]
    assert largest[True] > 2.0 >= largest[False]
    assert np.isfinite(results[True]["final"]["returns"]).all()
    # the random policy that normalises scores samples the task's bounds, not the wide declared space
    assert results[True]["random"] == results[False]["random"]


def test_the_reward_of_a_run_sees_the_expert_actions_as_the_environment_ran_them_unless_asked_otherwise(tmp_path):
    rng = np.random.default_rng(0)
    path = tmp_path / "pendulum.npz"
    Demonstrations.from_arrays(rng.normal(size=(40, 3)), rng.normal(size=(40, 1)) * 3, [20, 20]).save(path)
    settings = dict(demos=str(path), n_trajectories=2, subsample=1, sampled_actions=True, total_steps=64, n_envs=1)
    settings.update(algo="ppo", algo_kwargs={"n_steps": 32, "batch_size": 32}, eval_every=64, eval_episodes=1)
    settings.update(final_episodes=1, reward_kwargs={"red_kwargs": FAST_RED})
    seen = {}
    for actions in ("executed", "recorded"):
        spec = RunSpec.for_task("Pendulum-v1", "sail-b", expert_actions=actions, **settings)
        with pytest.warns(UserWarning, match="outside the action space's bounds"):
            train(spec, tmp_path / actions)
        seen[actions] = SAILReward.load(tmp_path / actions / "checkpoint" / "reward.pt").expert_demos.acts
    assert np.abs(seen["recorded"]).max() > 2.0 and np.abs(seen["executed"]).max() == 2.0
    np.testing.assert_array_equal(seen["executed"], np.clip(seen["recorded"], -2.0, 2.0))


def test_every_check_runs_on_all_the_demonstrations_before_any_is_cut_or_clipped(pendulum_demos, tmp_path):
    import dataclasses

    from sb3_sail.experiments.run_demos import training_demos

    def spec_of(demos, **overrides):
        path = tmp_path / "d.npz"
        demos.save(path)
        settings = dict(demos=str(path), n_trajectories=2, subsample=1, sampled_actions=True, expert_actions="executed")
        return RunSpec.for_task("Pendulum-v1", "gail", seed=0, **{**settings, **overrides})

    # actions 100x too large: warned about before they are clipped to the bounds
    scaled = dataclasses.replace(pendulum_demos, acts=pendulum_demos.acts * 100)
    with pytest.warns(UserWarning, match=r"outside the action space's bounds \(Box\(-2.0, 2.0"):
        training_demos(spec_of(scaled))
    # another task's demonstrations: refused by name; of another shape: refused before the clipping reshapes them
    other = dataclasses.replace(pendulum_demos, metadata={**pendulum_demos.metadata, "env_id": "HalfCheetah-v4"})
    with pytest.raises(ValueError, match="recorded on HalfCheetah-v4, but are used on Pendulum-v1"):
        training_demos(spec_of(other))
    wide = dataclasses.replace(pendulum_demos, acts=np.repeat(pendulum_demos.acts, 3, axis=1))
    with pytest.raises(ValueError, match=r"does not fit Pendulum-v1: .*actions have shape \(3,\) per pair"):
        training_demos(spec_of(wide))
    # a NaN in a trajectory the run does not use is still found
    broken = pendulum_demos.obs.copy()
    broken[-1, 0] = np.nan
    with pytest.raises(ValueError, match="observations contain NaN"):
        training_demos(spec_of(dataclasses.replace(pendulum_demos, obs=broken)))


def test_the_experts_evaluation_without_its_std_is_read(pendulum_demos):
    import dataclasses

    from sb3_sail.experiments.run_demos import expert_return

    meta = {k: v for k, v in pendulum_demos.metadata.items() if k != "expert_return_std"}
    demos = dataclasses.replace(pendulum_demos, metadata={**meta, "expert_return_mean": -150.0})
    assert expert_return(demos) == {"mean": -150.0, "std": None, "episodes": meta.get("expert_eval_episodes")}


def test_a_task_without_a_paper_setting_learns_from_every_pair_it_was_given(pendulum_demos, tmp_path, capsys):
    from sb3_sail.experiments.run_demos import training_demos

    path = tmp_path / "mine.npz"
    pendulum_demos.save(path)
    spec = RunSpec.for_task("Pendulum-v1", "sail-b", 0, demos=str(path))
    assert (spec.demos.n_trajectories, spec.demos.subsample) == (0, 1)  # not the paper's 4 trajectories, every 20th pair
    demos, used = training_demos(spec)
    assert len(used) == len(demos) == 2000
    # the paper's protocol stays on the paper's tasks
    hopper = RunSpec.for_task("Hopper-v4", "sail-b", 0)
    assert (hopper.demos.n_trajectories, hopper.demos.subsample) == (4, 20)
    with pytest.raises(ValueError, match="n_trajectories must be >= 0"):
        RunSpec.for_task("Pendulum-v1", "sail-b", 0, demos=str(path), n_trajectories=-1)


# ---------------------------------------------------------------- the runner trains what the plug-in does
class TrainingStart(BaseCallback):
    """Keeps what a training run starts with (the model and its callbacks), then stops it at its first step."""

    def _on_training_start(self) -> None:
        self.callbacks = list(self.locals["callback"].callbacks)

    def _on_step(self) -> bool:
        return False

    def first(self, kind: type) -> object:
        return next(c for c in self.callbacks if isinstance(c, kind))


def _readme_snippet() -> str:
    import re
    from pathlib import Path

    readme = (Path(__file__).parent.parent / "README.md").read_text()
    return re.findall(r"```python\n(.*?)```", readme, re.S)[0]


def _setup_of(start: TrainingStart, model) -> dict:
    """:return: what makes the setup of a run: the reward's settings, the actions it sees, the callbacks' parameters"""
    from stable_baselines3.common.vec_env import VecNormalize

    from sb3_sail import SAILCallback, SAILReplayCallback

    on_policy = any(isinstance(c, SAILCallback) for c in start.callbacks)
    sail = start.first(SAILCallback if on_policy else SAILReplayCallback)
    reward = sail.reward_model
    setup = {
        "method": reward.method,
        "disc": None if reward.disc is None else reward.disc.config,
        "disc_lr": None if reward.disc is None else reward.disc.optimizer.param_groups[0]["lr"],
        "red": None if reward.red is None else reward.red.config,
        "support_inputs": reward.support_inputs,
        "absorbing": reward.absorbing,
        "reward_actions": reward.action_space,  # wider than the task's where it sees the sampled actions
        "expert_obs": reward.expert_demos.obs.tolist(),
        "expert_acts": reward.expert_demos.acts.tolist(),
        "model_actions": model.action_space,
        "collapse": sail.collapse_monitor is not None,
    }
    if on_policy:
        normalize = unwrap_vec_wrapper(model.get_env(), VecNormalize)
        pull = sail.pull
        setup.update(
            sampled_from_rollouts=sail.wrapper.sampled_from_rollouts,
            schedule=(sail.train_freq, sail.rollouts or sail.train_freq, sail.batch_size, sail.epochs),
            batch_rewards=sail.batches_rewards,
            recipe=sail.recipe(),
            pull=None if pull is None else (pull.gradient_steps, pull.decay_steps, pull.batch_size, pull.learning_rate),
            normalize=None if normalize is None else (normalize.norm_obs, normalize.norm_reward),
        )
    else:
        setup.update(schedule=(sail.train_freq, sail.gradient_steps, sail.batch_size, sail.recent, sail.learning_starts))
    return setup


def _runner_setup(tmp_path, task, method, **overrides) -> dict:
    start = TrainingStart()
    spec = RunSpec.for_task(task, method, seed=0, total_steps=2048, eval_every=1024, eval_episodes=1, **overrides)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        assert train(spec, tmp_path / "run", callback=start) is None  # stopped at its first step
    return _setup_of(start, start.model)


def test_the_readme_snippet_and_sb3_sail_train_make_the_same_hopper_setup(tmp_path):
    pytest.importorskip("mujoco")
    start = TrainingStart()
    code = _readme_snippet().replace("callback=venv.callback()", "callback=[venv.callback(), start]")
    code = code.replace('method="sail-b"', 'method="sail-b", red_kwargs=FAST_RED')  # a faster fit, on both sides
    scope = {"start": start, "FAST_RED": FAST_RED}
    exec(code.replace("1_000_000", "1024"), scope)
    snippet = _setup_of(start, scope["model"])
    assert snippet == _runner_setup(tmp_path, "Hopper-v4", "sail-b", reward_kwargs={"red_kwargs": FAST_RED})
    # the recipe's pieces are all there: the test would not pass on an empty setup
    assert snippet["sampled_from_rollouts"] and snippet["pull"] is not None and snippet["normalize"] == (True, False)


def test_the_plug_in_and_sb3_sail_train_make_the_same_lunar_lander_setup(tmp_path):
    pytest.importorskip("Box2D")
    from stable_baselines3.common.env_util import make_vec_env

    from sb3_sail import load_demos, lunar_lander_id
    from sb3_sail.experiments.run_demos import training_demos

    _, demos = training_demos(RunSpec.for_task("LunarLander", "sail-b"))
    assert demos.n_trajectories == 10 and len(demos) == int(load_demos("shipped:LunarLander").lengths[:10].sum())
    start = TrainingStart()
    venv = VecSAILWrapper(make_vec_env(lunar_lander_id(), n_envs=8), demos, method="sail-b", red_kwargs=FAST_RED)
    model = TRPO("MlpPolicy", venv, n_steps=128)
    model.learn(1024, callback=[venv.callback(), start])
    plug_in = _setup_of(start, model)
    assert plug_in == _runner_setup(tmp_path, "LunarLander", "sail-b", reward_kwargs={"red_kwargs": FAST_RED})
    assert plug_in["pull"] == (10, None, 64, 1e-3) and plug_in["recipe"].clone_steps == 1000


def test_the_plug_in_and_sb3_sail_train_make_the_same_off_policy_setup(tmp_path, pendulum_demos):
    import gymnasium as gym
    from stable_baselines3 import SAC

    from sb3_sail import SAILReplayBuffer, SAILReplayCallback

    path = tmp_path / "pendulum.npz"
    pendulum_demos.take(2).save(path)  # the support's fit is most of the test's time
    start = TrainingStart()
    model = SAC("MlpPolicy", gym.make("Pendulum-v1"), replay_buffer_class=SAILReplayBuffer, seed=0)  # getting_started's
    model.learn(1024, callback=[SAILReplayCallback(expert_demos=str(path)), start])
    plug_in = _setup_of(start, model)
    runner = _runner_setup(
        tmp_path, "Pendulum-v1", "sail-b", demos=str(path), algo="sac", algo_kwargs={"learning_starts": 100}
    )
    assert plug_in == runner
    assert plug_in["disc"]["grad_penalty"] == 10.0


def test_the_tasks_keyword_arguments_reach_training_evaluation_and_the_report():
    pytest.importorskip("mujoco")
    from sb3_sail.experiments.environments import training_env_maker
    from sb3_sail.experiments.report import describe_setup

    # an older Ant's observations: 111 dimensions with the contact forces, 27 without
    spec = RunSpec.for_task("Ant-v4", "sail-b", env_kwargs={"use_contact_forces": True})
    for make in (env_maker(spec), training_env_maker(spec)):
        with make() as env:
            assert env.observation_space.shape == (111,)
    with env_maker(RunSpec.for_task("Ant-v4", "sail-b"))() as env:
        assert env.observation_space.shape == (27,)
    words = describe_setup({"spec": spec.to_dict(), "demo_pairs": 200})
    assert "on Ant-v4 with use_contact_forces=True" in words
    with pytest.raises(ValueError, match="env_kwargs must be a mapping"):
        RunSpec.for_task("Ant-v4", "sail-b", env_kwargs="use_contact_forces")
