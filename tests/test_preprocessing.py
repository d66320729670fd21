import numpy as np
import pytest
from gymnasium import spaces

from sb3_sail.rewards.preprocessing import (
    action_dim,
    check_spaces,
    pair_features,
    preprocess_actions,
)


def test_box_actions_are_clipped_to_bounds():
    space = spaces.Box(-1.0, 1.0, shape=(2,))
    out = preprocess_actions(space, np.array([[3.0, -0.5], [-7.0, 0.25]]))
    np.testing.assert_array_equal(out, [[1.0, -0.5], [-1.0, 0.25]])
    assert out.dtype == np.float32


def test_discrete_actions_are_one_hot_with_start():
    space = spaces.Discrete(3, start=1)
    out = preprocess_actions(space, np.array([[1], [3], [2]]))
    np.testing.assert_array_equal(out, np.eye(3)[[0, 2, 1]])
    assert action_dim(space) == 3


def test_pairs_are_flattened_and_lengths_checked():
    obs_space, act_space = spaces.Box(-1, 1, shape=(2, 3)), spaces.Discrete(2)
    o, a = pair_features(obs_space, act_space, np.zeros((4, 2, 3)), np.zeros(4, dtype=int))
    assert o.shape == (4, 6) and a.shape == (4, 2)
    with pytest.raises(ValueError, match="4 observations but 3 actions"):
        pair_features(obs_space, act_space, np.zeros((4, 2, 3)), np.zeros(3, dtype=int))


def test_unsupported_spaces_are_refused():
    with pytest.raises(TypeError, match="Box observation"):
        check_spaces(spaces.Discrete(3), spaces.Discrete(2))
    with pytest.raises(TypeError, match="Box or Discrete action"):
        check_spaces(spaces.Box(-1, 1, (2,)), spaces.MultiDiscrete([2, 2]))
