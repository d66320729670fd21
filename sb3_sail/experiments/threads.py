"""How many threads torch uses while a run trains."""

from __future__ import annotations

import contextlib
from collections.abc import Iterator

import torch as th

__all__ = ["DEFAULT_THREADS", "torch_threads"]

#: The training entry points' default: the networks are small, so more threads gain nothing
#: alone, and runs side by side that each take every core slow each other down many times over.
DEFAULT_THREADS = 1


@contextlib.contextmanager
def torch_threads(n: int | None) -> Iterator[None]:
    """
    Use ``n`` torch threads inside the block, then restore the previous number.

    :param n: threads; ``None`` or 0 leaves torch's setting (by default, one per core) as it is
    """
    if n is not None and n < 0:
        raise ValueError(f"threads must be >= 0 (0: torch's default), got {n}.")
    if not n:
        yield
        return
    before = th.get_num_threads()
    th.set_num_threads(n)
    try:
        yield
    finally:
        th.set_num_threads(before)
