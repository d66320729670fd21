import json

import numpy as np
import pytest

from sb3_sail.experiments.report import (
    load_results,
    markdown_table,
    summarize,
    training_episodes,
    variant_table,
    write_report,
)
from sb3_sail.experiments.spec import RunSpec


def fake_result(method: str, seed: int, best: list[float], final: list[float], curve: list[float]) -> dict:
    spec = RunSpec.for_task("Hopper-v4", method, seed, total_steps=3000)
    return {
        "spec": spec.to_dict(),
        "env_id": "Hopper-v4",
        "demo_pairs": 200,
        "expert": {"mean": 3000.0, "std": 10.0, "episodes": 50},
        "random": {"mean": 0.0, "std": 1.0, "returns": [0.0, 0.0]},
        "best": {"mean": float(np.mean(best)), "std": float(np.std(best)), "returns": best, "at": 1000},
        "final": {"mean": float(np.mean(final)), "std": float(np.std(final)), "returns": final},
        "curve": [[1000 * (i + 1), v, 0.0] for i, v in enumerate(curve)],
        "curve_unit": "steps",
    }


@pytest.fixture
def results():
    return [
        fake_result("gail", 0, [1000.0, 1200.0], [900.0, 900.0], [100.0, 500.0, 1100.0]),
        fake_result("gail", 1, [2000.0, 2400.0], [300.0, 500.0], [200.0, 700.0, 2200.0]),
        fake_result("sail-b", 0, [2900.0, 3100.0], [2800.0, 3000.0], [300.0, 900.0, 3000.0]),
    ]


def test_summary_numbers_equal_the_fixtures(results):
    gail = summarize(results)["Hopper-v4"]["gail"]
    assert gail.best_seed == 1 and gail.best == (2200.0, 200.0) and gail.best_seed_final == (400.0, 100.0)
    assert gail.seeds_best == (pytest.approx(1650.0), pytest.approx(550.0))  # seed means 1100 and 2200
    assert gail.seeds_final == (pytest.approx(650.0), pytest.approx(250.0))
    assert gail.normalized == pytest.approx(650.0 / 3000.0)  # of the mean over seeds of the final policy


def test_table_shows_those_numbers_with_the_papers(results):
    table = markdown_table("Hopper-v4", summarize(results)["Hopper-v4"], results)
    rows = {line.split(" | ")[0].strip("| "): line for line in table.splitlines()[2:]}
    assert list(rows) == ["GAIL", "SAIL-b", "expert", "random"]  # the paper's order, then references
    # the mean over seeds of the final policy first, normalised, then the best checkpoints
    assert (
        "| GAIL | 650.0 ± 250.0 | 0.22 | 1650.0 ± 550.0 | 2200.0 ± 200.0 (seed 1) | 400.0 ± 100.0 | 2 | 3826.5 ± 3.2 |"
        in rows["GAIL"]
    )
    assert "| SAIL-b | 2900.0 ± 0.0 | 0.97 |" in rows["SAIL-b"] and "| 1 | 3811.6 ± 3.8 |" in rows["SAIL-b"]


def test_write_report_from_run_folders(results, tmp_path):
    for r in results:
        folder = tmp_path / "bench" / r["spec"]["task"] / r["spec"]["method"] / f"seed_{r['spec']['seed']}"
        folder.mkdir(parents=True)
        (folder / "result.json").write_text(json.dumps(r))
    assert len(load_results(tmp_path / "bench")) == 3
    path = write_report(tmp_path / "bench", tmp_path / "out", title="Test")
    text = path.read_text()
    assert text.startswith("# Test") and "3 finished runs" in text and "## Hopper-v4" in text
    assert (
        "3,000 environment steps per run (TRPO), 4 expert trajectories subsampled every 20 (200 pairs); "
        "discriminator: 3 gradient steps every 3 iterations; policy cloned first (1000 steps); environment" in text
    )
    for figure in ("curves.png", "histograms.png"):
        assert (tmp_path / "out" / figure).stat().st_size > 10_000
    summary = json.loads((tmp_path / "out" / "summary.json").read_text())
    assert summary["Hopper-v4"]["sail-b"]["best"] == [3000.0, 100.0]
    import csv

    with open(tmp_path / "out" / "results.csv") as f:
        rows = list(csv.DictReader(f))
    assert list(
        rows[0]
    ) == "task,variant,method,algo,seed,total_steps,final_mean,final_std,best_mean,best_std,expert_mean,random_mean".split(",")
    assert [(r["method"], r["seed"], r["final_mean"]) for r in rows] == [
        ("gail", "0", "900.0"),
        ("gail", "1", "400.0"),
        ("sail-b", "0", "2900.0"),
    ]
    assert rows[0]["variant"] == "default" and rows[0]["algo"] == "trpo" and rows[0]["expert_mean"] == "3000.0"


