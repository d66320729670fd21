"""The callbacks: SAILCallback (on-policy), SAILReplayCallback (off-policy), BCRegularizer."""

import csv

import gymnasium as gym
import numpy as np
import pytest
import torch as th
from conftest import FAST_RED, cartpole_expert
from sb3_contrib import TRPO
from stable_baselines3 import PPO, SAC, TD3
from stable_baselines3.common.callbacks import BaseCallback
from stable_baselines3.common.env_util import make_vec_env
from stable_baselines3.common.evaluation import evaluate_policy
from stable_baselines3.common.logger import configure
from stable_baselines3.common.monitor import Monitor
from stable_baselines3.common.vec_env import SubprocVecEnv, VecEnv, VecMonitor, VecNormalize

from sb3_sail import (
    AbsorbingIndicatorWrapper,
    BCRegularizer,
    Demonstrations,
    Recipe,
    SAILCallback,
    SAILReplayBuffer,
    SAILReplayCallback,
    SAILReward,
    SAILWrapper,
    UnclippedActions,
    VecSAILWrapper,
    load_demos,
    pretrain_policy,
)
from sb3_sail.demos.rollouts import collect_demos
from sb3_sail.envs.pairs import PairBuffer

TINY = {"net_arch": [8]}


@pytest.mark.parametrize("algo", [PPO, TRPO])
def test_trains_discriminator_every_n_rollouts_and_logs(algo, cartpole_demos, tmp_path):
    venv = VecSAILWrapper(make_vec_env("CartPole-v1", n_envs=2, seed=0), cartpole_demos.take(2), red_kwargs=FAST_RED, seed=0)
    model = algo("MlpPolicy", venv, n_steps=32, policy_kwargs=TINY, seed=0)
    model.set_logger(configure(str(tmp_path), ["csv"]))
    calls = []
    original = venv.reward_model.train_discriminator

    def spy(obs, acts, **kw):
        # the latest rollout as SB3 stored it: the observations its actions were taken in
        latest = model.rollout_buffer.observations.reshape(64, -1)
        calls.append((len(obs), kw["batch_size"], np.array_equal(obs[-64:], latest)))
        return original(obs, acts, **kw)

    venv.reward_model.train_discriminator = spy
    model.learn(32 * 2 * 8, callback=venv.callback(train_freq=3, rollouts=1))
    # the paper's update: rollouts 3 and 6, one gradient step on the latest rollout each
    assert calls == [(64, 64, True), (64, 64, True)]
    assert len(venv.pairs) == 64  # rollout 7's pairs were dropped when rollout 8 ended
    assert venv.reward_model.n_disc_updates == 2
    with open(tmp_path / "progress.csv") as f:
        rows = list(csv.DictReader(f))
    for key in ("sail/disc_loss", "sail/disc_acc_agent", "sail/disc_acc_expert", "sail/r_red_mean", "sail/reward_mean"):
        assert key in rows[0], key
    assert any(row["sail/disc_loss"] for row in rows)


def test_by_default_all_rollouts_since_the_last_update(cartpole_demos):
    venv = VecSAILWrapper(make_vec_env("CartPole-v1", n_envs=2, seed=0), cartpole_demos.take(2), red_kwargs=FAST_RED, seed=0)
    model = PPO("MlpPolicy", venv, n_steps=32, policy_kwargs=TINY, seed=0)
    calls = []
    original = venv.reward_model.train_discriminator
    venv.reward_model.train_discriminator = lambda obs, acts, **kw: (
        calls.append((len(obs), kw["batch_size"])) or original(obs, acts, **kw)
    )
    model.learn(32 * 2 * 8, callback=venv.callback(train_freq=3))
    assert calls == [(3 * 64, 64), (3 * 64, 64)]  # 3 gradient steps per update
    assert len(venv.pairs) == 2 * 64  # rollouts 7 and 8, kept for the next update


def test_episode_returns_reported_by_sb3_are_the_env_ones(cartpole_demos):
    env = SAILWrapper(gym.make("CartPole-v1"), cartpole_demos.take(1), red_kwargs=FAST_RED, seed=0)
    model = PPO("MlpPolicy", env, n_steps=256, policy_kwargs=TINY, seed=0)
    model.learn(512, callback=env.callback())
    episodes = list(model.ep_info_buffer)
    assert episodes and all(ep["r"] == ep["l"] for ep in episodes)  # CartPole: return == length


def test_refuses_single_env_wrapper_inside_subprocvecenv(cartpole_demos):
    demos = cartpole_demos.take(1)
    outer = SAILWrapper(gym.make("CartPole-v1"), demos, red_kwargs=FAST_RED)
    venv = make_vec_env(
        lambda: SAILWrapper(gym.make("CartPole-v1"), demos, red_kwargs=FAST_RED),
        n_envs=2,
        vec_env_cls=SubprocVecEnv,
        # fork: the workers start from this process, its imports and its one torch thread (forkserver: 20x slower)
        vec_env_kwargs={"start_method": "fork"},
    )
    try:
        model = PPO("MlpPolicy", venv, n_steps=16, policy_kwargs=TINY)
        with pytest.raises(ValueError, match="VecSAILWrapper"):
            model.learn(32, callback=outer.callback())
    finally:
        venv.close()


