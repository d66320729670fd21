"""
Progress of runs under way, wherever they run: each run writes its step count to
``progress.json`` in its folder every few seconds, and the benchmark's driver and
``sb3-sail status`` read it from there (the run folders are on a filesystem every node shares).
"""

from __future__ import annotations

import os
import socket
import time
from collections.abc import Iterable, Mapping
from pathlib import Path
from typing import Any

from rich.console import Console
from rich.progress import BarColumn, MofNCompleteColumn, Progress, TaskID, TextColumn, TimeElapsedColumn
from stable_baselines3.common.callbacks import BaseCallback

from sb3_sail.experiments.checkpoint import atomic_json, read_json

__all__ = ["PROGRESS", "GridProgress", "ProgressFileCallback", "read_progress"]

PROGRESS = "progress.json"

#: A run whose ``progress.json`` is older than this is no longer under way (its process died).
STALE_S = 120.0


class ProgressFileCallback(BaseCallback):
    """
    Write ``{"num_timesteps", "total_steps", "host", "pid", "updated"}`` to ``folder/progress.json``
    (atomically) at the start of training, every ``every_s`` seconds and at the end.

    :param folder: the run folder
    :param total_steps: the run's step budget
    :param every_s: seconds between writes
    """

    def __init__(self, folder: str | Path, total_steps: int, every_s: float = 5.0) -> None:
        super().__init__()
        self.path, self.total_steps, self.every_s = Path(folder) / PROGRESS, total_steps, every_s
        self._last = 0.0

    def _write(self) -> None:
        atomic_json(
            self.path,
            {
                "num_timesteps": int(self.num_timesteps),
                "total_steps": self.total_steps,
                "host": socket.gethostname(),
                "pid": os.getpid(),
                "updated": time.time(),
            },
        )
        self._last = time.monotonic()

    def _on_training_start(self) -> None:
        self._write()

    def _on_step(self) -> bool:
        if time.monotonic() - self._last >= self.every_s:
            self._write()
        return True

    def _on_training_end(self) -> None:
        self._write()


def read_progress(folder: str | Path, stale_s: float = STALE_S) -> dict[str, Any] | None:
    """
    :param folder: a run folder
    :param stale_s: seconds after which a run that stopped writing counts as no longer running
    :return: its ``progress.json`` with ``age_s`` (seconds since written) and ``running``
        (written less than ``stale_s`` ago); ``None`` if it has none
    """
    path = Path(folder) / PROGRESS
    try:
        data = read_json(path)
    except (FileNotFoundError, ValueError):  # not started, or caught between a write and its rename
        return None
    age = max(0.0, time.time() - float(data["updated"]))
    return {**data, "age_s": age, "running": age < stale_s}


class GridProgress:
    """
    The driver's display: a bar of finished runs, and one bar of steps per run under way (read
    from the runs' ``progress.json``, so it shows runs on any node). Finished runs get a line each.

    :param total: runs in the grid
    :param finished: runs finished before this start
    :param enabled: show the bars (the lines of finished runs are printed either way)
    """

    def __init__(self, total: int, finished: int = 0, enabled: bool = True) -> None:
        self.console = Console()
        self.progress = Progress(
            TextColumn("{task.description}"),
            BarColumn(),
            MofNCompleteColumn(),
            TimeElapsedColumn(),
            console=self.console,
            disable=not enabled,
        )
        self.runs = self.progress.add_task("runs", total=total, completed=finished)
        self._under_way: dict[str, TaskID] = {}

    def __enter__(self) -> GridProgress:
        self.progress.start()
        return self

    def __exit__(self, *exc: object) -> None:
        self.progress.stop()

    def poll(self, folders: Mapping[str, Path]) -> None:
        """Show the step count of each of ``folders`` (run name to folder) that is under way."""
        for name, folder in folders.items():
            state = read_progress(folder)
            if state is None or not state["running"]:
                continue
            label = f"  {name} ({state['host']})"
            if name not in self._under_way:
                self._under_way[name] = self.progress.add_task(label, total=state["total_steps"])
            self.progress.update(self._under_way[name], completed=state["num_timesteps"], description=label)

    def finished(self, name: str, line: str) -> None:
        """Count run ``name`` as finished (done or failed) and print ``line``."""
        task = self._under_way.pop(name, None)
        if task is not None:
            self.progress.remove_task(task)
        self.progress.advance(self.runs)
        self.console.print(line, highlight=False, markup=False, soft_wrap=True)

    def under_way(self) -> Iterable[str]:
        """:return: the names of the runs with a bar of steps"""
        return list(self._under_way)
