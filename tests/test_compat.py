import gymnasium as gym
import pytest

from sb3_sail import lunar_lander_id, resolve_env_id


def test_registered_id_is_unchanged():
    assert resolve_env_id("CartPole-v1") == "CartPole-v1"


def test_lunar_lander_any_version_resolves_to_the_registered_one():
    registered = lunar_lander_id()
    assert registered in gym.envs.registry
    assert resolve_env_id("LunarLander-v2") == registered
    assert resolve_env_id("LunarLander-v3") == registered


def test_unversioned_takes_newest():
    assert resolve_env_id("CartPole") == "CartPole-v1"


def test_other_versions_are_not_silently_changed():
    with pytest.raises(gym.error.Error, match="CartPole-v0, CartPole-v1"):
        resolve_env_id("CartPole-v7")
    with pytest.raises(gym.error.Error, match="No environment named"):
        resolve_env_id("NoSuchEnv-v0")