def test_refuses_a_wrapper_the_model_does_not_train_on(cartpole_demos):
    demos = cartpole_demos.take(1)
    used = SAILWrapper(gym.make("CartPole-v1"), demos, red_kwargs=FAST_RED)
    other = SAILWrapper(gym.make("CartPole-v1"), demos, red_kwargs=FAST_RED)
    model = PPO("MlpPolicy", used, n_steps=16, policy_kwargs=TINY)
    with pytest.raises(ValueError, match="not part of the model's environment"):
        model.learn(32, callback=other.callback())


def test_without_a_wrapper_it_trains_the_one_in_the_models_environment(cartpole_demos):
    """As an rl-baselines3-zoo file makes it: callback: [sb3_sail.SAILCallback], no arguments."""
    demos = cartpole_demos.take(1)
    sail = VecSAILWrapper(make_vec_env("CartPole-v1", n_envs=2, seed=0), demos, red_kwargs=FAST_RED, seed=0)
    model = PPO("MlpPolicy", VecNormalize(sail, norm_reward=False), n_steps=16, policy_kwargs=TINY, seed=0)
    callback = SAILCallback(train_freq=1)
    model.learn(64, callback=callback)
    assert callback.wrapper is sail and callback.reward_model is sail.reward_model
    assert sail.reward_model.n_disc_updates == 2 and callback.batches_rewards
    one = SAILWrapper(gym.make("CartPole-v1"), demos, red_kwargs=FAST_RED)
    single = SAILCallback()
    PPO("MlpPolicy", one, n_steps=16, policy_kwargs=TINY).learn(16, callback=single)
    assert single.wrapper is one


def test_without_a_wrapper_none_or_several_are_refused(cartpole_demos):
    demos = cartpole_demos.take(1)
    plain = PPO("MlpPolicy", make_vec_env("CartPole-v1", n_envs=2), n_steps=16, policy_kwargs=TINY)
    with pytest.raises(ValueError, match="has no reward wrapper: wrap it in VecSAILWrapper"):
        plain.learn(16, callback=SAILCallback())
    each = make_vec_env("CartPole-v1", n_envs=2, wrapper_class=lambda env: SAILWrapper(env, demos, red_kwargs=FAST_RED))
    with pytest.raises(ValueError, match="holds 2 reward wrappers"):
        PPO("MlpPolicy", each, n_steps=16, policy_kwargs=TINY).learn(16, callback=SAILCallback())


def test_bad_arguments(cartpole_demos):
    env = SAILWrapper(gym.make("CartPole-v1"), cartpole_demos.take(1), method="gail")
    with pytest.raises(ValueError, match="train_freq >= 1"):
        SAILCallback(env, train_freq=0)
    with pytest.raises(ValueError, match="rollouts >= 1 or None"):
        SAILCallback(env, rollouts=0)


def test_sail_b_with_trpo_learns_to_imitate_a_scripted_expert(cartpole_demos):
    """The paper's setting in small: 4 expert trajectories subsampled every 20, TRPO, SAIL-b."""
    demos = cartpole_demos.take(4).subsample(every=20, seed=0)
    assert len(demos) == 100
    venv = VecSAILWrapper(make_vec_env("CartPole-v1", n_envs=8, seed=0), demos, method="sail-b", seed=0)
    model = TRPO("MlpPolicy", venv, n_steps=128, seed=0)
    eval_env = Monitor(gym.make("CartPole-v1"))  # the environment's own reward
    random_return = np.mean(collect_demos(eval_env, lambda obs: eval_env.action_space.sample(), 20, seed=0).returns)
    model.learn(100_000, callback=venv.callback(train_freq=1))
    expert_return = float(np.mean(cartpole_demos.returns))
    learned_return, _ = evaluate_policy(model, eval_env, n_eval_episodes=20, deterministic=True)
    assert expert_return == 500.0
    assert random_return < 100
    assert learned_return > 0.8 * expert_return


def test_off_policy_algorithms_are_refused(random_box_demos):
    from stable_baselines3 import SAC

    env = SAILWrapper(gym.make("Pendulum-v1"), random_box_demos, method="gail")
    model = SAC("MlpPolicy", env, learning_starts=0, policy_kwargs={"net_arch": [8]})
    with pytest.raises(ValueError, match=r"SAC is off-policy.*Use PPO, A2C or sb3-contrib's TRPO"):
        model.learn(4, callback=env.callback())


