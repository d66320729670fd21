"""
The demonstrations shipped with the package (``sb3_sail/data/demos/<name>.npz``): the paper's
tasks, recorded from the experts of ``examples/experts/`` (see ``docs/experts.md``). Load one with
``load_demos("shipped:Hopper-v4")``, from any directory. A task may have more than one set,
in a folder named after it: ``"shipped:Hopper-v4/b"`` is ``demos/Hopper-v4/b.npz``.
"""

from __future__ import annotations

from importlib import resources
from pathlib import Path

__all__ = ["SHIPPED_PREFIX", "shipped_demos", "shipped_names"]

#: ``load_demos("shipped:<name>")`` loads a shipped file
SHIPPED_PREFIX = "shipped:"


def shipped_names() -> list[str]:
    """:return: the names of the shipped demonstrations, e.g. ``"Hopper-v4"``, ``"Hopper-v4/b"``, ``"LunarLander"``"""
    folder = resources.files(__name__) / "demos"
    names = []
    for entry in folder.iterdir():
        if entry.name.endswith(".npz"):
            names.append(entry.name[: -len(".npz")])
        elif entry.is_dir():
            names += [f"{entry.name}/{inner.name[: -len('.npz')]}" for inner in entry.iterdir() if inner.name.endswith(".npz")]
    return sorted(names)


def shipped_demos(name: str) -> Path:
    """
    :param name: a name of :func:`shipped_names`, or ``"shipped:<name>"``
    :return: the path of the shipped file
    """
    name = name.removeprefix(SHIPPED_PREFIX)
    path = Path(str(resources.files(__name__) / "demos" / f"{name}.npz"))
    if not path.is_file():
        raise FileNotFoundError(f"No shipped demonstrations {name!r}; shipped: {', '.join(shipped_names())}.")
    return path