def test_report_says_when_runs_saw_the_crash_flag(results, tmp_path):
    result = {
        **results[0],
        "spec": RunSpec.for_task("LunarLander", "gail", 0, total_steps=3000, crash_flag=True).to_dict(),
        "env_id": "LunarLander-v2",
    }
    folder = tmp_path / "bench" / "LunarLander" / "gail" / "seed_0"
    folder.mkdir(parents=True)
    (folder / "result.json").write_text(json.dumps(result))
    text = write_report(tmp_path / "bench", tmp_path / "out").read_text()
    assert (
        "(200 pairs); crash flag in the observation (the paper's numbers are without it); discriminator: "
        "3 gradient steps every 3 iterations; policy cloned first (1000 steps); environment return"
    ) in text


def test_report_says_when_the_reward_saw_unclipped_actions(results, tmp_path):
    result = {**results[0], "spec": RunSpec.for_task("Ant-v4", "sail-b", 0, total_steps=3000, raw_actions=True).to_dict()}
    folder = tmp_path / "bench" / "Ant-v4" / "sail-b" / "seed_0"
    folder.mkdir(parents=True)
    (folder / "result.json").write_text(json.dumps(result))
    assert (
        "pairs); the reward sees the sampled actions, unclipped (raw_actions); discriminator"
        in write_report(tmp_path / "bench", tmp_path / "out").read_text()
    )


def test_report_says_which_discriminator_schedule_and_start_the_runs_had(results, tmp_path):
    paper = RunSpec.for_task("Hopper-v4", "gail", 0, total_steps=3000, disc_rollouts=1, bc_init=0)
    folder = tmp_path / "bench" / "Hopper-v4" / "gail" / "seed_0"
    folder.mkdir(parents=True)
    (folder / "result.json").write_text(json.dumps({**results[0], "spec": paper.to_dict()}))
    text = write_report(tmp_path / "bench", tmp_path / "out").read_text()
    assert "discriminator: one gradient step (the paper's) every 3 iterations; no cloned start" in text


@pytest.mark.parametrize(
    "disc_every, says",
    [(1, "one gradient step per environment step (DAC's schedule)"), (10, "one gradient step every 10 environment steps")],
)
def test_report_says_the_off_policy_discriminator_schedule_of_the_runs(results, tmp_path, disc_every, says):
    spec = RunSpec.for_task("Hopper-v4", "sail-b", 0, total_steps=3000, algo="sac", disc_every=disc_every)
    folder = tmp_path / "bench" / "Hopper-v4" / "sail-b" / "seed_0"
    folder.mkdir(parents=True)
    (folder / "result.json").write_text(json.dumps({**results[0], "spec": spec.to_dict()}))
    assert f"discriminator: {says}, no cloned start" in write_report(tmp_path / "bench", tmp_path / "out").read_text()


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
    folder = tmp_path / "bench" / "LunarLander-no-terminal" / "red" / "seed_0"
    (folder / "best").mkdir(parents=True)
    model.save(folder / "best" / "reward.pt")
    (folder / "result.json").write_text(json.dumps(result))
    text = write_report(tmp_path / "bench", tmp_path / "out").read_text()
    assert "## LunarLander-no-terminal" in text and "| LunarLander-no-terminal | RED |" in text
    assert "-39.3 ± 24.4" in text  # the paper's no-terminal RED
    assert (tmp_path / "out" / "goal_rewards.png").stat().st_size > 10_000


def test_variant_table_in_the_papers_layout():
    results = []
    for variant, method, absorbing, best in [
        ("default", "bc", False, 150.0),
        ("default", "sail-b", False, 240.0),
        ("no-terminal", "sail-b", False, 200.0),
        ("goal-terminal", "gail", True, 100.0),
    ]:
        result = fake_result(method, 0, [best - 10.0, best + 10.0], [0.0, 0.0], [0.0, best])
        result["spec"] = RunSpec.for_task("LunarLander", method, 0, variant=variant, absorbing=absorbing).to_dict()
        results.append(result)
    summaries = summarize(results)
    assert variant_table({"LunarLander": summaries["LunarLander"]}) is None  # one variant: no such table
    table = variant_table(summaries)
    rows = {
        line.split(" | ")[0].strip("| "): line.split(" | ")[1:] for line in table.splitlines()[2:] if line.startswith("| ")
    }
    assert table.splitlines()[0] == "| method | default | goal-terminal | no-terminal |"
    assert list(rows) == ["BC", "SAIL-b", "GAIL + AS"]
    assert rows["SAIL-b"][0] == "240.0 ± 10.0 · paper 263.0 ± 18.1" and rows["SAIL-b"][1].startswith("-")
    assert rows["SAIL-b"][2].startswith("200.0 ± 10.0 · paper 256.8 ± 21.0")
    assert rows["BC"][2].startswith("150.0 ± 10.0 † · paper 100.4")  # BC's default policy, marked
    assert rows["BC"][1] == "-"  # the paper has no BC on goal-terminal
    assert rows["GAIL + AS"][1].startswith("100.0 ± 10.0 · paper 110.2 ± 119.2")
    assert "paper" not in variant_table(summaries, "seeds_best")