def test_forgetting_the_callback_warns_once(cartpole_demos, monkeypatch):
    monkeypatch.setattr(PairBuffer, "WARN_UNRECORDED", 1000)  # the threshold's own value takes minutes of steps
    env = SAILWrapper(gym.make("CartPole-v1"), cartpole_demos.take(1), method="gail", seed=0)
    model = PPO("MlpPolicy", env, n_steps=256, batch_size=64, n_epochs=1, policy_kwargs={"net_arch": [8]})
    with pytest.warns(UserWarning, match="without its callback") as record:
        model.learn(env.pairs.WARN_UNRECORDED + 1024)
    assert sum("without its callback" in str(w.message) for w in record) == 1


def test_with_the_callback_there_is_no_warning(cartpole_demos, recwarn, monkeypatch):
    monkeypatch.setattr(PairBuffer, "WARN_UNRECORDED", 1000)
    env = SAILWrapper(gym.make("CartPole-v1"), cartpole_demos.take(1), method="gail", seed=0)
    model = PPO("MlpPolicy", env, n_steps=512, batch_size=64, n_epochs=1, policy_kwargs={"net_arch": [8]})
    model.learn(env.pairs.WARN_UNRECORDED + 1024, callback=env.callback())
    obs, _ = env.reset(seed=0)
    for _ in range(env.pairs.WARN_UNRECORDED + 1):  # using the trained wrapper afterwards is no mistake either
        obs, _, terminated, truncated, _ = env.step(model.predict(obs)[0])
        if terminated or truncated:
            obs, _ = env.reset()
    assert not [w for w in recwarn if "without its callback" in str(w.message)]


class StepRewards(BaseCallback):
    """Keeps the rewards the algorithm received at each step."""

    def __init__(self) -> None:
        super().__init__()
        self.rewards: list[np.ndarray] = []

    def _on_step(self) -> bool:
        self.rewards.append(np.array(self.locals["rewards"], copy=True))
        return True


def one_ppo_rollout(make_env, demos, batch_rewards: bool):
    env = make_env(demos)
    model = PPO("MlpPolicy", env, n_steps=256, n_epochs=1, policy_kwargs=TINY, seed=0)
    callback = env.callback(batch_rewards=batch_rewards)
    steps = StepRewards()
    model.learn(256 * (env.num_envs if isinstance(env, VecEnv) else 1), callback=[callback, steps])
    return model.rollout_buffer, callback, np.concatenate(steps.rewards)


def _vec(demos):
    venv = VecSAILWrapper(make_vec_env("Pendulum-v1", n_envs=2, seed=0), demos, red_kwargs=FAST_RED, seed=0)
    return VecNormalize(venv, norm_reward=False)


def _single(demos):
    env = gym.make("Pendulum-v1")
    env.reset(seed=0)
    return SAILWrapper(env, demos, red_kwargs=FAST_RED, seed=0)


@pytest.mark.parametrize("make_env", [_vec, _single], ids=["vec+VecNormalize", "single"])
def test_a_rollout_rewarded_in_one_batch_gets_the_step_by_step_rewards(make_env, random_box_demos):
    batch, batched, paid = one_ppo_rollout(make_env, random_box_demos, batch_rewards=True)
    step, stepwise, paid_stepwise = one_ppo_rollout(make_env, random_box_demos, batch_rewards=False)
    assert batched.batches_rewards and not stepwise.batches_rewards
    assert np.all(paid == 0) and np.all(paid_stepwise > 0)  # SAIL-b's reward is positive
    np.testing.assert_allclose(batch.observations, step.observations)  # the same rollout
    # Pendulum's 200-step limit falls inside the rollout: SB3's bootstrap of the truncation is kept
    np.testing.assert_allclose(batch.rewards, step.rewards, rtol=2e-4, atol=1e-6)
    np.testing.assert_allclose(batch.returns, step.returns, rtol=2e-4, atol=1e-5)
    np.testing.assert_allclose(batch.advantages, step.advantages, rtol=2e-4, atol=1e-5)


def test_rewards_are_served_step_by_step_where_a_batch_would_not_reach_the_algorithm(random_box_demos):
    def trained(venv):
        model = PPO("MlpPolicy", venv, n_steps=32, policy_kwargs=TINY, seed=0)
        callback = sail.callback()
        model.learn(64, callback=callback)
        return callback

    sail = VecSAILWrapper(make_vec_env("Pendulum-v1", n_envs=2, seed=0), random_box_demos, red_kwargs=FAST_RED, seed=0)
    assert not trained(VecNormalize(sail, norm_reward=True)).batches_rewards  # it normalises each step's reward
    assert not trained(VecMonitor(sail)).batches_rewards  # it sums each step's reward
    assert trained(VecNormalize(sail, norm_reward=False)).batches_rewards
    # after training, a step is rewarded as it happens
    sail.reset()
    obs = sail._last_obs
    action = np.zeros((2, 1), np.float32)
    sail.step_async(action)
    _, rewards, _, _ = sail.step_wait()
    np.testing.assert_allclose(rewards, sail.reward_model(obs, action), rtol=1e-6)
    assert np.all(rewards > 0)


