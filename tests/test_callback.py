import csv

import gymnasium as gym
import numpy as np
import pytest
from conftest import FAST_RED
from sb3_contrib import TRPO
from stable_baselines3 import PPO
from stable_baselines3.common.callbacks import BaseCallback
from stable_baselines3.common.env_util import make_vec_env
from stable_baselines3.common.evaluation import evaluate_policy
from stable_baselines3.common.logger import configure
from stable_baselines3.common.monitor import Monitor
from stable_baselines3.common.vec_env import SubprocVecEnv, VecEnv, VecMonitor, VecNormalize

from sb3_sail import SAILCallback, SAILWrapper, VecSAILWrapper
from sb3_sail.rollouts import collect_demos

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


def test_forgetting_the_callback_warns_once(cartpole_demos):
    env = SAILWrapper(gym.make("CartPole-v1"), cartpole_demos.take(1), method="gail", seed=0)
    model = PPO("MlpPolicy", env, n_steps=256, batch_size=64, n_epochs=1, policy_kwargs={"net_arch": [8]})
    with pytest.warns(UserWarning, match="without its callback") as record:
        model.learn(env.pairs.WARN_UNRECORDED + 1024)
    assert sum("without its callback" in str(w.message) for w in record) == 1


def test_with_the_callback_there_is_no_warning(cartpole_demos, recwarn):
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
