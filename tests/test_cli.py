import json
import subprocess
import sys
from pathlib import Path

from sb3_sail.experiments.cli import main
from sb3_sail.experiments.spec import run_settings


def train_args(demos, out, method="gail", *extra):
    """:return: ``sb3-sail train`` on CartPole with ``demos`` into ``out``, then ``extra`` options"""
    return ["train", "--task", "CartPole-v1", "--method", method, "--demos", str(demos), "--out", str(out), *extra]


TINY = [
    "--steps",
    "1024",
    "--set",
    "n_envs=2",
    "n_trajectories=2",
    "subsample=5",
    "eval_every=1024",
    "eval_episodes=1",
    "final_episodes=2",
]


def test_train_evaluate_report(cartpole_demos, tmp_path, capsys):
    demos = tmp_path / "demos.npz"
    cartpole_demos.save(demos)
    run = tmp_path / "bench" / "CartPole-v1" / "gail-b" / "seed_0"
    assert main(train_args(str(demos), str(run), "gail-b", "--no-progress", *TINY)) == 0
    out = capsys.readouterr().out
    assert "CartPole-v1/gail-b/seed_0: best policy" in out
    # what the run learns from, said before it trains: 2 of the 6 trajectories, every 5th pair
    assert "CartPole-v1/gail-b/seed_0: 200 expert pairs of 3,000 (2 of 6 trajectories, subsampled every 5)" in out
    assert run_settings(json.loads((run / "spec.json").read_text()))["n_envs"] == 2

    assert main(["evaluate", str(run), "--episodes", "3", "--which", "final"]) == 0
    saved = json.loads((run / "evaluation_final_3ep_seed0.json").read_text())
    assert len(saved["returns"]) == 3 and f"{sum(saved['returns']) / 3:.1f} ±" in capsys.readouterr().out
    # an evaluation of other settings sits beside the first, which is kept
    assert main(["evaluate", str(run), "--episodes", "1", "--which", "final"]) == 0
    assert len(json.loads((run / "evaluation_final_3ep_seed0.json").read_text())["returns"]) == 3
    assert len(json.loads((run / "evaluation_final_1ep_seed0.json").read_text())["returns"]) == 1
    # never over the run's own files, nor over another file without --force
    result = (run / "result.json").read_bytes()
    for own in ("result.json", "spec.json", "checkpoint/state.json", "best/model.zip"):
        assert main(["evaluate", str(run), "--episodes", "1", "--out", str(run / own), "--force"]) == 2
        assert "one of the run's own files" in capsys.readouterr().err
    assert (run / "result.json").read_bytes() == result
    other = tmp_path / "mine.json"
    other.write_text("keep")
    assert main(["evaluate", str(run), "--episodes", "1", "--out", str(other)]) == 2
    assert "exists: give another file, or --force" in capsys.readouterr().err and other.read_text() == "keep"
    assert main(["evaluate", str(run), "--episodes", "1", "--out", str(other), "--force"]) == 0
    assert len(json.loads(other.read_text())["returns"]) == 1
    assert main(train_args(str(demos), str(run), "gail-b", "--no-progress", *TINY)) == 0  # the run still reads

    assert main(["report", str(tmp_path / "bench"), "--out", str(tmp_path / "report")]) == 0
    assert "| GAIL-b |" in (tmp_path / "report" / "README.md").read_text()


def test_yaml_config_and_benchmark(cartpole_demos, tmp_path, capsys):
    demos = tmp_path / "demos.npz"
    cartpole_demos.save(demos)
    config = tmp_path / "grid.yaml"
    config.write_text(
        "tasks: [CartPole-v1]\nmethods: [red]\nseeds: [0, 1]\ndemos: "
        f"{demos}\ntotal_steps: 1024\nn_envs: 2\nn_trajectories: 2\nfinal_episodes: 1\n"
        # one evaluation of one episode: the default's 20 of 5 (of up to 500 CartPole steps) are most of the cost
        "eval_every: 1024\neval_episodes: 1\n"
    )
    assert main(["benchmark", "--config", str(config), "--out", str(tmp_path / "b"), "--workers", "1", "--no-progress"]) == 0
    assert "2 of 2 runs finished" in capsys.readouterr().out
    result = json.loads((tmp_path / "b" / "CartPole-v1" / "red" / "seed_1" / "result.json").read_text())
    assert run_settings(result["spec"])["total_steps"] == 1024
    assert main(["status", str(tmp_path / "b")]) == 0
    assert "CartPole-v1/red/seed_0  finished" in capsys.readouterr().out
    # the command line wins over the file: one more seed, with its own budget
    assert (
        main(
            [
                "benchmark",
                "--config",
                str(config),
                "--out",
                str(tmp_path / "b"),
                "--seeds",
                "2",
                "--steps",
                "512",
                "--workers",
                "1",
                "--no-progress",
            ]
        )
        == 0
    )
    result = json.loads((tmp_path / "b" / "CartPole-v1" / "red" / "seed_2" / "result.json").read_text())
    assert run_settings(result["spec"])["total_steps"] == 512
    assert main(["status", str(tmp_path)]) == 2  # not a benchmark folder