def sac(env, **kwargs):
    return SAC("MlpPolicy", env, seed=0, replay_buffer_class=SAILReplayBuffer, **kwargs)


@pytest.fixture
def reward(pendulum_env, pendulum_demos):
    space = pendulum_env.observation_space, pendulum_env.action_space
    return SAILReward(*space, pendulum_demos, "sail-b", red_kwargs=FAST_RED, seed=0)


def test_discriminator_trains_on_batches_of_the_stated_size_on_its_schedule(pendulum_env, reward, monkeypatch):
    sizes = []
    train = reward.train_discriminator
    monkeypatch.setattr(reward, "train_discriminator", lambda obs, acts: sizes.append(len(obs)) or train(obs, acts))
    model = sac(pendulum_env, learning_starts=10_000)  # the policy does not train: only the schedule matters
    callback = SAILReplayCallback(reward, train_freq=20, gradient_steps=3, batch_size=48, learning_starts=100)
    model.learn(300, callback=callback)
    assert model.replay_buffer.reward_model is reward
    # steps 120, 140, ..., 300 (after learning_starts, as SB3's own training): 10 updates of 3
    # steps, each on 48 pairs of the buffer, never one
    assert sizes == [48] * 30
    assert reward.n_disc_updates == 30


def test_the_schedule_resumes_where_it_stopped(pendulum_env, pendulum_demos, reward, tmp_path):
    def run(steps, model=None):
        model = model or sac(pendulum_env, learning_starts=50, gradient_steps=1)
        model.learn(steps, callback=SAILReplayCallback(model_reward[0], train_freq=25), reset_num_timesteps=False)
        return model

    model_reward = [reward]
    model = run(200)
    model.save(tmp_path / "model.zip")
    model.save_replay_buffer(tmp_path / "buffer.pkl")
    reward.save(tmp_path / "reward.pt")
    resumed = SAC.load(tmp_path / "model.zip", env=pendulum_env)
    resumed.load_replay_buffer(tmp_path / "buffer.pkl")
    model_reward[0] = SAILReward.load(tmp_path / "reward.pt")
    run(200, resumed)
    assert resumed.num_timesteps == 400 and resumed.replay_buffer.size() == 400
    assert resumed.replay_buffer.reward_model is model_reward[0]  # attached again
    # updates at steps 75, 100, ..., 400, across the stop at 200
    assert model_reward[0].n_disc_updates == 14


def test_sac_imitates_a_pendulum_swing_up_from_the_learned_reward(pendulum_demos):
    # measured at 0.14.0: -187, -192, -198 and -191 after 6000 steps with SAC seeds 0-3 (expert
    # -180, random about -1200); after 4000, -560, -198, -258 and -484: seed 0 swings up between
    # 4000 and 5000 steps with torch's AVX2 and AVX-512 kernels, before 4000 with its plain ones
    # (ATEN_CPU_CAPABILITY=default: -197). Small networks and batches because SAC's update per
    # step is what this test's time goes to
    env = gym.make("Pendulum-v1")
    demos = pendulum_demos.subsample(5, seed=0)
    reward = SAILReward(env.observation_space, env.action_space, demos, "sail-b", red_kwargs=FAST_RED, seed=0)
    model = sac(env, learning_rate=2e-3, batch_size=128, policy_kwargs={"net_arch": [64, 64]})
    model.learn(6000, callback=SAILReplayCallback(reward, batch_size=128))
    evaluation = Monitor(gym.make("Pendulum-v1"))
    evaluation.reset(seed=0)
    mean, _ = evaluate_policy(model, evaluation, n_eval_episodes=10)
    # on the environment's own reward, never shown to the agent: -500 is 0.7 of the way from a
    # random policy (about -1200) to the expert
    assert mean > -500, mean


def test_refuses_what_it_cannot_train(pendulum_env, pendulum_demos, reward, cartpole_demos):
    with pytest.raises(ValueError, match="on-policy"):
        PPO("MlpPolicy", pendulum_env, n_steps=64).learn(64, callback=SAILReplayCallback(reward))
    with pytest.raises(ValueError, match="replay_buffer_class=SAILReplayBuffer"):
        TD3("MlpPolicy", pendulum_env, learning_starts=1000).learn(10, callback=SAILReplayCallback(reward))
    absorbing_env = AbsorbingIndicatorWrapper(pendulum_env)
    with pytest.raises(ValueError, match="shape"):
        sac(absorbing_env).learn(10, callback=SAILReplayCallback(reward))
    with pytest.raises(ValueError, match="absorbing"):
        sac(pendulum_env, replay_buffer_kwargs={"absorbing": True}).learn(10, callback=SAILReplayCallback(reward))
    last = SAILReward(
        absorbing_env.observation_space,
        absorbing_env.action_space,
        pendulum_demos,
        "gail",
        absorbing=True,
        absorbing_state="last",
        max_episode_steps=200,
        seed=0,
    )
    with pytest.raises(ValueError, match="absorbing_state='last'"):
        sac(absorbing_env, replay_buffer_kwargs={"absorbing": True}).learn(10, callback=SAILReplayCallback(last))
    with pytest.raises(ValueError, match="batch_size"):
        SAILReplayCallback(reward, batch_size=0)
    with pytest.raises(TypeError, match="SAILReward"):
        SAILReplayCallback(object())  # type: ignore[arg-type]


