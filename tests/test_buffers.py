import gymnasium as gym
import numpy as np
import pytest
from conftest import FAST_RED
from stable_baselines3 import SAC
from stable_baselines3.common.buffers import ReplayBuffer
from stable_baselines3.common.env_util import make_vec_env
from stable_baselines3.common.vec_env import DummyVecEnv, VecNormalize

from sb3_sail import AbsorbingIndicatorWrapper, SAILReplayBuffer, SAILReward


class RecordActions(gym.Wrapper):
    """Keeps the observations and actions the environment gave and received."""

    def __init__(self, env):
        super().__init__(env)
        self.obs, self.acts = [], []

    def reset(self, **kwargs):
        obs, info = self.env.reset(**kwargs)
        self._last = obs
        return obs, info

    def step(self, action):
        self.obs.append(self._last)
        self.acts.append(np.asarray(action, dtype=np.float32))
        obs, reward, terminated, truncated, info = self.env.step(action)
        self._last = obs
        return obs, reward, terminated, truncated, info


def collect(env, steps=300, **buffer_kwargs):
    """A SAC that only collects (learning_starts beyond ``steps``), and its buffer."""
    kwargs = dict(replay_buffer_class=SAILReplayBuffer, replay_buffer_kwargs=buffer_kwargs)
    model = SAC("MlpPolicy", env, learning_starts=10_000, seed=0, **kwargs)
    model.learn(steps)
    return model, model.replay_buffer


def test_rewards_are_the_current_models_on_the_stored_pairs(pendulum_demos):
    recorder = RecordActions(gym.make("Pendulum-v1"))
    _model, buffer = collect(recorder)
    space = recorder.observation_space, recorder.action_space
    reward = SAILReward(*space, pendulum_demos, "sail-b", red_kwargs=FAST_RED, seed=0)
    buffer.reward_model = reward
    inds = np.arange(50)
    obs, acts = buffer.transitions(inds, np.zeros(50, dtype=int))
    # the stored pairs are what the environment gave and received (SAC stores actions in [-1, 1])
    np.testing.assert_allclose(obs, np.asarray(recorder.obs[:50]), rtol=1e-6)
    np.testing.assert_allclose(acts, np.asarray(recorder.acts[:50]).reshape(50, 1), atol=1e-5)
    assert np.abs(acts).max() > 1.0  # Pendulum's torques reach 2: unscaled
    before = buffer._get_samples(inds).rewards.numpy().ravel()
    # the batch scored in the buffer and by the reward model directly (r_red cached there): the same rewards
    np.testing.assert_allclose(before, reward(obs, acts), rtol=2e-4, atol=1e-7)
    assert not np.allclose(before, buffer.rewards[inds, 0])  # not the environment's reward
    for _ in range(20):
        reward.train_discriminator(*buffer.sample_pairs(64))
    after = buffer._get_samples(inds).rewards.numpy().ravel()
    np.testing.assert_allclose(after, reward(obs, acts), rtol=2e-4, atol=1e-7)
    # what SAILReplayCallback logs: the batch's reward and support term
    parts = reward.components(obs, acts)
    assert buffer.last_reward_mean == pytest.approx(parts["reward"].mean(), rel=1e-5)
    assert buffer.last_r_red_mean == pytest.approx(parts["r_red"].mean(), rel=1e-5) and 0 < buffer.last_r_red_mean <= 1
    assert np.abs(after - before).max() > 1e-3  # the same transitions, relabelled by the update
    assert buffer.sample(32).rewards.shape == (32, 1)


def test_raw_observations_reach_the_reward_under_vec_normalize(pendulum_demos):
    recorder = RecordActions(gym.make("Pendulum-v1"))
    venv = VecNormalize(DummyVecEnv([lambda: recorder]), norm_reward=False)
    _model, buffer = collect(venv, steps=200)
    obs, _ = buffer.transitions(np.arange(100), np.zeros(100, dtype=int))
    np.testing.assert_allclose(obs, np.asarray(recorder.obs[:100]), rtol=1e-6)
    buffer.reward_model = SAILReward(venv.observation_space, venv.action_space, pendulum_demos, "gail", seed=0)
    samples = buffer._get_samples(np.arange(100), env=venv)  # what the algorithm sees: normalised
    assert not np.allclose(samples.observations.numpy(), obs, atol=1e-2)


