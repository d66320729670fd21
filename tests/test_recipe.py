import pytest
from gymnasium import spaces

from sb3_sail import Recipe
from sb3_sail.recipe import is_lunar_lander, is_mujoco_task


def test_the_recipe_on_the_mujoco_tasks_is_the_full_one():
    assert Recipe.for_task("Hopper-v4", "sail-b") == Recipe()
    assert Recipe().clone_steps > 0 and Recipe().pull_steps > 0 and Recipe().pull_fade > 0
    assert Recipe.for_task("Walker2d-v5", "sail-b") == Recipe()  # a -v5 id, registered or not
    assert Recipe.for_task("Hopper-v4", "red").sampled_actions and Recipe.for_task("Hopper-v4", "sail").sampled_actions


def test_what_does_not_apply_is_turned_off():
    gail = Recipe.for_task("Hopper-v4", "gail")
    assert gail.clone_steps and gail.pull_steps and not gail.sampled_actions  # no support term
    off_policy = Recipe.for_task("Hopper-v4", "sail-b", on_policy=False)
    assert (off_policy.clone_steps, off_policy.pull_steps, off_policy.pull_fade, off_policy.sampled_actions) == (
        0,
        0,
        0,
        False,
    )
    bc = Recipe.for_task("Hopper-v4", "bc")
    assert bc.clone_steps == 0 and bc.pull_steps == 0  # BC is cloning itself
    lander = Recipe.for_task("LunarLander-v2", "sail-b", action_space=spaces.Discrete(4))
    assert lander.clone_steps and lander.pull_steps and not lander.pull_fade and not lander.sampled_actions
    assert not Recipe.for_task("Hopper-v4", "sail-b", action_space=spaces.Discrete(3)).sampled_actions


@pytest.mark.parametrize("task", ["Pendulum-v1", "CartPole-v1", "NoSuchTask-v0", None])
def test_a_task_it_does_not_know_gets_the_reward_alone(task):
    recipe = Recipe.for_task(task, "sail-b")
    assert (recipe.clone_steps, recipe.pull_steps, recipe.sampled_actions) == (0, 0, False)


def test_tasks_are_told_apart_by_where_gymnasium_registers_them():
    assert is_mujoco_task("Ant-v4") and not is_mujoco_task("Pendulum-v1") and not is_mujoco_task(None)
    assert is_lunar_lander("LunarLander") and is_lunar_lander("LunarLander-v2") and not is_lunar_lander("Hopper-v4")


@pytest.mark.parametrize(
    "bad", [{"clone_steps": -1}, {"pull_steps": 2.5}, {"pull_fade": True}, {"sampled_actions": 1}, {"expert_actions": "x"}]
)
def test_bad_settings_are_refused(bad):
    with pytest.raises(ValueError, match=next(iter(bad))):
        Recipe(**bad)


def test_the_off_policy_reward_gets_dacs_settings_under_the_users():
    from sb3_sail.recipe import OFF_POLICY_GRAD_PENALTY, replay_reward_kwargs

    assert replay_reward_kwargs("sail-b", {"disc_kwargs": {"learning_rate": 1e-4}}) == {
        "absorbing_pairs": "once",
        "disc_kwargs": {"grad_penalty": OFF_POLICY_GRAD_PENALTY, "learning_rate": 1e-4},
    }
    mine = {"absorbing_pairs": "time-limit", "disc_kwargs": {"grad_penalty": 0.0}}
    assert replay_reward_kwargs("gail", mine) == mine
    assert replay_reward_kwargs("red", {"red_kwargs": {}}) == {"absorbing_pairs": "once", "red_kwargs": {}}  # no penalty