def test_refuses_a_reward_made_for_another_action_space(pendulum_env, pendulum_demos, reward):
    """A rescaled action space would score the agent on half the expert's scale, silently."""
    from gymnasium.wrappers import RescaleAction
    from stable_baselines3 import DQN

    rescaled = RescaleAction(gym.make("Pendulum-v1"), -1.0, 1.0)
    with pytest.raises(ValueError, match=r"made for the action space Box\(-2.0, 2.0.*SAC acts in Box\(-1.0, 1.0"):
        sac(rescaled).learn(10, callback=SAILReplayCallback(reward))
    two = gym.spaces.Box(-2.0, 2.0, (2,), np.float32)  # (2,) actions against the env's (1,)
    wide = Demonstrations.from_arrays(pendulum_demos.obs, np.repeat(pendulum_demos.acts, 2, axis=1), pendulum_demos.lengths)
    wide_reward = SAILReward(pendulum_env.observation_space, two, wide, "gail", seed=0)
    with pytest.raises(ValueError, match="made for the action space"):
        sac(pendulum_env, learning_starts=5).learn(20, callback=SAILReplayCallback(wide_reward))
    cartpole = gym.make("CartPole-v1")
    rng = np.random.default_rng(0)
    box_demos = Demonstrations.from_arrays(rng.normal(size=(50, 4)), rng.uniform(-1, 1, (50, 1)))
    box_reward = SAILReward(cartpole.observation_space, gym.spaces.Box(-1.0, 1.0, (1,), np.float32), box_demos, "gail")
    dqn = DQN("MlpPolicy", cartpole, replay_buffer_class=SAILReplayBuffer, learning_starts=5)
    with pytest.raises(ValueError, match="DQN acts in Discrete\\(2\\)"):
        dqn.learn(10, callback=SAILReplayCallback(box_reward))


def test_the_reward_model_is_made_from_what_a_yaml_file_can_say(pendulum_env, pendulum_demos, tmp_path):
    demos = tmp_path / "pendulum.npz"
    pendulum_demos.save(demos)
    callback = SAILReplayCallback(
        expert_demos=str(demos), method="gail", reward_kwargs={"disc_kwargs": {"grad_penalty": 10.0}}
    )
    sac(pendulum_env, learning_starts=50).learn(100, callback=callback)
    made = callback.reward_model
    assert made.method == "gail" and made.disc.config["grad_penalty"] == 10.0 and made.n_disc_updates == 50
    assert made.action_space == pendulum_env.action_space
    with pytest.raises(ValueError, match="Pass a reward_model, or expert_demos"):
        SAILReplayCallback()
    with pytest.raises(ValueError, match="not with reward_model"):
        SAILReplayCallback(made, method="sail-b")


def test_with_an_absorbing_buffer_the_reward_model_it_makes_is_padded_to_the_time_limit(pendulum_env, pendulum_demos):
    from sb3_sail.recipe import OFF_POLICY_GRAD_PENALTY

    callback = SAILReplayCallback(expert_demos=pendulum_demos, method="gail")
    absorbing_env = AbsorbingIndicatorWrapper(pendulum_env)
    sac(absorbing_env, learning_starts=50, replay_buffer_kwargs={"absorbing": True}).learn(60, callback=callback)
    made = callback.reward_model
    assert made.absorbing and made.max_episode_steps == 200 and made.absorbing_pairs == "once"
    assert made.disc.config["grad_penalty"] == OFF_POLICY_GRAD_PENALTY  # the recipe's, as the runner's
    assert made.observation_space == absorbing_env.observation_space
    unlimited = AbsorbingIndicatorWrapper(gym.make("Pendulum-v1", max_episode_steps=None).unwrapped)
    with pytest.raises(ValueError, match="time limit"):
        model = sac(unlimited, replay_buffer_kwargs={"absorbing": True})
        model.learn(10, callback=SAILReplayCallback(expert_demos=pendulum_demos, method="gail"))


def test_a_reward_without_discriminator_is_only_relabelled(pendulum_env, pendulum_demos):
    space = pendulum_env.observation_space, pendulum_env.action_space
    red = SAILReward(*space, pendulum_demos, "red", red_kwargs=FAST_RED, seed=0)
    model = sac(pendulum_env, learning_starts=50, gradient_steps=1)
    model.learn(100, callback=SAILReplayCallback(red))
    assert red.n_disc_updates == 0
    batch = model.replay_buffer.sample(16)
    assert np.all((batch.rewards.numpy() >= 0) & (batch.rewards.numpy() <= 1))


