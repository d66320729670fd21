"""The LunarLander variants terminate exactly when their definitions say (scripted episodes)."""

import gymnasium as gym
import pytest

pytest.importorskip("Box2D")

from sb3_sail.lunar_lander import VARIANTS, GoalTerminal, NoTerminal, variant_id
from sb3_sail.rollouts import lunar_lander_heuristic


def play(variant: str, policy, seed: int) -> dict:
    env = gym.make(variant_id(variant))
    obs, _ = env.reset(seed=seed)
    env_end = None  # the step at which gymnasium's own LunarLander would have terminated
    for t in range(1, 2000):
        obs, _, terminated, truncated, info = env.step(policy(obs))
        if info.get("env_terminated") and env_end is None:
            env_end = t
        if terminated or truncated:
            return {"steps": t, "terminated": terminated, "x": float(obs[0]), "env_end": env_end, "game_over": env.unwrapped.game_over}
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
