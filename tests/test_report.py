import csv
import shutil

import numpy as np
import pytest
from report_fixtures import fake_result, three_runs, write_runs

from sb3_sail.experiments.report import write_report
from sb3_sail.experiments.spec import RunSpec


def test_write_report_from_run_folders(tmp_path):
    path = write_report(write_runs(three_runs(), tmp_path / "bench"), tmp_path / "out", title="Test", reps=200)
    text = path.read_text()
    assert text.startswith("# Test") and "3 finished runs" in text and "## Hopper-v4" in text
    assert (
        "- GAIL: TRPO, 4 expert trajectories subsampled every 20 (200 pairs); "
        "discriminator: 3 gradient steps every 3 iterations; policy cloned first (1000 steps), 10 cloning steps "
        "after each policy update (fading to none at 200,000 steps); environment" in text
    )
    for figure in ("curves.png", "histograms.png"):
        assert (tmp_path / "out" / figure).stat().st_size > 10_000
    with open(tmp_path / "out" / "results.csv") as f:
        rows = list(csv.DictReader(f))
    assert [(r["method"], r["seed"], r["final_mean"]) for r in rows] == [
        ("gail", "0", "900.0"),
        ("gail", "1", "400.0"),
        ("sail-b", "0", "2900.0"),
    ]


def test_the_report_regenerates_from_its_data_alone(tmp_path):
    made = write_report(write_runs(three_runs(), tmp_path / "bench"), tmp_path / "out", title="Test", reps=200).read_text()
    shutil.rmtree(tmp_path / "bench")
    for name in ("README.md", "curves.png", "histograms.png"):
        (tmp_path / "out" / name).unlink()
    again = write_report(tmp_path / "out", reps=200).read_text()
    # the same tables, seeds, statistics and curves; only what needs the run folders (the histograms) is left out
    body = made.split("## Hopper-v4")[1].split("\n\n![return histograms]")[0]
    assert again.split("## Hopper-v4")[1].rstrip("\n") == body
    assert again.startswith("# Test") and f"`sb3-sail report {tmp_path / 'out'}`" in again
    assert (tmp_path / "out" / "curves.png").stat().st_size > 10_000 and not (tmp_path / "out" / "histograms.png").exists()


def test_a_study_keeps_its_title_and_introduction_when_its_runs_are_reported_again(tmp_path):
    import yaml

    write_runs(three_runs(), tmp_path / "bench")
    write_report(tmp_path / "bench", tmp_path / "out", title="Kept", reps=200)
    meta = yaml.safe_load((tmp_path / "out" / "study.yaml").read_text())
    (tmp_path / "out" / "study.yaml").write_text(yaml.safe_dump({**meta, "intro": "What this study asks."}))
    text = write_report(tmp_path / "bench", tmp_path / "out", reps=200).read_text()
    assert text.startswith("# Kept\n\nWhat this study asks.\n")


@pytest.mark.parametrize(
    "spec, says",
    [
        (
            dict(task="LunarLander", crash_flag=True),
            "(200 pairs); crash flag in the observation (the paper's numbers are without it); discriminator",
        ),
        (
            dict(task="Ant-v4", sampled_actions=True, expert_actions="recorded"),
            "pairs); the reward sees the agent's sampled actions, unclipped, and the expert's as recorded; disc",
        ),
        (
            dict(task="Ant-v4", sampled_actions=True),
            "unclipped, and the expert's clipped, as executed; discriminator",
        ),
        (
            dict(rollouts=1, clone_steps=0),
            "discriminator: one gradient step (the paper's) every 3 iterations; no cloned start",
        ),
        (
            dict(algo="sac", train_freq=1),
            "discriminator: one gradient step per environment step (DAC's schedule), gradient penalty 10, no cloned start",
        ),
        (
            dict(algo="sac", train_freq=10),
            "discriminator: one gradient step every 10 environment steps, gradient penalty 10, no cloned start",
        ),
        (
            dict(reward_kwargs={"disc_kwargs": {"grad_penalty": 5.0}}),
            "discriminator: 3 gradient steps every 3 iterations, gradient penalty 5; policy cloned first",
        ),
        (dict(task="LunarLander", pull_steps=10), "cloned first (1000 steps), 10 cloning steps after each policy update"),
        (dict(pull_steps=10, pull_fade=200_000), "10 cloning steps after each policy update (fading to none at 200,000"),
    ],
)
def test_report_says_what_settings_the_runs_had(tmp_path, spec, says):
    write_runs([fake_result("gail", 0, [1.0], [1.0], [1.0], **spec)], tmp_path / "bench")
    assert says in write_report(tmp_path / "bench", tmp_path / "out", reps=200).read_text()