def test_sb3_contrib_tqc_and_several_environments_train_unchanged(pendulum_demos, reward):
    from sb3_contrib import TQC
    from stable_baselines3.common.env_util import make_vec_env

    venv = make_vec_env("Pendulum-v1", n_envs=2, seed=0)
    model = TQC("MlpPolicy", venv, learning_starts=100, seed=0, replay_buffer_class=SAILReplayBuffer)
    model.learn(300, callback=SAILReplayCallback(reward, batch_size=32))
    # 2 environments: steps of 2 transitions, updates after learning_starts (num_timesteps 102 ... 300)
    assert reward.n_disc_updates == 100
    assert model.replay_buffer.reward_model is reward


class PaysTheOtherAction(gym.Wrapper):
    """CartPole that charges 1 for the action the expert would take: RL drives the clone away."""

    def reset(self, **kwargs):
        self.obs, info = self.env.reset(**kwargs)
        return self.obs, info

    def step(self, action):
        reward = -float(int(action) == cartpole_expert(self.obs))
        self.obs, _, terminated, truncated, info = self.env.step(action)
        return self.obs, reward, terminated, truncated, info


def agreement(model, demos) -> float:
    return float((model.predict(demos.obs, deterministic=True)[0] == demos.acts.reshape(-1)).mean())


def cloned_ppo(demos) -> PPO:
    model = PPO("MlpPolicy", PaysTheOtherAction(gym.make("CartPole-v1")), n_steps=256, learning_rate=1e-3, seed=0)
    pretrain_policy(model, demos, gradient_steps=1000)
    return model


def test_the_pull_keeps_a_cloned_policy_on_the_expert_where_the_reward_drives_it_off(cartpole_demos):
    alone = cloned_ppo(cartpole_demos)
    start = agreement(alone, cartpole_demos)
    alone.learn(4096)
    held = cloned_ppo(cartpole_demos)
    held.learn(4096, callback=BCRegularizer(cartpole_demos, gradient_steps=50))
    assert start > 0.9
    assert agreement(alone, cartpole_demos) < 0.85 and agreement(held, cartpole_demos) > 0.9  # 0.77 and 0.94-0.97


def test_first_rollout_is_left_alone_and_the_rate_decays_to_zero(cartpole_demos, tmp_path):
    model = cloned_ppo(cartpole_demos)
    model.set_logger(configure(str(tmp_path), ["csv"]))
    weights = [p.detach().clone() for p in model.policy.parameters()]
    regularizer = BCRegularizer(cartpole_demos, learning_rate=1e-3, decay_steps=512)
    model.learn(256, callback=regularizer)  # one rollout, one update: no cloning step yet
    model2 = cloned_ppo(cartpole_demos)
    model2.learn(256)
    assert all(th.equal(a, b) for a, b in zip(model.policy.parameters(), model2.policy.parameters(), strict=True))
    assert not all(th.equal(a, b) for a, b in zip(model.policy.parameters(), weights, strict=True))  # PPO did update
    assert regularizer.current_learning_rate() == pytest.approx(5e-4)  # 256 of 512 steps
    model.learn(768, callback=regularizer, reset_num_timesteps=False)
    assert regularizer.current_learning_rate() == 0.0
    log = (tmp_path / "progress.csv").read_text().splitlines()
    header = log[0].split(",")
    rates = [row.split(",")[header.index("sail/bc_learning_rate")] for row in log[1:]]
    assert [float(r) for r in rates if r] == [pytest.approx(5e-4)]  # at 256 steps; at 512 and 768 it is 0, skipped


def test_box_policy_mean_moves_and_its_log_std_does_not(pendulum_env, random_box_demos):
    model = PPO("MlpPolicy", pendulum_env, n_steps=64, seed=0)
    regularizer = BCRegularizer(random_box_demos, gradient_steps=50)
    regularizer.init_callback(model)
    log_std, before = model.policy.log_std.detach().clone(), regularizer.cloner.loss()
    regularizer.cloner.fit(50)
    assert regularizer.cloner.loss() < before
    assert th.equal(model.policy.log_std, log_std)  # exploration is the algorithm's to set


def test_bad_input_is_refused(cartpole_demos, pendulum_env, random_box_demos):
    with pytest.raises(ValueError, match="gradient_steps an integer >= 1"):
        BCRegularizer(cartpole_demos, gradient_steps=0)
    with pytest.raises(ValueError, match="decay_steps a finite number >= 1"):
        BCRegularizer(cartpole_demos, decay_steps=0)
    # each would have been taken, then failed at the first update or made no cloning step without a word
    for bad in (dict(decay_steps=float("nan")), dict(decay_steps=float("inf"))):
        with pytest.raises(ValueError, match="decay_steps a finite number"):
            BCRegularizer(cartpole_demos, **bad)
    for name in ("gradient_steps", "batch_size"):
        for value in (2.5, float("nan"), "10"):
            with pytest.raises(ValueError, match=f"{name} an integer >= 1"):
                BCRegularizer(cartpole_demos, **{name: value})
    for value in (float("nan"), 0.0, -1e-3):
        with pytest.raises(ValueError, match="finite learning_rate > 0"):
            BCRegularizer(cartpole_demos, learning_rate=value)
    with pytest.raises(ValueError, match="BCRegularizer needs an actor-critic policy"):
        SAC("MlpPolicy", pendulum_env).learn(10, callback=BCRegularizer(random_box_demos))
    with pytest.raises(
        ValueError, match="observations have shape \\(4,\\) per pair, but the observation space has shape \\(3,\\)"
    ):
        PPO("MlpPolicy", pendulum_env).learn(10, callback=BCRegularizer(cartpole_demos))


