"""CollapseMonitor: the reward fading, the return falling after a peak, training ending unlearned; each said once."""

import math
import warnings

import numpy as np
import pytest
from stable_baselines3 import PPO
from stable_baselines3.common.logger import configure

from sb3_sail import CollapseMonitor, CollapseWarning, Demonstrations, SAILCallback, VecSAILWrapper, WatchEvaluations


def feed(monitor, rewards, step=2048, returns=None):
    """One update per reward, ``step`` environment steps apart; returns the messages and the last step."""
    messages, t = [], 0
    for i, reward in enumerate(rewards):
        t += step
        messages += monitor.update(t, reward, [] if returns is None else [returns[i]])
    return messages


def feed_support(monitor, supports, step=2048):
    messages = []
    for i, support in enumerate(supports):
        messages += monitor.update((i + 1) * step, 0.1, [], support)
    return messages


def test_an_agent_that_stays_off_the_support_is_reported_once():
    # as a failed Hopper run on unclipped demonstrations: r_red 0.17-0.19 from 120k steps on
    stuck = [0.0] * 60 + [0.18] * 100
    monitor = CollapseMonitor()
    messages = feed_support(monitor, stuck)
    assert len(messages) == 1 and monitor.reported == {"support"}
    assert "off the expert's support and not moving towards it: their median r_red" in messages[0]
    at = monitor.reports[0]["at"]
    assert 200_000 <= at <= 2048 * 160 and "0.18" in messages[0]


def test_an_agent_that_starts_off_the_support_and_climbs_is_not_reported():
    # a run that learned (Hopper, seed 1 of the screen): r_red per 30k steps, 0.00 for 120k steps, then rising
    measured = [0.00, 0.00, 0.00, 0.01, 0.09, 0.17, 0.24, 0.28, 0.33, 0.39]
    late = list(np.interp(np.arange(150) * 2048, np.arange(10) * 30_000 + 15_000, measured))
    assert feed_support(CollapseMonitor(), late) == []
    assert feed_support(CollapseMonitor(), [0.6] * 200) == []  # on the support
    assert feed_support(CollapseMonitor(support_threshold=0), [0.0] * 200) == []  # turned off


def test_a_faded_reward_is_reported_once_with_its_numbers():
    monitor = CollapseMonitor(reward_fraction=0.1, patience=100_000, window=10)
    messages = feed(monitor, [0.5] * 20 + [0.01] * 80)
    assert len(messages) == 1 and monitor.reported == {"reward"}
    assert "has faded" in messages[0] and "0.01, 2.0% of its peak of 0.5" in messages[0]
    assert math.isclose(monitor.reward_ratio, 0.02)


def test_a_reward_that_falls_only_so_far_or_only_for_a_while_is_not_reported():
    assert feed(CollapseMonitor(), [0.5] * 20 + [0.06] * 200) == []  # 12% of its peak
    # below 10% of the peak for 40 rollouts (82k steps), then back: under the patience of 100k
    assert feed(CollapseMonitor(), [0.5] * 20 + [0.01] * 50 + [0.5] * 50) == []
    # not known (NaN) or turned off
    assert feed(CollapseMonitor(), [math.nan] * 200) == []
    assert feed(CollapseMonitor(reward_fraction=0), [0.5] * 20 + [0.0] * 200) == []


def test_a_return_that_falls_after_a_peak_is_reported_once():
    monitor = CollapseMonitor(reward_fraction=0, return_fraction=0.5, patience=100_000, episodes=5)
    returns = [100.0] * 10 + [3000.0] * 20 + [300.0] * 80
    messages = feed(monitor, [None] * len(returns), returns=returns)
    assert len(messages) == 1 and monitor.reported == {"return"}
    assert "fallen after a peak: 300 over the last 5 episodes, against a best of 3000 and 100 at the start" in messages[0]
    assert monitor.return_kept == pytest.approx(200 / 2900)