def test_settings_that_differ_between_methods_are_given_per_method(tmp_path):
    runs = [fake_result("gail", 0, [1.0], [1.0], [1.0]), fake_result("sail-b", 0, [1.0], [1.0], [1.0], sampled_actions=True)]
    text = write_report(write_runs(runs, tmp_path / "bench"), tmp_path / "out", reps=200).read_text()
    assert "\n- GAIL: TRPO, 4 expert" in text and "\n- SAIL-b: TRPO, 4 expert" in text


def test_no_results(tmp_path):
    with pytest.raises(FileNotFoundError, match="No finished runs"):
        write_report(tmp_path, tmp_path / "out")


def test_goal_state_figure_from_reward_snapshots(lunar_demos, tmp_path):
    from conftest import FAST_RED
    from gymnasium import spaces

    from sb3_sail import SAILReward

    demos = tmp_path / "lunar.npz"
    lunar_demos.save(demos)
    model = SAILReward(
        spaces.Box(-np.inf, np.inf, (8,), np.float32), spaces.Discrete(4), lunar_demos, "red", red_kwargs=FAST_RED, seed=0
    )
    result = fake_result("red", 0, [200.0, 220.0], [100.0, 120.0], [0.0, 100.0, 200.0])
    result["spec"] = RunSpec.for_task("LunarLander", "red", 0, demos=str(demos), variant="no-terminal").to_dict()
    folder = write_runs([result], tmp_path / "bench")
    (run,) = folder.glob("*/*/seed_0")
    (run / "best").mkdir()
    model.save(run / "best" / "reward.pt")
    text = write_report(tmp_path / "bench", tmp_path / "out", reps=200).read_text()
    assert "## LunarLander-no-terminal" in text and "| LunarLander-no-terminal | RED |" in text
    assert "-39.3 ± 24.4" in text  # the paper's no-terminal RED
    assert (tmp_path / "out" / "goal_rewards.png").stat().st_size > 10_000
    # kept as data: the study's own report draws it again without the run folders or their reward models
    import shutil

    row = "| LunarLander-no-terminal | RED | 0 | "
    assert row in text and (tmp_path / "out" / "goal_rewards.csv").is_file()
    shutil.rmtree(tmp_path / "bench")
    (tmp_path / "out" / "goal_rewards.png").unlink()
    again = write_report(tmp_path / "out", tmp_path / "again", reps=200).read_text()
    assert [line for line in again.splitlines() if line.startswith(row)] == [
        line for line in text.splitlines() if line.startswith(row)
    ]
    assert (tmp_path / "again" / "goal_rewards.png").stat().st_size > 10_000


def test_report_gives_iqm_and_intervals_from_its_results_csv(tmp_path):
    pytest.importorskip("rliable")
    from sb3_sail.experiments.aggregate import interval_estimates, score_sets
    from sb3_sail.experiments.study import read_study

    walker = [
        fake_result(m, s, [f], [f], [f], task="Walker2d-v4")
        for m, s, f in (("gail", 0, 600.0), ("gail", 1, 2400.0), ("sail-b", 0, 2700.0))
    ]
    write_runs(three_runs() + walker, tmp_path / "bench")
    text = write_report(tmp_path / "bench", tmp_path / "out", reps=500).read_text()
    rows = read_study(tmp_path / "out").rows
    across = interval_estimates(score_sets(rows)["all tasks"], reps=500)
    # gail's four runs score 0.3, 0.133 (Hopper) and 0.2, 0.8 (Walker2d): their IQM drops the lowest and the highest
    assert across["gail"]["IQM"].point == pytest.approx((0.2 + 0.3) / 2)
    assert across["gail"]["Mean"].point == pytest.approx((0.3 + 0.4 / 3 + 0.2 + 0.8) / 4)
    assert f"| GAIL | 2 | 4 | {across['gail']['Median']} | {across['gail']['IQM']} | {across['gail']['Mean']} |" in text
    hopper = interval_estimates(score_sets(rows, per_task=True)["Hopper-v4"], reps=500, names=("IQM",))
    assert f"| GAIL | 650.0 ± 250.0 | 0.22 | {hopper['gail']['IQM']} | 1650.0 ± 550.0 |" in text
    assert (tmp_path / "out" / "aggregate.png").stat().st_size > 10_000


