"""Refusing keyword arguments a class would not take, before anything is built or written."""

from __future__ import annotations

import inspect
from collections.abc import Mapping
from typing import Any

__all__ = ["check_keywords"]

# the arguments a caller fills in itself, never a user's keyword argument
_POSITIONAL = ("self", "input_dim", "obs_dim", "act_dim", "policy", "env")


def check_keywords(where: str, kwargs: Any, target: type) -> None:
    """
    :param where: what the keyword arguments are called where the user gave them, e.g. ``"disc_kwargs"``
    :param kwargs: the keyword arguments (a mapping)
    :param target: the class they are for
    :raises ValueError: ``kwargs`` is not a mapping, or has a key ``target`` does not take, naming those it takes
    """
    if not isinstance(kwargs, Mapping):
        raise ValueError(f"{where} must be a mapping, got {kwargs!r}.")
    parameters = inspect.signature(target).parameters  # the constructor's, without self
    if any(p.kind is inspect.Parameter.VAR_KEYWORD for p in parameters.values()):
        return
    known = [p for p in parameters if p not in _POSITIONAL]
    unknown = sorted(str(key) for key in kwargs if key not in known)
    if unknown:
        one_key = any(":" in key for key in unknown)
        hint = " (YAML reads key:value without a space as one key: write key: value)" if one_key else ""
        raise ValueError(
            f"{where}: {target.__name__} takes no argument {', '.join(map(repr, unknown))}{hint}; it takes {', '.join(known)}."
        )