def test_observations_follow_vec_normalize_statistics_as_they_move(cartpole_demos):
    env = VecNormalize(make_vec_env("CartPole-v1", n_envs=1, seed=0), norm_reward=False)
    regularizer = BCRegularizer(cartpole_demos)
    regularizer.init_callback(PPO("MlpPolicy", env, seed=0))
    first = regularizer.cloner._observations().clone()
    env.obs_rms.mean = env.obs_rms.mean + 1.0  # training moved the statistics
    np.testing.assert_allclose(regularizer.cloner._observations().numpy(), env.normalize_obs(cartpole_demos.obs), atol=1e-5)
    assert not th.allclose(first, regularizer.cloner._observations())


# ---------------------------------------------------------------- the recipe's policy side and actions
class RolloutRewards(BaseCallback):
    """The learned rewards of each rollout, as the algorithm trains on them."""

    def __init__(self) -> None:
        super().__init__()
        self.rewards: list[np.ndarray] = []

    def _on_step(self) -> bool:
        return True

    def _on_rollout_end(self) -> None:
        self.rewards.append(self.model.rollout_buffer.rewards.copy())


def _pendulum_run(demos, wrapper_class=None, steps=512, **wrapper_kwargs):
    venv = make_vec_env("Pendulum-v1", n_envs=2, seed=0, wrapper_class=wrapper_class)
    sail = VecSAILWrapper(venv, demos, red_kwargs=FAST_RED, seed=0, **wrapper_kwargs)
    model = PPO("MlpPolicy", VecNormalize(sail, norm_reward=False), n_steps=64, batch_size=64, policy_kwargs=TINY, seed=0)
    rewards = RolloutRewards()
    model.learn(steps, callback=[sail.callback(train_freq=2), rewards])
    return sail, model, rewards.rewards


def test_sampled_actions_reach_the_reward_as_under_unclipped_actions(random_box_demos):
    # the paper's action path, two ways: UnclippedActions below the wrapper, or the callback taking the
    # rollout's actions; the environments get the same clipped actions, the reward the same sampled ones
    below, below_model, below_rewards = _pendulum_run(random_box_demos, wrapper_class=UnclippedActions)
    taken, taken_model, taken_rewards = _pendulum_run(random_box_demos, sampled_actions=True)
    _, _, clipped_rewards = _pendulum_run(random_box_demos, sampled_actions=False)
    assert len(taken_rewards) == 4 and taken.reward_model.n_disc_updates == 2
    for a, b in zip(below_rewards, taken_rewards, strict=True):
        np.testing.assert_allclose(a, b, rtol=1e-5, atol=1e-7)
    for name, weights in below.reward_model.disc.state_dict().items():
        th.testing.assert_close(weights, taken.reward_model.disc.state_dict()[name])
    # beyond a bound the sampled action is not the clipped one: the reward tells them apart
    assert np.abs(np.asarray(taken_rewards) - np.asarray(clipped_rewards)).max() > 1e-3
    # and the model keeps the task's bounds: predict clips, a saved model loads onto the plain task
    assert taken_model.action_space == gym.make("Pendulum-v1").action_space
    assert below_model.action_space != taken_model.action_space


def test_sampled_actions_the_callback_cannot_take_are_said(random_box_demos):
    venv = VecSAILWrapper(make_vec_env("Pendulum-v1", n_envs=1, seed=0), random_box_demos, red_kwargs=FAST_RED, seed=0,
                          sampled_actions=True)  # fmt: skip
    model = PPO("MlpPolicy", VecNormalize(venv, norm_reward=True), n_steps=32, batch_size=32, policy_kwargs=TINY, seed=0)
    with pytest.warns(UserWarning, match="sees them clipped"):
        model.learn(32, callback=venv.callback())


def _cloned_loss(model, demos):
    from sb3_sail.pretrain import PolicyCloner

    return PolicyCloner(model, demos).loss()