def test_report_without_rliable_says_which_extra_to_install(tmp_path, monkeypatch):
    monkeypatch.setitem(__import__("sys").modules, "rliable", None)
    text = write_report(write_runs(three_runs(), tmp_path / "bench"), tmp_path / "out", reps=200).read_text()
    assert 'pip install "sb3-sail[stats]"' in text and "IQM" not in text.split("## Hopper-v4")[1].splitlines()[4]


def test_runs_added_to_a_study_join_its_data_and_replace_their_own(tmp_path):
    from sb3_sail.experiments.study import read_study

    write_report(write_runs(three_runs(), tmp_path / "first"), tmp_path / "study", title="Kept", reps=200)
    again = [fake_result("sail-b", 0, [100.0], [100.0], [100.0]), fake_result("sail-b", 1, [3000.0], [3000.0], [3000.0])]
    write_report(write_runs(again, tmp_path / "second"), tmp_path / "study", reps=200, add=True)
    study = read_study(tmp_path / "study")
    assert study.title == "Kept"
    assert [(r["method"], r["seed"], r["final_mean"]) for r in study.rows] == [
        ("gail", 0, 900.0),
        ("gail", 1, 400.0),
        ("sail-b", 0, 100.0),  # the new run of the same seed replaces the old one
        ("sail-b", 1, 3000.0),
    ]
    assert sorted({(c["method"], c["seed"]) for c in study.curves}) == [("gail", 0), ("gail", 1), ("sail-b", 0), ("sail-b", 1)]
    assert [c["eval_mean"] for c in study.curves if c["method"] == "sail-b" and c["seed"] == 0] == [100.0]


def test_runs_a_table_would_pool_must_share_their_settings(tmp_path):
    """Seeds of another algorithm or setting once averaged silently into one row."""
    from sb3_sail.experiments.report import study_from_runs

    mixed = [fake_result("sail-b", 0, [1.0], [1.0], [1.0]), fake_result("sail-b", 1, [2.0], [2.0], [2.0], pull_steps=5)]
    with pytest.raises(
        ValueError, match=r"Hopper-v4 sail-b \(trpo, 3,000 steps\) with seeds 0 and 1 differ in pull_steps \(10 and 5\)"
    ):
        study_from_runs(mixed, "t")
    twice = [fake_result("sail-b", 0, [1.0], [1.0], [1.0]), fake_result("sail-b", 0, [2.0], [2.0], [2.0])]
    with pytest.raises(ValueError, match=r"Two runs of Hopper-v4 sail-b .* have seed 0"):
        study_from_runs(twice, "t")
    # another algorithm or budget is another row, with its own setup line
    apart = [fake_result("sail-b", 0, [1.0], [1.0], [1.0]), fake_result("sail-b", 0, [2.0], [2.0], [2.0], algo="sac")]
    study = study_from_runs(apart, "t")
    assert {r["algo"] for r in study.rows} == {"trpo", "sac"}
    assert "SAIL-b (SAC)" in study.setup["Hopper-v4"] and "SAIL-b (TRPO)" in study.setup["Hopper-v4"]


