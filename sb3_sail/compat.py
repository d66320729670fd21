"""Differences between the gymnasium releases sb3-sail supports, handled in one place."""

from __future__ import annotations

import re

import gymnasium as gym

__all__ = ["lunar_lander_id", "resolve_env_id"]

_VERSION = re.compile(r"^(?P<name>.+?)(-v(?P<version>\d+))?$")


def _registered_versions(name: str) -> list[int]:
    versions = []
    for env_id in gym.envs.registry:
        match = _VERSION.match(env_id)
        if match and match["name"] == name and match["version"] is not None:
            versions.append(int(match["version"]))
    return sorted(versions)


def resolve_env_id(env_id: str) -> str:
    """
    Map an environment id to the one this gymnasium registers.

    ``LunarLander-v2`` (gymnasium 0.29) became ``LunarLander-v3`` (gymnasium 1.x) with the
    same dynamics; an id without a version (``"LunarLander"``) takes the newest registered one.
    An id that is registered as given is returned unchanged.

    :param env_id: an id such as ``"LunarLander-v2"``, ``"LunarLander"`` or ``"Hopper-v4"``
    :return: an id that ``gymnasium.make`` accepts
    """
    if env_id in gym.envs.registry:
        return env_id
    match = _VERSION.match(env_id)
    assert match is not None
    name = match["name"]
    versions = _registered_versions(name)
    if not versions:
        raise gym.error.NameNotFound(f"No environment named {name!r} is registered (asked for {env_id!r}).")
    if match["version"] is None:
        return f"{name}-v{versions[-1]}"
    # Only the LunarLander renaming is a pure rename; other versions change dynamics.
    if name in ("LunarLander", "LunarLanderContinuous") and {2, 3} & set(versions):
        return f"{name}-v{max({2, 3} & set(versions))}"
    raise gym.error.VersionNotFound(
        f"{env_id!r} is not registered in gymnasium {gym.__version__}; registered versions: "
        + ", ".join(f"{name}-v{v}" for v in versions)
    )


def lunar_lander_id() -> str:
    """:return: the LunarLander id of the installed gymnasium (``-v2`` or ``-v3``)"""
    return resolve_env_id("LunarLander")
