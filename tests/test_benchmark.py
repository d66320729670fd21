import json
import time

import pytest
from test_runner import tiny_spec

from sb3_sail import load_demos
from sb3_sail.experiments.benchmark import grid, grid_status, run_benchmark


def test_restart_keeps_finished_runs_and_redoes_the_failed_one(cartpole_demos, tmp_path):
    demos = tmp_path / "cartpole.npz"
    cartpole_demos.save(demos)
    missing = tmp_path / "later.npz"
    specs = [tiny_spec(demos, "red", total_steps=1024), tiny_spec(missing, "gail", total_steps=1024)]
    root = tmp_path / "bench"

    first = run_benchmark(specs, root, workers=1, progress=False)
    assert [o.status for o in first] == ["done", "failed"]
    assert "FileNotFoundError" in first[1].message or "No such file" in first[1].message
    assert (root / specs[1].name / "error.txt").exists()
    assert grid_status(root)[1][1].startswith("failed: FileNotFoundError")
    done_result = root / specs[0].name / "result.json"
    stamp = done_result.stat().st_mtime_ns

    cartpole_demos.save(missing)  # the cause of the failure is fixed; the benchmark is started again
    second = run_benchmark(specs, root, workers=1, progress=False)
    assert [o.status for o in second] == ["finished before", "done"]
    assert done_result.stat().st_mtime_ns == stamp  # not recomputed
    assert not (root / specs[1].name / "error.txt").exists()
    assert len(json.loads((root / "grid.json").read_text())) == 2
    assert [(name, status.startswith("finished: final policy")) for name, status in grid_status(root)] == [
        (specs[0].name, True),
        (specs[1].name, True),
    ]

    # the same runs with another setting: refused, not passed off as finished
    with pytest.raises(ValueError, match="holds runs with other settings: CartPole-v1/red/seed_0 \\(rollouts\\)"):
        run_benchmark([tiny_spec(demos, "red", total_steps=1024, rollouts=2)], root, workers=1, progress=False)


def test_worker_processes(cartpole_demos, tmp_path):
    demos = tmp_path / "cartpole.npz"
    cartpole_demos.save(demos)
    specs = [tiny_spec(demos, m, total_steps=1024, final_episodes=1) for m in ("red", "gail-b")]
    outcomes = run_benchmark(specs, tmp_path / "bench", workers=2, progress=False)
    assert [o.status for o in outcomes] == ["done", "done"]
    assert "1024 steps: eval return" in (tmp_path / "bench" / specs[0].name / "log.txt").read_text()


def test_grid_is_seed_major_with_task_defaults():
    specs = grid(["Hopper-v4", "Ant-v4"], ["gail", "sail-b"], [0, 1], total_steps=10)
    assert [s.name for s in specs[:4]] == [
        "Hopper-v4/gail/seed_0",
        "Hopper-v4/sail-b/seed_0",
        "Ant-v4/gail/seed_0",
        "Ant-v4/sail-b/seed_0",
    ]
    assert {s.reward.disc_lr for s in specs if s.task.id == "Ant-v4"} == {1e-4} and {s.run.total_steps for s in specs} == {10}
    with pytest.raises(ValueError, match="share a task, method and seed"):
        run_benchmark(specs + specs[:1], "unused")


def test_grid_over_variants_and_absorbing_leaves_out_what_does_not_apply():
    specs = grid(
        ["LunarLander", "Hopper-v4"],
        ["bc", "gail"],
        [0],
        variants=["default", "no-terminal", "goal-terminal"],
        absorbing=[False, True],
    )
    names = [s.name for s in specs]
    assert names == [
        "LunarLander/bc/seed_0",
        "LunarLander/gail/seed_0",
        "LunarLander/gail+as/seed_0",
        "LunarLander-no-terminal/gail/seed_0",
        "LunarLander-goal-terminal/gail/seed_0",
        "LunarLander-goal-terminal/gail+as/seed_0",
        "Hopper-v4/bc/seed_0",
        "Hopper-v4/gail/seed_0",
        "Hopper-v4/gail+as/seed_0",
    ]