def test_a_return_that_rises_and_stays_or_never_rises_is_not_reported():
    rising = list(np.linspace(100, 3000, 50)) + [2900.0] * 100
    assert feed(CollapseMonitor(episodes=5), [None] * len(rising), returns=rising) == []
    flat = [-50.0] * 200  # no gain, so nothing to lose
    assert feed(CollapseMonitor(episodes=5), [None] * len(flat), returns=flat) == []


def test_training_that_ends_far_below_the_demonstrations_is_reported_once():
    monitor = CollapseMonitor(expert_return=1000.0, random_return=0.0)
    for steps, mean in ((100, 200.0), (200, 800.0), (300, 300.0)):
        monitor.evaluation(steps, mean)
    [message] = monitor.finish(300)
    assert "at 0.30 of the demonstrations' return" in message and "returned 300" in message
    assert "Its best evaluation had: 800 at 200 steps (0.80)" in message
    assert monitor.reported == {"unlearned"} and monitor.finish(400) == []  # no evaluation since that end
    # a run that never got there has no better policy to point to
    never = CollapseMonitor(expert_return=1000.0, random_return=0.0)
    never.evaluation(100, 10.0)
    [message] = never.finish(100)
    assert "has not learned the task" in message and "best evaluation" not in message
    assert "another method (method='sail-b' or 'gail')" in message  # the monitor was not told which one runs


@pytest.mark.parametrize(
    ("method", "advice"),
    [("sail-b", "GAIL's reward (method='gail')"), ("red", "GAIL's reward"), ("gail-b", "SAIL-b's reward")],
)
def test_the_end_of_training_advice_names_another_method_than_the_one_that_ran(method: str, advice: str):
    monitor = CollapseMonitor(expert_return=1000.0, random_return=0.0, method=method)
    monitor.evaluation(100, 10.0)
    [message] = monitor.finish(100)
    assert f"Try another seed, more steps, or {advice}" in message
    assert f"method='{method}'" not in message


@pytest.mark.parametrize(
    ("expert", "random", "last", "reported"),
    [
        (1000.0, 0.0, 600.0, False),  # learned enough
        (100.0, -100.0, 1.0, False),  # 0.505 of the way from a random policy to the expert
        (100.0, -100.0, -1.0, True),  # 0.495
    ],
)
def test_the_end_of_training_is_scored_from_a_random_policy_to_the_expert(expert, random, last, reported):
    monitor = CollapseMonitor(expert_return=expert, random_return=random)
    monitor.evaluation(100, last)
    assert bool(monitor.finish(100)) is reported


def test_without_evaluations_the_end_of_training_is_not_judged():
    # training episodes come from the noisy policy, which may score far below the evaluated one
    assert CollapseMonitor(expert_return=1000.0).finish(100) == []
    assert CollapseMonitor(expert_return=1000.0, learned_fraction=0).finish(100) == []


def test_it_tells_issue_31s_runs_that_ended_below_half_from_those_above_0_9():
    """Replayed over the 44 runs of docs/results/robustness/both-sets: their evaluation curves and final policies."""
    from collections import defaultdict
    from pathlib import Path

    from sb3_sail.experiments.study import read_study

    study = read_study(Path(__file__).parents[1] / "docs" / "results" / "robustness" / "both-sets")
    run = ("task", "variant", "method", "seed")
    curves = defaultdict(list)
    for point in study.curves:
        curves[tuple(point[k] for k in run)].append((point["step"], point["eval_mean"]))
    warned = {"below 0.5": [], "above 0.9": []}
    for row in study.rows:
        monitor = CollapseMonitor(expert_return=row["expert_mean"], random_return=row["random_mean"])
        for steps, mean in curves[tuple(row[k] for k in run)]:
            monitor.evaluation(steps, mean)
        final = monitor.score(row["final_mean"])
        band = "below 0.5" if final < 0.5 else "above 0.9" if final > 0.9 else None
        if band is not None:
            warned[band].append(bool(monitor.finish(row["total_steps"])))
    assert warned["below 0.5"] == [True] * 4
    assert len(warned["above 0.9"]) == 28 and not any(warned["above 0.9"])