def test_several_environments_and_sampling_without_a_reward_model(pendulum_demos):
    venv = make_vec_env("Pendulum-v1", n_envs=3, seed=0)
    _model, buffer = collect(venv, steps=150)
    assert buffer.size() == 50 and buffer.observations.shape[1] == 3
    with pytest.raises(RuntimeError, match="SAILReplayCallback"):
        buffer.sample(8)
    buffer.reward_model = SAILReward(venv.observation_space, venv.action_space, pendulum_demos, "gail", seed=0)
    assert buffer.sample(8).rewards.shape == (8, 1)
    obs, _acts = buffer.sample_pairs(40, recent=5)
    latest = buffer.observations[buffer.pos - 5 : buffer.pos].reshape(-1, 3)
    assert all(any(np.array_equal(o, row) for row in latest) for o in obs)  # from the latest 5 steps only


class EndsAt(gym.Env):
    """A one-feature walk: terminates when the position reaches 3, truncated at step 10 (the time limit)."""

    observation_space = gym.spaces.Box(-np.inf, np.inf, (1,), np.float32)
    action_space = gym.spaces.Box(-1.0, 1.0, (1,), np.float32)

    def __init__(self, terminate: bool):
        self.terminate = terminate

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        self.x, self.t = 0.0, 0
        return np.array([self.x], np.float32), {}

    def step(self, action):
        self.x += 1.0
        self.t += 1
        return np.array([self.x], np.float32), 0.0, self.terminate and self.x >= 3, False, {}


def test_absorbing_termination_is_stored_as_a_transition_into_the_absorbing_state():
    env = AbsorbingIndicatorWrapper(gym.wrappers.TimeLimit(EndsAt(terminate=True), max_episode_steps=10))
    _, buffer = collect(env, steps=6, absorbing=True, absorbing_per_episode=2)
    obs, next_obs, dones = buffer.observations[:, 0], buffer.next_observations[:, 0], buffer.dones[:, 0]
    # one episode: x 0 -> 1 -> 2 -> 3 (terminal), then 2 absorbing self-transitions, then the next episode
    np.testing.assert_array_equal(obs[:6], [[0, 0], [1, 0], [2, 0], [0, 1], [0, 1], [0, 0]])
    np.testing.assert_array_equal(next_obs[2:5], [[0, 1], [0, 1], [0, 1]])
    assert not dones[:6].any()  # the critic bootstraps through the absorbing state
    assert np.abs(buffer.actions[3:5]).max() > 0  # random actions there (the reward ignores them)


def test_absorbing_keeps_a_truncation_a_truncation():
    env = AbsorbingIndicatorWrapper(gym.wrappers.TimeLimit(EndsAt(terminate=False), max_episode_steps=4))
    _, buffer = collect(env, steps=8, absorbing=True)
    assert buffer.size() == 8  # no absorbing transition added
    assert buffer.dones[3, 0] and buffer.timeouts[3, 0]
    assert not buffer.observations[:8, 0, -1].any()


def test_bad_settings_are_refused(pendulum_env):
    space = pendulum_env.observation_space, pendulum_env.action_space
    with pytest.raises(ValueError, match="optimize_memory_usage"):
        SAILReplayBuffer(100, *space, optimize_memory_usage=True, handle_timeout_termination=False)
    with pytest.raises(ValueError, match="absorbing_per_episode"):
        SAILReplayBuffer(100, *space, absorbing=True, absorbing_per_episode=0)
    with pytest.raises(ValueError, match="flat Box"):
        SAILReplayBuffer(100, gym.spaces.Box(0, 1, (2, 2)), space[1], absorbing=True)
    assert issubclass(SAILReplayBuffer, ReplayBuffer)


def test_a_dict_observation_space_is_refused_with_what_to_do(pendulum_env):
    """SB3's own buffer fails on a Dict with "'str' object cannot be interpreted as an integer"."""
    spaces = gym.spaces.Dict({"position": gym.spaces.Box(-1, 1, (2,)), "speed": gym.spaces.Box(-1, 1, (1,))})
    with pytest.raises(TypeError, match=r"needs a Box observation space, got Dict.*FlattenObservation"):
        SAILReplayBuffer(100, spaces, pendulum_env.action_space)
    with pytest.raises(TypeError, match="needs a Box observation space, got Discrete"):
        SAILReplayBuffer(100, gym.spaces.Discrete(3), pendulum_env.action_space)


