"""The LunarLander variants terminate exactly when their definitions say (scripted episodes)."""

import gymnasium as gym
import pytest

pytest.importorskip("Box2D")

import numpy as np

from sb3_sail.demos.rollouts import lunar_lander_heuristic
from sb3_sail.experiments.lunar_lander import VARIANTS, CrashFlag, GoalTerminal, NoTerminal, add_crash_flag, variant_id


def play(variant: str, policy, seed: int) -> dict:
    env = gym.make(variant_id(variant))
    obs, _ = env.reset(seed=seed)
    env_end = None  # the step at which gymnasium's own LunarLander would have terminated
    for t in range(1, 2000):
        obs, _, terminated, truncated, info = env.step(policy(obs))
        if info.get("env_terminated") and env_end is None:
            env_end = t
        if terminated or truncated:
            return {
                "steps": t,
                "terminated": terminated,
                "x": float(obs[0]),
                "env_end": env_end,
                "game_over": env.unwrapped.game_over,
            }
    raise AssertionError("no end")


def crash(obs):
    return 0  # no engine: the lander falls onto its body


class FlyOut:
    """Main engine twice, then the left engine, again and again: off to the right of the view."""

    def __init__(self) -> None:
        self.t = 0

    def __call__(self, obs) -> int:
        self.t += 1
        return 3 if self.t % 3 == 1 else 2


def heuristic():
    return lunar_lander_heuristic(gym.make(variant_id("default")))


def test_crash():
    default = play("default", crash, 0)
    assert default["terminated"] and default["game_over"] and default["steps"] < 100
    for variant in ("no-terminal", "goal-terminal"):
        other = play(variant, crash, 0)
        assert (other["steps"], other["terminated"]) == (1000, False)  # the episode runs to the time limit
        assert other["env_end"] == default["steps"]  # where gymnasium would have ended it


def test_flying_out_of_view():
    default = play("default", FlyOut(), 0)
    assert default["terminated"] and not default["game_over"] and default["x"] >= 1.0
    assert (play("goal-terminal", FlyOut(), 0)["steps"], play("no-terminal", FlyOut(), 0)["steps"]) == (1000, 1000)


def test_landing_at_the_goal():
    # seed 1: the heuristic comes to rest between the flags
    default = play("default", heuristic(), 1)
    goal = play("goal-terminal", heuristic(), 1)
    assert default["terminated"] and goal["terminated"] and goal["steps"] == default["steps"] < 1000
    assert play("no-terminal", heuristic(), 1)["steps"] == 1000


def test_coming_to_rest_outside_the_flags_is_not_the_goal():
    # seed 8: the heuristic comes to rest, which ends gymnasium's episode, but right of the flags
    default = play("default", heuristic(), 8)
    goal = play("goal-terminal", heuristic(), 8)
    assert default["terminated"] and not default["game_over"] and 0.2 < default["x"] < 1
    assert (goal["steps"], goal["terminated"], goal["env_end"]) == (1000, False, default["steps"])


def test_wrappers_and_ids():
    assert VARIANTS == ("default", "no-terminal", "goal-terminal")
    for variant, wrapper in (("no-terminal", NoTerminal), ("goal-terminal", GoalTerminal)):
        env = gym.make(variant_id(variant))
        assert env.spec.max_episode_steps == 1000 and any(isinstance(w, wrapper) for w in _chain(env))
    with pytest.raises(ValueError, match="Unknown LunarLander variant 'hover'"):
        variant_id("hover")


def _chain(env):
    while isinstance(env, gym.Wrapper):
        yield env
        env = env.env


def test_crash_flag_tells_a_crash_from_a_landing():
    env = CrashFlag(gym.make(variant_id("no-terminal")))
    assert env.observation_space.shape == (9,) and (env.observation_space.low[-1], env.observation_space.high[-1]) == (
        0.0,
        1.0,
    )
    crash_at = play("default", crash, 0)["steps"]
    obs, _ = env.reset(seed=0)
    flags = [obs[-1]]
    for _ in range(1000):
        obs, _, terminated, truncated, _ = env.step(0)
        assert obs.shape == (9,) and obs.dtype == np.float32  # (gymnasium leaves its own bounds after a crash)
        flags.append(obs[-1])
        if terminated or truncated:
            break
    # 0 until the step that crashed, 1 from there to the time limit, though the lander lies still
    assert (
        len(flags) == 1001
        and flags.index(1.0) == crash_at
        and set(flags[:crash_at]) == {0.0}
        and set(flags[crash_at:]) == {1.0}
    )

    landing = CrashFlag(gym.make(variant_id("goal-terminal")))
    policy, (obs, _) = heuristic(), landing.reset(seed=1)
    while True:  # seed 1: the heuristic lands between the flags
        assert obs[-1] == 0.0
        obs, _, terminated, truncated, _ = landing.step(policy(obs[:-1]))
        if terminated or truncated:
            break
    assert terminated and obs[-1] == 0.0


def test_crash_flag_is_lunar_landers():
    with pytest.raises(ValueError, match="CrashFlag is for LunarLander"):
        CrashFlag(gym.make("CartPole-v1"))


def test_demonstrations_get_a_zero_crash_flag(lunar_demos):
    flagged = add_crash_flag(lunar_demos)
    assert flagged.obs.shape == (len(lunar_demos), 9) and not flagged.obs[:, -1].any()
    np.testing.assert_array_equal(flagged.obs[:, :8], lunar_demos.obs)
    np.testing.assert_array_equal(flagged.acts, lunar_demos.acts)
    np.testing.assert_array_equal(flagged.lengths, lunar_demos.lengths)
    assert flagged.validate(
        CrashFlag(gym.make(variant_id("default"))).observation_space, gym.make(variant_id("default")).action_space
    )