def test_config_grids_make_a_union_that_the_command_line_overrides():
    from sb3_sail.experiments.benchmark import grid_from_config

    config = {
        "tasks": ["LunarLander"],
        "seeds": [0, 1],
        "total_steps": 100,
        "grids": [{"methods": ["red", "gail"]}, {"methods": ["gail"], "absorbing": [True], "total_steps": 200}],
    }
    specs = grid_from_config(config)
    assert [s.name for s in specs[:3]] == ["LunarLander/red/seed_0", "LunarLander/gail/seed_0", "LunarLander/gail+as/seed_0"]
    assert len(specs) == 6 and {s.name: s.run.total_steps for s in specs}["LunarLander/gail+as/seed_1"] == 200
    overridden = grid_from_config(config, {"seeds": [3], "total_steps": 50})
    assert [s.name for s in overridden] == ["LunarLander/red/seed_3", "LunarLander/gail/seed_3", "LunarLander/gail+as/seed_3"]
    assert {s.run.total_steps for s in overridden} == {50}
    with pytest.raises(ValueError, match="different settings"):
        grid_from_config({"tasks": ["LunarLander"], "grids": [{"methods": ["red"]}, {"methods": ["red"], "gamma": 0.9}]})
    with pytest.raises(ValueError, match="list of mappings"):
        grid_from_config({"tasks": ["LunarLander"], "grids": {"methods": ["red"]}})
    # without methods, the paper's: the methods it does not compare (gail-s, sail-s) are asked for by name
    unnamed = grid_from_config({"tasks": ["LunarLander"], "seeds": [0]})
    assert [s.method for s in unnamed] == ["bc", "red", "gail", "gail-b", "sail", "sail-b"]


def test_the_papers_benchmark_configs_expand_to_valid_grids():
    from pathlib import Path

    from sb3_sail.experiments.benchmark import grid_from_config
    from sb3_sail.experiments.spec import load_yaml

    root = Path(__file__).parent.parent
    configs = sorted((root / "benchmarks" / "paper").glob("*.yaml"))
    assert {p.stem for p in configs} >= {"hopper", "lunar_lander", "lunar_lander_variants"}
    for path in configs:
        specs = grid_from_config(load_yaml(path))
        assert len({s.name for s in specs}) == len(specs) > 0
        for s in specs:
            load_demos(s.demos.path)  # the shipped files are found from any directory
    assert len(grid_from_config(load_yaml(root / "benchmarks" / "paper" / "hopper.yaml"))) == 18
    # the list: 4 adversarial methods x 3 variants, + AS on 2 variants, BC and RED on default and no-terminal
    variants = grid_from_config(load_yaml(root / "benchmarks" / "paper" / "lunar_lander_variants.yaml"))
    assert len(variants) == 3 * (12 + 8 + 3)
    assert {s.task_label for s in variants if s.method == "red"} == {"LunarLander", "LunarLander-no-terminal"}
    default = {s.name for s in grid_from_config(load_yaml(root / "benchmarks" / "paper" / "lunar_lander.yaml"))}
    assert default <= {s.name for s in variants}  # so the two share a folder
    with pytest.raises(ValueError, match="needs tasks"):
        grid_from_config({"methods": ["gail"]})


def test_grid_file_keeps_variants_apart(cartpole_demos, tmp_path):
    from sb3_sail.experiments.benchmark import _read_grid

    specs = grid(["LunarLander"], ["gail"], [0], variants=["default", "no-terminal"], demos="x.npz")
    (tmp_path / "grid.json").write_text(json.dumps([s.to_dict() for s in specs]))
    run_benchmark([], tmp_path, progress=False)  # an empty grid only merges grid.json
    assert len(_read_grid(tmp_path / "grid.json")) == 2