def test_the_callback_clones_at_the_start_as_pretrain_policy_before_learn(random_box_demos):
    def model_of(demos):
        venv = VecSAILWrapper(make_vec_env("Pendulum-v1", n_envs=2, seed=0), demos, red_kwargs=FAST_RED, seed=0)
        env = VecNormalize(venv, norm_reward=False)
        return venv, env, PPO("MlpPolicy", env, n_steps=64, batch_size=64, policy_kwargs=TINY, seed=0)

    venv, env, before = model_of(random_box_demos)
    pretrain_policy(before, random_box_demos, gradient_steps=300, seed=0)
    before.learn(128, callback=venv.callback(clone_steps=0))
    venv, env_in, inside = model_of(random_box_demos)
    inside.learn(128, callback=venv.callback(clone_steps=300, seed=0))
    # the normaliser starts from the expert's states and then takes the reset's in, both ways
    np.testing.assert_allclose(env.obs_rms.mean, env_in.obs_rms.mean, rtol=1e-6)
    np.testing.assert_allclose(env.obs_rms.var, env_in.obs_rms.var, rtol=1e-6)
    for a, b in zip(before.policy.parameters(), inside.policy.parameters(), strict=True):
        th.testing.assert_close(a, b)


def test_the_callback_clones_once_and_pulls_as_told(pendulum_demos, tmp_path):
    venv = VecSAILWrapper(make_vec_env("Pendulum-v1", n_envs=1, seed=0), pendulum_demos, red_kwargs=FAST_RED, seed=0)
    model = PPO("MlpPolicy", venv, n_steps=64, batch_size=64, policy_kwargs=TINY, seed=0)
    model.set_logger(configure(str(tmp_path), ["csv"]))
    untrained = _cloned_loss(model, pendulum_demos)
    callback = venv.callback(clone_steps=2000, pull_steps=5, pull_fade=1000)
    model.learn(128, callback=callback)
    assert _cloned_loss(model, pendulum_demos) < 0.6 * untrained
    assert callback.pull is not None and callback.pull.gradient_steps == 5 and callback.pull.decay_steps == 1000
    weights = [p.detach().clone() for p in model.policy.parameters()]
    again = venv.callback(clone_steps=100_000, pull_steps=0)  # a resumed run: no second clone
    model.learn(64, callback=again, reset_num_timesteps=False)
    assert again.pull is None
    assert not all(th.equal(a, b) for a, b in zip(weights, model.policy.parameters(), strict=True))  # PPO updated
    log = (tmp_path / "progress.csv").read_text().splitlines()
    assert "sail/clone_loss" in log[0] and "sail/bc_loss" in log[0]


def test_the_recipe_clones_and_pulls_on_mujoco_and_leaves_a_task_it_does_not_know_alone(random_box_demos):
    hopper = load_demos("shipped:Hopper-v4").take(1)
    venv = VecSAILWrapper(make_vec_env("Hopper-v4", n_envs=1, seed=0), hopper, seed=0, red_kwargs=FAST_RED)
    assert venv.sampled_from_rollouts
    callback = venv.callback()
    PPO("MlpPolicy", venv, n_steps=64, batch_size=64, policy_kwargs=TINY, seed=0).learn(64, callback=callback)
    assert callback.recipe() == Recipe.for_task("Hopper-v4", "sail-b")
    assert callback.pull is not None and callback.pull.decay_steps == Recipe().pull_fade
    pendulum = VecSAILWrapper(make_vec_env("Pendulum-v1", n_envs=1, seed=0), random_box_demos, red_kwargs=FAST_RED)
    assert not pendulum.sampled_from_rollouts
    # PPO moves nothing with a learning rate of 0: only a clone could
    model = PPO("MlpPolicy", pendulum, n_steps=64, batch_size=64, policy_kwargs=TINY, learning_rate=0.0, seed=0)
    weights = [p.detach().clone() for p in model.policy.parameters()]
    quiet = pendulum.callback()
    model.learn(64, callback=quiet)
    assert quiet.pull is None and quiet.recipe().clone_steps == 0
    assert all(th.equal(a, b) for a, b in zip(weights, model.policy.parameters(), strict=True))


def test_bad_recipe_arguments_are_refused(cartpole_demos):
    for bad in ({"clone_steps": -1}, {"pull_steps": 1.5}, {"pull_fade": True}):
        with pytest.raises(ValueError, match="integer >= 0"):
            SAILCallback(**bad)


def test_a_reward_model_made_without_a_seed_takes_the_algorithms(cartpole_demos):
    """One seed, the algorithm's, makes the whole run: the reward model's networks and draws included."""

    def run(**reward_seed):
        venv = VecSAILWrapper(
            make_vec_env("CartPole-v1", n_envs=2, seed=0), cartpole_demos, red_kwargs=FAST_RED, **reward_seed
        )
        PPO("MlpPolicy", venv, n_steps=64, seed=7).learn(128, callback=venv.callback())
        return venv.reward_model

    first, second = run(), run()
    assert first.seed == second.seed == 7 and first.sigma == second.sigma
    for a, b in zip(first.disc.parameters(), second.disc.parameters(), strict=True):
        assert th.equal(a, b)
    assert run(seed=3).seed == 3  # a seed given is kept
    with pytest.raises(ValueError, match="made without a seed"):
        first.seed_from(1)