def test_bad_input_is_an_error_message_not_a_traceback(tmp_path, capsys):
    assert main(train_args(str(tmp_path / "none.npz"), str(tmp_path / "r"), "gail")) == 2
    assert "sb3-sail train: error:" in capsys.readouterr().err
    assert main(["train", "--task", "CartPole-v1", "--demos", "x.npz", "--set", "gama=0.9"]) == 2
    assert "Unknown setting(s) gama" in capsys.readouterr().err


def test_module_entry_point():
    out = subprocess.run([sys.executable, "-m", "sb3_sail", "--help"], capture_output=True, text=True, check=True).stdout
    for command in ("train", "evaluate", "benchmark", "report"):
        assert command in out


def test_repeated_set_options_all_apply():
    from sb3_sail.experiments.cli import _command_line_settings, build_parser

    args = build_parser().parse_args(
        ["train", "--task", "CartPole-v1", "--set", "total_steps=2048", "--set", "n_envs=2", "gamma=0.9"]
    )
    settings = _command_line_settings(args)
    assert settings["total_steps"] == 2048 and settings["n_envs"] == 2 and settings["gamma"] == 0.9


def test_user_errors_are_one_line_naming_the_file(cartpole_demos, tmp_path, capsys):
    import numpy as np

    good = tmp_path / "good.npz"
    cartpole_demos.save(good)
    data = good.read_bytes()
    flipped = bytearray(data)
    flipped[len(data) // 2] ^= 0xFF
    cases = {
        "empty.npz": b"",
        "truncated.npz": data[: len(data) // 2],
        "flipped.npz": bytes(flipped),
        "random.npz": np.random.default_rng(0).bytes(4096),
    }
    for name, content in cases.items():
        (tmp_path / name).write_bytes(content)
    np.save(tmp_path / "one.npy", np.zeros(3))
    (tmp_path / "a_dir").mkdir()
    for name in [*cases, "one.npy", "a_dir"]:
        code = main(train_args(str(tmp_path / name), str(tmp_path / "r" / name), "gail", *TINY))
        err = capsys.readouterr().err
        assert code == 2, name
        assert err.count("\n") == 1 and name in err and "Traceback" not in err, err
    (tmp_path / "bad.yaml").write_text("tasks: [CartPole-v1\n")
    assert main(["benchmark", "--config", str(tmp_path / "bad.yaml"), "--out", str(tmp_path / "b")]) == 2
    assert "bad.yaml: not valid YAML" in capsys.readouterr().err
    run = tmp_path / "run"
    run.mkdir()
    (run / "spec.json").write_text("{not json")
    assert main(["evaluate", str(run)]) == 2
    assert "spec.json: not valid JSON" in capsys.readouterr().err
    assert main(["evaluate", str(tmp_path / "a_dir")]) == 2
    assert "is not a run folder" in capsys.readouterr().err


def test_evaluate_needs_at_least_one_episode(tmp_path, capsys):
    import pytest

    with pytest.raises(SystemExit) as exit_info:
        main(["evaluate", str(tmp_path), "--episodes", "0"])
    assert exit_info.value.code == 2 and "must be at least 1" in capsys.readouterr().err


def test_a_failed_attempt_does_not_block_its_folder(cartpole_demos, tmp_path, capsys):
    wrong = tmp_path / "wrong.npz"
    wrong.write_bytes(b"")
    good = tmp_path / "good.npz"
    cartpole_demos.save(good)
    run = tmp_path / "run"
    assert main(train_args(str(wrong), str(run), "gail", "--no-progress", *TINY)) == 2
    assert main(train_args(str(good), str(run), "gail", "--no-progress", *TINY)) == 0
    assert "best policy" in capsys.readouterr().out


def test_train_finds_the_shipped_demonstrations_from_any_directory(tmp_path):
    import os

    env = {**os.environ, "OMP_NUM_THREADS": "1"}
    command = ["train", "--task", "LunarLander", "--method", "gail", "--no-progress", "--out", "run", *TINY]
    out = subprocess.run(
        [sys.executable, "-m", "sb3_sail", *command], cwd=tmp_path, capture_output=True, text=True, env=env, timeout=300
    )
    assert out.returncode == 0, out.stderr
    assert run_settings(json.loads((tmp_path / "run" / "spec.json").read_text()))["demos"] == "shipped:LunarLander"
    assert "LunarLander" in out.stdout and "best policy" in out.stdout


def test_the_ray_backend_without_ray_says_which_extra_to_install(tmp_path, capsys, monkeypatch):
    monkeypatch.setitem(sys.modules, "ray", None)  # import ray fails, as without the extra
    bench = ["benchmark", "--tasks", "CartPole-v1", "--methods", "gail", "--seeds", "0", "--set", "demos=d.npz"]
    assert main([*bench, "--out", str(tmp_path / "b"), "--backend", "ray"]) == 2
    assert 'pip install "sb3-sail[ray]"' in capsys.readouterr().err
    assert not (tmp_path / "b").exists()  # said before anything is written
    assert main([*bench, "--out", str(tmp_path / "b"), "--address", "auto"]) == 2
    assert "for backend='ray' only" in capsys.readouterr().err


def _one_line_error(capsys, command: str) -> str:
    err = capsys.readouterr().err
    assert err.startswith(f"sb3-sail {command}: error:") and err.count("\n") == 1 and "Traceback" not in err, err
    return err


def test_an_environment_gymnasium_cannot_make_is_one_line_and_writes_nothing(cartpole_demos, tmp_path, capsys):
    demos = tmp_path / "demos.npz"
    cartpole_demos.save(demos)
    for task, said in (("NoSuchEnv-v0", "No environment named 'NoSuchEnv'"), ("CartPole-v99", "not registered")):
        out = tmp_path / task
        command = ["train", "--task", task, "--method", "gail", "--demos", str(demos), "--out", str(out), *TINY]
        assert main(command) == 2
        assert said in _one_line_error(capsys, "train")
        assert not out.exists()


def test_bad_seeds_and_keyword_arguments_are_refused_before_anything_is_written(cartpole_demos, tmp_path, capsys):
    demos = tmp_path / "demos.npz"
    cartpole_demos.save(demos)
    out = tmp_path / "run"
    assert main([*train_args(demos, out), "--seed", "-1", *TINY]) == 2
    assert "seed must be >= 0" in _one_line_error(capsys, "train")
    assert main([*train_args(demos, out), *TINY, "--set", "demo_seed=-3"]) == 2
    assert "demo_seed must be >= 0" in _one_line_error(capsys, "train")
    # YAML reads {learning_starts:200} (no space) as one key, "learning_starts:200"
    assert main([*train_args(demos, out), *TINY, "--set", "algo_kwargs={n_steps:64}"]) == 2
    err = _one_line_error(capsys, "train")
    assert "algo_kwargs: TRPO takes no argument 'n_steps:64'" in err and "write key: value" in err
    assert main([*train_args(demos, out), *TINY, "--set", "reward_kwargs={disc_kwargs: {lr: 0.1}}"]) == 2
    assert "disc_kwargs: Discriminator takes no argument 'lr'" in _one_line_error(capsys, "train")
    assert not out.exists()


def test_out_an_existing_file_is_one_line(cartpole_demos, tmp_path, capsys):
    demos = tmp_path / "demos.npz"
    cartpole_demos.save(demos)
    (tmp_path / "taken").write_text("mine")
    assert main([*train_args(demos, tmp_path / "taken"), *TINY]) == 2
    assert "is a file, not a run folder" in _one_line_error(capsys, "train")
    assert (tmp_path / "taken").read_text() == "mine"


def test_a_second_process_on_the_same_run_folder_is_refused(cartpole_demos, tmp_path, capsys):
    import os
    import socket

    from sb3_sail.experiments.lock import run_folder_lock

    demos = tmp_path / "demos.npz"
    cartpole_demos.save(demos)
    run = tmp_path / "run"
    with run_folder_lock(run):  # as a first `sb3-sail train` would hold it
        assert main([*train_args(demos, run), *TINY]) == 2
        assert f"process {os.getpid()} on {socket.gethostname()} is training this run" in _one_line_error(capsys, "train")
    assert main([*train_args(demos, run, "gail", "--no-progress"), *TINY]) == 0  # freed
    assert not (run / "lock").exists()


def test_a_full_disk_keeps_the_last_checkpoint_and_says_why(cartpole_demos, tmp_path, capsys, monkeypatch):
    import errno

    from stable_baselines3.common.base_class import BaseAlgorithm

    from sb3_sail.experiments.checkpoint import read_state

    demos = tmp_path / "demos.npz"
    cartpole_demos.save(demos)
    run = tmp_path / "run"
    save, calls = BaseAlgorithm.save, []

    def fill_the_disk(self, path, *args, **kwargs):
        if "checkpoint" in str(path):
            calls.append(path)
        if len(calls) > 1:  # the first checkpoint is written, then the disk is full
            Path(path).write_bytes(b"half a model")
            raise OSError(errno.ENOSPC, "No space left on device")
        return save(self, path, *args, **kwargs)

    monkeypatch.setattr(BaseAlgorithm, "save", fill_the_disk)
    tiny = [*TINY[:1], "2048", *TINY[2:]]
    command = [*train_args(demos, run, "gail", "--no-progress", "--checkpoint-every", "0"), *tiny]
    assert main(command) == 2
    err = _one_line_error(capsys, "train")
    assert "could not write the checkpoint" in err and "No space left on device" in err
    assert "the last complete checkpoint, at 1,024 steps, is kept" in err
    assert read_state(run / "checkpoint")["num_timesteps"] == 1024
    assert not (run / "checkpoint.new").exists()
    monkeypatch.setattr(BaseAlgorithm, "save", save)
    assert main(command) == 0  # room again: the run resumes from its last checkpoint
    assert "resuming" in capsys.readouterr().out


def test_a_ray_address_where_nothing_listens_is_one_line_and_writes_nothing(tmp_path, capsys):
    import socket

    with socket.socket() as probe:  # a port nothing listens on once closed
        probe.bind(("127.0.0.1", 0))
        port = probe.getsockname()[1]
    bench = ["benchmark", "--tasks", "CartPole-v1", "--methods", "gail", "--seeds", "0", "--set", "demos=d.npz"]
    assert main([*bench, "--out", str(tmp_path / "b"), "--backend", "ray", "--address", f"127.0.0.1:{port}"]) == 2
    assert f"No Ray cluster answered at 127.0.0.1:{port}" in _one_line_error(capsys, "benchmark")
    assert not (tmp_path / "b").exists()


def test_report_csv_only_with_add_keeps_the_studys_other_runs_and_its_intro(tmp_path, capsys):
    """``--csv-only --add`` once wrote the new runs alone over the study, its intro lost."""
    from report_fixtures import fake_result, three_runs, write_runs

    from sb3_sail.experiments.study import read_study, write_study

    study_dir = tmp_path / "study"
    assert main(["report", str(write_runs(three_runs(), tmp_path / "first")), "--out", str(study_dir), "--csv-only"]) == 0
    kept = read_study(study_dir)
    kept.intro = "How these runs were made."
    write_study(kept, study_dir)
    again = write_runs([fake_result("sail-b", 1, [3000.0], [3000.0], [3000.0])], tmp_path / "second")
    assert main(["report", str(again), "--out", str(study_dir), "--csv-only", "--add"]) == 0
    study = read_study(study_dir)
    assert [(r["method"], r["seed"]) for r in study.rows] == [("gail", 0), ("gail", 1), ("sail-b", 0), ("sail-b", 1)]
    assert study.intro == "How these runs were made." and "4 runs in" in capsys.readouterr().out


def test_readers_beside_a_live_trainer_leave_every_byte_of_its_folder_unchanged(cartpole_demos, tmp_path, capsys):
    """evaluate, status and report on a benchmark whose run trains in another process, caught mid-checkpoint."""
    import os
    import signal
    import time

    demos = tmp_path / "demos.npz"
    cartpole_demos.save(demos)
    root = tmp_path / "bench"
    settings = [f"demos={demos}", "n_envs=2", "n_trajectories=2", "eval_every=1024", "eval_episodes=1", "final_episodes=1"]
    command = [sys.executable, "-m", "sb3_sail", "benchmark", "--tasks", "CartPole-v1", "--methods", "gail", "--seeds", "0"]
    command += ["--out", str(root), "--steps", "200000", "--checkpoint-every", "0", "--no-progress", "--set", *settings]
    trainer = subprocess.Popen(command, start_new_session=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    run = root / "CartPole-v1" / "gail" / "seed_0"

    def tree():
        return {p.relative_to(root): p.read_bytes() for p in sorted(root.rglob("*")) if p.is_file()}

    try:
        deadline, caught = time.monotonic() + 120, False
        while time.monotonic() < deadline and not caught:
            os.killpg(trainer.pid, signal.SIGSTOP)
            # stopped inside a checkpoint, with an earlier one complete
            caught = (run / "checkpoint" / "state.json").exists() and (run / "checkpoint.new").exists()
            if not caught:
                os.killpg(trainer.pid, signal.SIGCONT)
                time.sleep(0.01)
        assert caught, "the trainer was never caught writing a checkpoint"
        before = tree()
        capsys.readouterr()
        assert main(["evaluate", str(run), "--episodes", "1"]) == 0
        assert "is training (pid" in capsys.readouterr().out  # nothing written into a live run
        assert main(["evaluate", str(run), "--episodes", "1", "--which", "final", "--out", str(tmp_path / "e.json")]) == 0
        assert main(["status", str(root)]) == 0
        assert "running on" in capsys.readouterr().out
        main(["report", str(root), "--out", str(tmp_path / "report")])
        assert tree() == before
    finally:
        os.killpg(trainer.pid, signal.SIGKILL)
        trainer.wait()


def test_a_run_that_diverges_is_one_line_and_its_folder_takes_corrected_settings(cartpole_demos, tmp_path, capsys):
    demos = tmp_path / "demos.npz"
    cartpole_demos.save(demos)
    run = tmp_path / "run"
    tiny = [*TINY[:1], "2048", *TINY[2:]]  # an evaluation (best/) comes before the first checkpoint
    diverging = [*train_args(demos, run, "gail", "--no-progress"), *tiny, "algo_kwargs={target_kl: -1}"]
    assert main(diverging) == 2
    err = _one_line_error(capsys, "train")
    assert len(err) <= 450 and "tensor(" not in err and "invalid values" in err, err  # torch's NaN policy
    assert main([*train_args(demos, run, "gail", "--no-progress"), *tiny]) == 0  # the corrected settings are taken
    assert "best policy" in capsys.readouterr().out


def test_a_broken_symlink_as_the_run_folder_is_one_line(cartpole_demos, tmp_path, capsys):
    demos = tmp_path / "demos.npz"
    cartpole_demos.save(demos)
    (tmp_path / "link").symlink_to(tmp_path / "nowhere")
    assert main([*train_args(demos, tmp_path / "link", "gail", "--no-progress"), *TINY]) == 2
    err = _one_line_error(capsys, "train")
    assert "is a symbolic link to" in err and "nowhere, which does not exist" in err


def test_benchmark_takes_demos_as_train_does():
    from sb3_sail.experiments.cli import _command_line_settings, build_parser

    args = build_parser().parse_args(["benchmark", "--tasks", "CartPole-v1", "--demos", "mine.npz", "--out", "b"])
    assert _command_line_settings(args)["demos"] == "mine.npz"


def test_help_answers_without_importing_torch_or_stable_baselines3():
    code = (
        "import sys\n"
        "from sb3_sail.experiments.cli import main\n"
        "for argv in (['--help'], ['train', '--help'], ['benchmark', '--help']):\n"
        "    try:\n"
        "        main(argv)\n"
        "    except SystemExit:\n"
        "        pass\n"
        "print(sorted(m for m in ('torch', 'stable_baselines3', 'sb3_contrib', 'matplotlib', 'pandas') if m in sys.modules))\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip().splitlines()[-1] == "[]"
    assert "--method {bc,red,gail" in out  # the choices are there all the same