def test_the_callback_says_when_training_ended_unlearned(cartpole_demos: Demonstrations, tmp_path):
    from stable_baselines3.common.callbacks import EvalCallback
    from stable_baselines3.common.env_util import make_vec_env

    assert cartpole_demos.expert_return == 500.0
    env = VecSAILWrapper(make_vec_env("CartPole-v1", n_envs=2, seed=0), cartpole_demos, "gail", seed=0)
    callback = SAILCallback()
    evaluations = EvalCallback(
        make_vec_env("CartPole-v1", n_envs=1, seed=1),
        eval_freq=256,
        n_eval_episodes=2,
        callback_after_eval=WatchEvaluations(callback),
        verbose=0,
    )
    model = PPO("MlpPolicy", env, n_steps=64, batch_size=64, n_epochs=1, seed=0)
    model.set_logger(configure(str(tmp_path), ["csv", "log"]))
    with pytest.warns(CollapseWarning, match=r"has not learned the task.*SAIL-b's reward \(method='sail-b'\)"):
        model.learn(64 * 2 * 8, callback=[callback, evaluations])  # far too short to balance the pole
    monitor = callback.collapse_monitor
    assert monitor is not None and monitor.expert_return == 500.0  # from the demonstrations' returns
    assert monitor.method == "gail"  # from the reward model
    assert [steps for steps, _ in monitor.evaluations] == [512, 1024]  # EvalCallback counts its own calls
    assert monitor.reported == {"unlearned"}
    assert "sail: Training ended with the policy at" in (tmp_path / "log.txt").read_text()


def test_watch_evaluations_needs_a_monitor_and_an_eval_callback(cartpole_demos: Demonstrations):
    from stable_baselines3.common.env_util import make_vec_env

    with pytest.raises(ValueError, match="watches nothing"):
        WatchEvaluations(SAILCallback(collapse=False))
    env = VecSAILWrapper(make_vec_env("CartPole-v1", n_envs=1, seed=0), cartpole_demos, "gail", seed=0)
    model = PPO("MlpPolicy", env, n_steps=64, batch_size=64, n_epochs=1, seed=0)
    watch = WatchEvaluations(CollapseMonitor())
    watch.init_callback(model)
    with pytest.raises(ValueError, match="callback_after_eval"):
        watch.on_step()


def test_bad_settings_are_refused():
    with pytest.raises(ValueError, match=r"in \[0, 1\)"):
        CollapseMonitor(reward_fraction=1.5)
    with pytest.raises(ValueError, match="window >= 1"):
        CollapseMonitor(window=0)
    with pytest.raises(ValueError, match="support_threshold in"):
        CollapseMonitor(support_threshold=2)
    with pytest.raises(ValueError, match="learned_fraction"):
        CollapseMonitor(learned_fraction=1)
    with pytest.raises(TypeError, match="collapse must be a CollapseMonitor"):
        SAILCallback(collapse="yes")


def test_the_callback_warns_and_logs_what_its_monitor_reports(cartpole_demos: Demonstrations, tmp_path):
    from stable_baselines3.common.env_util import make_vec_env

    env = VecSAILWrapper(make_vec_env("CartPole-v1", n_envs=2, seed=0), cartpole_demos, "gail", seed=0)
    # a hair-trigger monitor: any rollout whose reward is below its best so far, at once
    monitor = CollapseMonitor(reward_fraction=0.999999, return_fraction=0, patience=0, window=1)
    callback = SAILCallback(collapse=monitor)
    model = PPO("MlpPolicy", env, n_steps=64, batch_size=64, n_epochs=1, seed=0)
    model.set_logger(configure(str(tmp_path), ["csv", "log"]))
    with pytest.warns(CollapseWarning, match="has faded") as caught:
        model.learn(64 * 2 * 12, callback=callback)
    assert len([w for w in caught if issubclass(w.category, CollapseWarning)]) == 1
    assert callback.collapse_monitor is monitor and monitor.reported == {"reward"}
    assert "sail: The learned reward on the agent's pairs has faded" in (tmp_path / "log.txt").read_text()
    assert "sail/collapsed" in (tmp_path / "progress.csv").read_text().splitlines()[0]
    # and none at all with collapse=False
    with warnings.catch_warnings():
        warnings.simplefilter("error", CollapseWarning)
        PPO("MlpPolicy", env, n_steps=64, batch_size=64, n_epochs=1, seed=0).learn(
            64 * 2 * 12, callback=SAILCallback(collapse=False)
        )


