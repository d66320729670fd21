"""The lock of a run folder: one process trains a run at a time; a killed one frees it."""

from __future__ import annotations

import json
import os
import socket
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

try:
    import fcntl
except ImportError:  # Windows: runs are not locked
    fcntl = None  # type: ignore[assignment]

__all__ = ["LOCK", "RunFolderLocked", "lock_holder", "run_folder_lock"]

#: the lock file of a run folder, holding the pid and host of the process that trains the run
LOCK = "lock"


class RunFolderLocked(ValueError):
    """Another process trains the run in this folder."""


def _holder_text() -> str:
    return json.dumps({"pid": os.getpid(), "host": socket.gethostname()})


def _read_holder(path: Path) -> dict[str, Any]:
    try:
        holder = json.loads(path.read_text() or "{}")
    except (OSError, ValueError):
        return {}
    return holder if isinstance(holder, dict) else {}


def lock_holder(folder: str | Path) -> dict[str, Any] | None:
    """:return: ``{"pid": ..., "host": ...}`` of the process training the run in ``folder``; ``None`` if none is"""
    path = Path(folder) / LOCK
    if fcntl is None or not path.is_file():
        return None
    try:
        with open(path) as file:
            try:
                fcntl.flock(file, fcntl.LOCK_SH | fcntl.LOCK_NB)
            except BlockingIOError:
                return _read_holder(path)
            fcntl.flock(file, fcntl.LOCK_UN)
    except FileNotFoundError:
        return None
    return None  # a file no process holds: left by a killed run


@contextmanager
def run_folder_lock(folder: str | Path) -> Iterator[None]:
    """
    Hold ``folder``'s lock while the block runs. The operating system frees it when the process
    ends, however it ends, so a killed run never keeps a folder locked.

    :param folder: a run folder (created if missing)
    :raises RunFolderLocked: naming the pid and host of the process that holds it
    """
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    if fcntl is None:
        yield
        return
    path = folder / LOCK
    while True:
        file = open(path, "a+")
        try:
            fcntl.flock(file, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            file.close()
            holder = _read_holder(path)
            who = f"process {holder.get('pid', '?')} on {holder.get('host', '?')}" if holder else "another process"
            raise RunFolderLocked(
                f"{folder} is in use: {who} is training this run (lock file {path}); wait for it, or stop it first."
            ) from None
        # a holder that finished between our open and our lock has removed the file: lock the new one
        try:
            same = os.path.samestat(os.fstat(file.fileno()), os.stat(path))
        except FileNotFoundError:
            same = False
        if same:
            break
        file.close()
    try:
        file.seek(0)
        file.truncate()
        file.write(_holder_text())
        file.flush()
        yield
    finally:
        path.unlink(missing_ok=True)
        file.close()