def test_training_episodes_over_the_last_quarter(results, cartpole_demos, tmp_path):
    demos = tmp_path / "demos.npz"
    cartpole_demos.save(demos)  # 500-step episodes
    for result, lengths in zip(results, ([100, 200, 300, 400], [100, 200, 500, 600], None), strict=False):
        result["spec"]["demos"] = str(demos)
        if lengths is not None:
            result["train_episodes"] = [[1000 * (i + 1), length, 2.0 * length] for i, length in enumerate(lengths)]
    # the last quarter of 4000 steps: rows at 3000 and 4000 steps; seeds 350 and 550
    assert training_episodes(results) == {
        "Hopper-v4": {"gail": (pytest.approx(450.0), pytest.approx(100.0), pytest.approx(900.0))}
    }
    for r in results:
        folder = tmp_path / "bench" / r["spec"]["task"] / r["spec"]["method"] / f"seed_{r['spec']['seed']}"
        folder.mkdir(parents=True)
        (folder / "result.json").write_text(json.dumps(r))
    text = write_report(tmp_path / "bench", tmp_path / "out").read_text()
    assert (
        "| Hopper-v4 | GAIL | 450 ± 100 | 900.0 | 500 |" in text and "SAIL-b | " not in text.split("## Training episodes")[1]
    )
    assert (tmp_path / "out" / "episode_lengths.png").stat().st_size > 10_000


def _write_runs(results, root):
    for r in results:
        spec = r["spec"]
        folder = root / spec["task"] / spec["method"] / f"seed_{spec['seed']}"
        folder.mkdir(parents=True)
        (folder / "result.json").write_text(json.dumps(r))


def test_report_gives_iqm_and_intervals_from_its_results_csv(results, tmp_path):
    import csv

    pytest.importorskip("rliable")
    from sb3_sail.experiments.aggregate import interval_estimates, score_sets

    walker = [fake_result(m, s, [f], [f], [f]) for m, s, f in (("gail", 0, 600.0), ("gail", 1, 2400.0), ("sail-b", 0, 2700.0))]
    for r in walker:
        r["spec"]["task"] = "Walker2d-v4"
    _write_runs(results + walker, tmp_path / "bench")
    text = write_report(tmp_path / "bench", tmp_path / "out", reps=500).read_text()
    with open(tmp_path / "out" / "results.csv") as f:
        rows = list(csv.DictReader(f))
    across = interval_estimates(score_sets(rows)["all tasks"], reps=500)
    # gail's four runs score 0.3, 0.133 (Hopper) and 0.2, 0.8 (Walker2d): their IQM drops the lowest and the highest
    assert across["gail"]["IQM"].point == pytest.approx((0.2 + 0.3) / 2)
    assert across["gail"]["Mean"].point == pytest.approx((0.3 + 0.4 / 3 + 0.2 + 0.8) / 4)
    assert f"| GAIL | 2 | 4 | {across['gail']['Median']} | {across['gail']['IQM']} | {across['gail']['Mean']} |" in text
    hopper = interval_estimates(score_sets(rows, per_task=True)["Hopper-v4"], reps=500, names=("IQM",))
    assert f"| GAIL | 650.0 ± 250.0 | 0.22 | {hopper['gail']['IQM']} | 1650.0 ± 550.0 |" in text
    assert (tmp_path / "out" / "aggregate.png").stat().st_size > 10_000
    assert write_report(tmp_path / "bench", tmp_path / "again", reps=500).read_text() == text.replace("/out", "/again")


def test_report_without_rliable_says_which_extra_to_install(results, tmp_path, monkeypatch):
    monkeypatch.setitem(__import__("sys").modules, "rliable", None)
    _write_runs(results, tmp_path / "bench")
    text = write_report(tmp_path / "bench", tmp_path / "out").read_text()
    assert 'pip install "sb3-sail[stats]"' in text and "IQM" not in text.split("## Hopper-v4")[1].splitlines()[4]