def test_one_value_for_a_grid_key_is_a_grid_of_one():
    from sb3_sail.experiments.benchmark import grid_from_config

    specs = grid_from_config({"tasks": "CartPole-v1", "methods": "gail", "seeds": 0, "demos": "d.npz"})
    assert [s.name for s in specs] == ["CartPole-v1/gail/seed_0"]
    specs = grid_from_config(
        {"tasks": ["LunarLander"], "methods": ["gail"], "seeds": [1], "absorbing": True, "variant": "goal-terminal"}
    )
    assert [s.name for s in specs] == ["LunarLander-goal-terminal/gail+as/seed_1"]
    with pytest.raises(ValueError, match="seeds: expected a int"):
        grid_from_config({"tasks": ["CartPole-v1"], "seeds": ["a"], "demos": "d.npz"})


def test_status_shows_runs_under_way_on_any_node(tmp_path):
    from sb3_sail.experiments.checkpoint import atomic_json
    from sb3_sail.experiments.progress import PROGRESS

    specs = grid(["CartPole-v1"], ["gail", "red"], [0], demos="d.npz", total_steps=5000)
    run_benchmark([], tmp_path, progress=False)
    (tmp_path / "grid.json").write_text(json.dumps([s.to_dict() for s in specs]))
    folder = tmp_path / specs[0].name
    folder.mkdir(parents=True)
    progress = {"num_timesteps": 1200, "total_steps": 5000, "host": "node-7", "pid": 1, "updated": time.time()}
    atomic_json(folder / PROGRESS, progress)
    assert grid_status(tmp_path) == [
        (specs[0].name, "running on node-7: at 1,200 of 5,000 steps"),
        (specs[1].name, "not started"),
    ]
    atomic_json(folder / PROGRESS, {**progress, "updated": time.time() - 3600})  # its process died an hour ago
    assert grid_status(tmp_path)[0] == (specs[0].name, "not started")


def test_status_shows_the_process_that_holds_a_run(tmp_path):
    import os
    import socket

    from sb3_sail.experiments.lock import run_folder_lock

    specs = grid(["CartPole-v1"], ["gail"], [0], demos="d.npz", total_steps=5000)
    (tmp_path / "grid.json").write_text(json.dumps([s.to_dict() for s in specs]))
    with run_folder_lock(tmp_path / specs[0].name):
        assert grid_status(tmp_path) == [(specs[0].name, f"running on {socket.gethostname()} (pid {os.getpid()})")]
    assert grid_status(tmp_path) == [(specs[0].name, "not started")]


def test_status_names_what_a_runs_collapse_monitor_reported(tmp_path):
    from sb3_sail.experiments.checkpoint import atomic_json
    from sb3_sail.experiments.runner import RESULT

    specs = grid(["CartPole-v1"], ["gail", "red"], [0], demos="d.npz", total_steps=5000)
    (tmp_path / "grid.json").write_text(json.dumps([s.to_dict() for s in specs]))
    reports = [
        {"kind": "support", "at": 210_944, "message": "..."},
        {"kind": "return", "at": 240_640, "message": "..."},
    ]
    for spec, collapse in zip(specs, (reports, []), strict=True):
        (tmp_path / spec.name).mkdir(parents=True)
        atomic_json(tmp_path / spec.name / RESULT, {"spec": spec.to_dict(), "collapse": collapse})
    assert grid_status(tmp_path) == [
        (
            specs[0].name,
            "finished; collapsed: the agent stayed off the expert's support (at 210,944 steps), "
            "the return fell after a peak (at 240,640 steps)",
        ),
        (specs[1].name, "finished"),
    ]


def test_a_finished_run_says_how_close_to_the_expert_its_policies_came():
    from sb3_sail.experiments.benchmark import score_note

    def result(final: float, best: float, expert: float | None = 3000.0) -> dict:
        return {"expert": {"mean": expert}, "random": {"mean": 100.0}, "final": {"mean": final}, "best": {"mean": best}}

    assert score_note(result(2900.0, 3000.0)) == ": final policy 0.97 of the expert, best checkpoint 1.00"
    fell = score_note(result(825.0, 2855.0))
    assert fell.startswith(": final policy 0.25 of the expert, best checkpoint 0.95 (the final policy has not learned")
    assert "sb3-sail evaluate RUN --which best" in fell
    assert "--which best" not in score_note(result(400.0, 500.0))  # neither has learned
    assert score_note(result(1.0, 1.0, expert=None)) == "" and score_note({}) == ""