def test_the_seeds_a_collapse_monitor_spoke_on_are_marked_and_kept_in_the_study(tmp_path):
    from sb3_sail.experiments.study import read_study

    runs = three_runs()
    runs[1]["collapse"] = [{"kind": "support", "at": 210_944, "message": "..."}]
    write_runs(runs, tmp_path / "bench")
    text = write_report(tmp_path / "bench", tmp_path / "out", reps=200).read_text()
    assert "| Hopper-v4 | GAIL | 0.30 | 0.13† |" in text
    assert "† the run's collapse monitor reported (" in text
    study = read_study(tmp_path / "out")
    assert [r["collapse"] for r in study.rows if r["method"] == "gail"] == ["", "support@210944"]
    # a study written before the column reads as one where nothing was reported
    csv = tmp_path / "out" / "results.csv"
    csv.write_text("\n".join(",".join(line.split(",")[:-1]) for line in csv.read_text().splitlines()) + "\n")
    assert all(r["collapse"] == "" for r in read_study(tmp_path / "out").rows)


def test_a_method_added_with_other_settings_gets_its_own_settings_line(tmp_path):
    from sb3_sail.experiments.study import read_study

    sail = [fake_result("sail-b", seed, [2900.0], [2900.0], [2900.0]) for seed in (0, 1)]
    write_report(write_runs(sail, tmp_path / "sail"), tmp_path / "study", reps=200)
    [alone] = read_study(tmp_path / "study").setup.values()
    assert not alone.startswith("- ")  # one method: one unlabelled line
    gail = [fake_result("gail", seed, [900.0], [900.0], [900.0]) for seed in (0, 1)]
    write_report(write_runs(gail, tmp_path / "gail"), tmp_path / "study", reps=200, add=True)
    [both] = read_study(tmp_path / "study").setup.values()
    sail_line, gail_line = both.splitlines()
    assert sail_line == f"- SAIL-b: {alone}" and gail_line.startswith("- GAIL: ") and "sampled_actions" not in gail_line


def test_adding_seeds_of_a_method_already_in_the_study_keeps_one_settings_line_per_method(tmp_path):
    """Each ``--add`` of another seed once appended its method's line again."""
    from sb3_sail.experiments.study import read_study

    first = [fake_result("sail-b", 0, [2900.0], [2900.0], [2900.0]), fake_result("gail", 0, [900.0], [900.0], [900.0])]
    write_report(write_runs(first, tmp_path / "first"), tmp_path / "study", reps=200)
    [before] = read_study(tmp_path / "study").setup.values()
    for method, seed in (("sail-b", 1), ("gail", 1), ("sail-b", 2)):  # one method at a time, as a queue of runs adds them
        more = [fake_result(method, seed, [1000.0], [1000.0], [1000.0])]
        write_report(write_runs(more, tmp_path / f"{method}{seed}"), tmp_path / "study", reps=200, add=True)
    [after] = read_study(tmp_path / "study").setup.values()
    assert after == before and sorted(line.split(":")[0] for line in after.splitlines()) == ["- GAIL", "- SAIL-b"]


def test_runs_on_a_second_set_of_demonstrations_are_a_task_of_their_own(tmp_path):
    pytest.importorskip("rliable")
    from sb3_sail.experiments.aggregate import score_sets
    from sb3_sail.experiments.study import read_study

    write_report(write_runs(three_runs(), tmp_path / "shipped"), tmp_path / "study", reps=200)
    other = [fake_result(m, 0, [f], [f], [f], demos="shipped:Hopper-v4/b") for m, f in (("gail", 600.0), ("sail-b", 2700.0))]
    text = write_report(write_runs(other, tmp_path / "b"), tmp_path / "study", reps=200, add=True).read_text()
    assert "## Hopper-v4\n" in text and "## Hopper-v4-demos-b\n" in text
    rows = read_study(tmp_path / "study").rows
    assert [(r["variant"], r["method"], r["seed"]) for r in rows] == [
        ("default", "gail", 0), ("default", "gail", 1), ("default", "sail-b", 0),
        ("demos-b", "gail", 0), ("demos-b", "sail-b", 0),
    ]  # fmt: skip
    # rliable's tasks across both sets: sail-b scores 2900/3000 on one and 2700/3000 on the other
    assert sorted(score_sets(rows, per_task=True)) == ["Hopper-v4", "Hopper-v4-demos-b"]
    sail = score_sets(rows)["all tasks"]["sail-b"]
    assert sail.tasks == ("Hopper-v4", "Hopper-v4-demos-b")
    assert np.concatenate(sail.per_task) == pytest.approx([2900 / 3000, 2700 / 3000])