def test_the_replay_callback_feeds_its_monitor_every_check_every_steps(pendulum_env, pendulum_demos):
    from conftest import FAST_RED
    from stable_baselines3 import SAC

    from sb3_sail import SAILReplayBuffer, SAILReplayCallback, SAILReward

    updates = []

    class Spy(CollapseMonitor):
        def update(self, num_timesteps, reward_mean, returns=(), support_mean=None):
            returns = list(returns)
            updates.append((num_timesteps, reward_mean, returns, support_mean))
            return super().update(num_timesteps, reward_mean, returns, support_mean)

    reward = SAILReward(
        pendulum_env.observation_space, pendulum_env.action_space, pendulum_demos, "sail-b", red_kwargs=FAST_RED
    )
    model = SAC("MlpPolicy", pendulum_env, seed=0, replay_buffer_class=SAILReplayBuffer, learning_starts=450)
    model.learn(600, callback=SAILReplayCallback(reward, batch_size=32, collapse=Spy(), check_every=100))
    assert [t for t, *_ in updates] == [100, 200, 300, 400, 500, 600]
    # the reward of the latest sampled batch, once the algorithm samples (after learning_starts)
    assert [r is None for _, r, _, _ in updates] == [True] * 4 + [False] * 2 and updates[-1][1] > 0
    assert 0 < updates[-1][3] <= 1  # and its support term, r_red
    returns = [r for _, _, episode, _ in updates for r in episode]
    assert len(returns) == 3 and all(r < 0 for r in returns)  # Pendulum's own return (Monitor below), 200 steps each


def test_a_reward_that_fades_within_the_first_window_is_reported():
    # the guide's DAC-without-gradient-penalty pattern: 0.69, 0.3, 0.01, then 1e-5 every 1,000 steps
    monitor = CollapseMonitor()
    messages = feed(monitor, [0.69, 0.3, 0.01] + [1e-5] * 600, step=1000)
    assert monitor.reported == {"reward"} and len(messages) == 1
    assert monitor.reward_peak == pytest.approx(0.3) and monitor.reports[0]["at"] <= 120_000


def test_a_reward_near_zero_from_the_start_is_reported():
    monitor = CollapseMonitor()
    [message] = feed(monitor, [1e-7] * 200)
    assert monitor.reported == {"reward"} and "has faded: its median over the last 10 updates is 1e-07" in message
    assert 300_000 <= monitor.reports[0]["at"] <= 310_000  # from support_after (200k), held for the patience
    assert feed(CollapseMonitor(reward_floor=0), [1e-7] * 200) == []  # the floor turned off
    # a cloned start off the support, its reward near 0 for 120k steps before it climbs, is not reported
    climbing = [1e-4] * 60 + list(np.linspace(1e-4, 0.3, 100))
    assert feed(CollapseMonitor(), climbing) == []


def test_a_signed_reward_is_measured_from_its_floor_of_minus_one():
    falling = list(np.linspace(-0.05, -0.95, 30)) + [-0.95] * 100
    monitor = CollapseMonitor(method="sail-s")
    [message] = feed(monitor, falling)
    assert monitor.signed and monitor.reported == {"reward"}
    assert "measured from the signed reward's floor of -1" in message
    # a signed reward that stays where it started has not faded
    assert feed(CollapseMonitor(method="gail-s"), [-0.5] * 200) == []
    # as an unsigned one it would never have a positive peak: the old blind spot
    assert not CollapseMonitor(method="sail-b").signed


