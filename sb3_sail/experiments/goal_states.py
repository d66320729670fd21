"""
The learned reward at LunarLander's goal states (the paper's Fig. 3b): does a reward make
"no-op" the best action once the lander is down?

Goal states are the expert's states with both legs touching the ground (observation features
6 and 7) where the expert's action was no-op (action 0). For each action, the average learned
reward over those states shows how the reward shapes the end of an episode: a reward that
prefers no-op there teaches the agent to land and stop rather than hover.
"""

from __future__ import annotations

import numpy as np
from gymnasium import spaces

from sb3_sail.demos.demonstrations import Demonstrations
from sb3_sail.rewards.model import SAILReward

__all__ = ["LUNAR_LANDER_ACTIONS", "goal_state_rewards", "select_goal_states"]

LUNAR_LANDER_ACTIONS = ("no-op", "left engine", "main engine", "right engine")
_LEFT_LEG, _RIGHT_LEG = 6, 7


def select_goal_states(demos: Demonstrations) -> np.ndarray:
    """
    :param demos: LunarLander demonstrations (8 features per observation, Discrete(4) actions)
    :return: indices of the pairs at goal states: both legs on the ground, expert action no-op
    """
    if demos.obs.ndim != 2 or demos.obs.shape[1] < 8:
        raise ValueError(f"Goal states are LunarLander's: need observations of 8 features, got shape {demos.obs.shape[1:]}.")
    obs, acts = demos.obs, np.asarray(demos.acts).reshape(len(demos))
    both_legs = (obs[:, _LEFT_LEG] > 0.5) & (obs[:, _RIGHT_LEG] > 0.5)
    return np.flatnonzero(both_legs & (acts == 0))


def goal_state_rewards(reward_model: SAILReward, demos: Demonstrations) -> np.ndarray:
    """
    :param reward_model: a LunarLander reward model (e.g. the snapshot at a run's best policy)
    :param demos: the expert's demonstrations, where the goal states are found
    :return: the mean learned reward of each action over the goal states, shape ``(n_actions,)``
    """
    index = select_goal_states(demos)
    if len(index) == 0:
        raise ValueError("The demonstrations have no goal state (both legs down, action no-op).")
    obs = demos.obs[index].astype(np.float32)
    # Features the model's observations add to gymnasium's (the crash flag, the absorbing
    # indicator) are 0 at the expert's states, which precede any crash or termination.
    extra = int(np.prod(reward_model.observation_space.shape or ())) - obs.shape[1]
    if extra < 0:
        raise ValueError(
            f"The reward model's observations have {obs.shape[1] + extra} "
            f"features, fewer than the demonstrations' {obs.shape[1]}."
        )
    obs = np.concatenate([obs, np.zeros((len(obs), extra), np.float32)], axis=1)
    assert isinstance(reward_model.action_space, spaces.Discrete)  # select_goal_states checked LunarLander's
    n_actions = int(reward_model.action_space.n)
    return np.array([reward_model(obs, np.full(len(obs), action)).mean() for action in range(n_actions)])