def test_the_settings_line_names_each_off_policy_algorithm_and_its_discriminator_schedule():
    from sb3_sail.experiments.report import describe_setup

    for algo, name in (("sac", "SAC"), ("crossq", "CrossQ"), ("sbx-crossq", "SBX's CrossQ"), ("sbx-sac", "SBX's SAC")):
        result = fake_result("sail-b", 0, [1.0], [1.0], [1.0], algo="sac", train_freq=10)
        result["spec"]["algo"]["name"] = algo  # as an SBX run's result.json holds it, where SBX may not be installed
        line = describe_setup(result)
        assert line.startswith(f"{name}, 4 expert trajectories"), line
        assert "discriminator: one gradient step every 10 environment steps, gradient penalty 10, no cloned start" in line
    # the penalty the run had: the recipe's setting, or its disc_kwargs'
    unpenalised = describe_setup(fake_result("gail", 0, [1.0], [1.0], [1.0], algo="sac", grad_penalty=0.0))
    assert "environment step (DAC's schedule), no cloned start" in unpenalised
    given = {"disc_kwargs": {"grad_penalty": 5.0}}
    assert "every 3 iterations, gradient penalty 5;" in describe_setup(
        fake_result("gail", 0, [1.0], [1.0], [1.0], reward_kwargs=given)
    )


def test_runs_of_several_budgets_get_an_iqm_each_and_a_header_that_lists_them(tmp_path):
    import json

    pytest.importorskip("rliable")
    root = tmp_path / "bench"
    for steps, final in ((1024, 300.0), (2048, 1500.0), (40960, 2700.0)):
        result = fake_result("gail", 0, [final], [final], [final], total_steps=steps)
        folder = root / f"budget_{steps}" / "seed_0"
        folder.mkdir(parents=True)
        (folder / "result.json").write_text(json.dumps(result))
    text = write_report(root, tmp_path / "out", reps=200).read_text()
    assert "Runs of 1,024, 2,048 and 40,960 environment steps" in text
    for steps, score in ((1024, "0.10"), (2048, "0.50"), (40960, "0.90")):
        # each budget's IQM is its own run's score, not the last budget's
        assert f"| GAIL ({steps:,} steps) | " in text and f"| {score} [{score}, {score}] |" in text


def test_report_compares_each_method_with_the_baseline_per_task_and_across_tasks(tmp_path, capsys):
    from sb3_sail.experiments.cli import main

    walker = [
        fake_result(m, s, [f], [f], [f], task="Walker2d-v4")
        for m, s, f in (("gail", 0, 600.0), ("gail", 1, 2400.0), ("sail-b", 0, 2700.0), ("sail-b", 1, 2850.0))
    ]
    write_runs(three_runs() + walker, tmp_path / "bench")
    assert (
        main(["report", str(tmp_path / "bench"), "--out", str(tmp_path / "out"), "--baseline", "gail", "--reps", "500"]) == 0
    )
    printed = capsys.readouterr().out
    text = (tmp_path / "out" / "README.md").read_text()
    for where in (printed, text):
        assert "### SAIL-b against GAIL" in where and "| SAIL-b − GAIL [95% CI] | P(SAIL-b > GAIL) [95% CI] |" in where
        # Walker2d: 0.9, 0.95 against 0.2, 0.8; across tasks the mean of the tasks' differences
        assert "| Walker2d-v4 | +0.425 [" in where and "| all tasks | " in where
    assert (tmp_path / "out" / "performance_profile.png").stat().st_size > 5_000
    assert main(["report", str(tmp_path / "out"), "--baseline", "red"]) == 2
    assert "--baseline 'red' has no runs here" in capsys.readouterr().err