def test_a_stationary_noisy_return_is_not_reported_as_a_fall():
    # N(220, 60), 3 episodes per 1,024-step rollout, 1M steps: a run that never changed
    for seed in range(20):
        rng = np.random.default_rng(seed)
        monitor = CollapseMonitor(reward_fraction=0)
        for i in range(1, 1_000_000 // 1024 + 1):
            monitor.update(i * 1024, None, rng.normal(220, 60, 3))
        assert "return" not in monitor.reported, seed
    # the same noise around a real fall, from 3,000 to 300, is still reported
    rng = np.random.default_rng(0)
    monitor = CollapseMonitor(reward_fraction=0)
    for i in range(1, 600):
        monitor.update(i * 1024, None, rng.normal(100 if i < 20 else 3000 if i < 200 else 300, 60, 3))
    assert monitor.reported == {"return"}


def test_each_end_of_training_with_a_new_evaluation_is_judged():
    # learn() in chunks (reset_num_timesteps=False): every chunk's end is judged, on its own latest evaluation
    monitor = CollapseMonitor(expert_return=500.0, random_return=20.0)
    said = []
    for steps, mean in ((1024, 100.0), (2048, 85.0), (3072, 90.0)):
        monitor.evaluation(steps, mean)
        said += monitor.finish(steps)
    assert len(said) == 3 and "at 0.14 of the demonstrations' return" in said[1]
    assert monitor.finish(4096) == []  # no evaluation since the last end


@pytest.mark.parametrize(
    ("expert", "random", "reason"),
    [
        (-716.0, None, "a random policy's return is unknown"),
        (None, -1200.0, "the demonstrations' return is unknown"),
        (-1300.0, -1200.0, "is not above a random policy's"),
    ],
)
def test_an_end_of_training_that_cannot_be_scored_says_so_once(expert, random, reason):
    monitor = CollapseMonitor(expert_return=expert, random_return=random)
    monitor.evaluation(100, -900.0)
    [message] = monitor.finish(100)
    assert "cannot be scored" in message and reason in message and monitor.reported == {"unscored"}
    monitor.evaluation(200, -800.0)
    assert monitor.finish(200) == []


def test_the_score_runs_from_the_measured_random_policy():
    # expert 230, random -180: a policy at 100 is 0.68 of the way, not "0.43" as with a random return of 0
    monitor = CollapseMonitor(expert_return=230.0, random_return=-180.0)
    assert monitor.score(100.0) == pytest.approx(280 / 410)
    monitor.evaluation(100, 100.0)
    assert monitor.finish(100) == []


def test_watch_evaluations_measures_a_random_policy_on_a_task_with_negative_returns(pendulum_demos, tmp_path):
    import gymnasium as gym
    from conftest import FAST_RED
    from stable_baselines3.common.callbacks import EvalCallback
    from stable_baselines3.common.env_util import make_vec_env

    from sb3_sail import SAILWrapper

    env = SAILWrapper(gym.make("Pendulum-v1"), pendulum_demos, "sail-b", red_kwargs=FAST_RED, seed=0)
    sail = env.callback()
    evaluations = EvalCallback(
        make_vec_env("Pendulum-v1", n_envs=1, seed=1),
        eval_freq=512,
        n_eval_episodes=2,
        callback_after_eval=WatchEvaluations(sail),
    )
    model = PPO("MlpPolicy", env, n_steps=256, batch_size=64, n_epochs=1, seed=0)
    model.set_logger(configure(str(tmp_path), ["csv"]))
    with pytest.warns(CollapseWarning, match="has not learned the task"):
        model.learn(1024, callback=[evaluations, sail])
    monitor = sail.collapse_monitor
    assert monitor is not None and -1700 < monitor.random_return < -900  # Pendulum's random policy
    assert monitor.expert_return > -300  # the scripted swing-up
    assert "sail/random_return" in (tmp_path / "progress.csv").read_text().splitlines()[0]
