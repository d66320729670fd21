import numpy as np
import pytest
from conftest import FAST_RED
from gymnasium import spaces

from sb3_sail import Demonstrations, SAILReward
from sb3_sail.experiments.goal_states import goal_state_rewards, select_goal_states


def fixture_demos() -> Demonstrations:
    obs = np.zeros((6, 8), dtype=np.float32)
    obs[:, 0] = np.arange(6)
    obs[[1, 2, 4, 5], 6] = 1.0  # left leg down
    obs[[2, 3, 4, 5], 7] = 1.0  # right leg down
    acts = np.array([0, 0, 0, 0, 2, 0])
    return Demonstrations.from_arrays(obs, acts, lengths=[6])


def test_goal_states_are_both_legs_down_with_no_op():
    # pair 2: both legs, no-op; pair 4: both legs but main engine; pair 5: both legs, no-op
    assert select_goal_states(fixture_demos()).tolist() == [2, 5]
    with pytest.raises(ValueError, match="8 features"):
        select_goal_states(Demonstrations.from_arrays(np.zeros((3, 4), np.float32), np.zeros(3, np.int64), [3]))


def test_mean_reward_per_action_over_goal_states(lunar_demos):
    space = spaces.Box(-np.inf, np.inf, (8,), np.float32)
    model = SAILReward(space, spaces.Discrete(4), lunar_demos, "sail-b", red_kwargs=FAST_RED, seed=0)
    rewards = goal_state_rewards(model, lunar_demos)
    goal = lunar_demos.obs[select_goal_states(lunar_demos)]
    assert len(goal) > 10 and rewards.shape == (4,)
    assert rewards[2] == pytest.approx(model(goal, np.full(len(goal), 2)).mean())
    # RED alone already favours the expert's action there
    red = SAILReward(space, spaces.Discrete(4), lunar_demos, "red", red_kwargs=FAST_RED, seed=0)
    assert np.argmax(goal_state_rewards(red, lunar_demos)) == 0


def test_goal_states_of_a_model_with_more_features(lunar_demos):
    # a model trained with the crash flag and absorbing states: both are 0 at the expert's goal states
    from sb3_sail.experiments.lunar_lander import add_crash_flag

    flagged = add_crash_flag(lunar_demos)
    space = spaces.Box(-np.inf, np.inf, (10,), np.float32)
    model = SAILReward(
        space, spaces.Discrete(4), flagged, "sail", red_kwargs=FAST_RED, seed=0, absorbing=True, max_episode_steps=1000
    )
    goal = lunar_demos.obs[select_goal_states(lunar_demos)]
    padded = np.concatenate([goal, np.zeros((len(goal), 2), np.float32)], axis=1)
    assert goal_state_rewards(model, lunar_demos)[0] == pytest.approx(model(padded, np.zeros(len(goal), np.int64)).mean())
    with pytest.raises(ValueError, match="fewer than the demonstrations'"):
        goal_state_rewards(
            model,
            Demonstrations.from_arrays(
                np.concatenate([padded, padded[:, :1]], axis=1), np.zeros(len(goal), np.int64), [len(goal)]
            ),
        )