def test_saved_buffer_leaves_the_reward_model_out(pendulum_demos, tmp_path):
    model, buffer = collect(gym.make("Pendulum-v1"), steps=100)
    buffer.reward_model = SAILReward(buffer.observation_space, buffer.action_space, pendulum_demos, "gail", seed=0)
    model.save_replay_buffer(tmp_path / "buffer.pkl")
    model.load_replay_buffer(tmp_path / "buffer.pkl")
    assert isinstance(model.replay_buffer, SAILReplayBuffer) and model.replay_buffer.reward_model is None
    np.testing.assert_array_equal(model.replay_buffer.observations, buffer.observations)


def test_support_term_is_computed_once_per_stored_transition(pendulum_demos, monkeypatch):
    model = SAC(
        "MlpPolicy",
        gym.make("Pendulum-v1"),
        buffer_size=100,
        learning_starts=10_000,
        seed=0,
        replay_buffer_class=SAILReplayBuffer,
    )
    model.learn(120)  # the buffer has wrapped: rows 0-19 rewritten
    buffer = model.replay_buffer
    reward = SAILReward(buffer.observation_space, buffer.action_space, pendulum_demos, "sail-b", red_kwargs=FAST_RED, seed=0)
    buffer.reward_model = reward
    asked: list[int] = []
    support = reward.support
    monkeypatch.setattr(reward, "support", lambda obs, acts: asked.append(len(obs)) or support(obs, acts))
    inds = np.arange(0, 100, 2)
    first = buffer._get_samples(inds).rewards.numpy().ravel()
    again = buffer._get_samples(np.concatenate([inds, inds + 1])).rewards.numpy().ravel()
    assert asked == [50, 50]  # the second batch asked only for the pairs not seen before
    np.testing.assert_allclose(again[:50], first, rtol=1e-6)
    obs, acts = buffer.transitions(np.arange(100), np.zeros(100, dtype=int))
    np.testing.assert_allclose(again, reward(obs[np.r_[inds, inds + 1]], acts[np.r_[inds, inds + 1]]), rtol=1e-5)
    # a step stored over row 20 makes its support term new; the other rows keep theirs
    model.learn(1, reset_num_timesteps=False)
    buffer._get_samples(np.arange(100))
    assert asked[-1] == 1
    # another reward model: every support term is its own
    buffer.reward_model = SAILReward(
        buffer.observation_space, buffer.action_space, pendulum_demos, "sail", red_kwargs=FAST_RED, seed=1
    )
    samples = buffer._get_samples(inds)
    np.testing.assert_allclose(
        buffer.last_r_red_mean,
        buffer.reward_model.support(*buffer.transitions(inds, np.zeros(50, dtype=int))).mean(),
        rtol=1e-5,
    )
    assert samples.rewards.shape == (50, 1)


def _off_policy_algorithms():
    import sb3_contrib

    algorithms = [SAC, sb3_contrib.TQC]
    crossq = getattr(sb3_contrib, "CrossQ", None)  # sb3-contrib >= 2.6: CI's newest stage
    algorithms += [crossq] if crossq is not None else []
    try:  # SBX, SB3's algorithms in JAX: CI's newest stage
        import sbx
    except ImportError:
        return algorithms
    return [*algorithms, sbx.SAC, sbx.TQC, sbx.CrossQ]


@pytest.mark.parametrize("algo", _off_policy_algorithms(), ids=lambda algo: f"{algo.__module__.split('.')[0]}.{algo.__name__}")
def test_every_batch_an_algorithm_trains_on_holds_the_learned_reward(algo, pendulum_demos):
    """
    SB3's, sb3-contrib's and SBX's off-policy algorithms sample through the buffer: their updates
    see the reward model's rewards, not the env's.
    """
    from sb3_sail import SAILReplayCallback

    env = gym.make("Pendulum-v1")
    reward = SAILReward(env.observation_space, env.action_space, pendulum_demos, "sail-b", red_kwargs=FAST_RED, seed=0)
    model = algo("MlpPolicy", env, learning_starts=100, batch_size=64, seed=0, replay_buffer_class=SAILReplayBuffer)
    buffer, checked = model.replay_buffer, []
    sample = buffer.sample

    def checked_sample(batch_size, env=None):
        batch = sample(batch_size, env)
        obs, acts = batch.observations.numpy(), buffer.env_actions(batch.actions.numpy())
        np.testing.assert_allclose(batch.rewards.numpy().ravel(), reward(obs, acts), rtol=1e-5, atol=1e-6)
        checked.append(batch_size)
        return batch

    buffer.sample = checked_sample
    model.learn(200, callback=SAILReplayCallback(reward, batch_size=32))
    assert len(checked) == 100 and reward.n_disc_updates == 100  # every gradient step after learning_starts
