"""
The benchmark's Ray backend: each run a Ray task that asks for its CPUs as a resource, on a
local Ray or on a cluster (``ray start --head`` on one node, ``ray start --address ...`` on the others).

The nodes share the benchmark folder, at the same path (NFS, a cluster's scratch filesystem):
a run reads its spec and demonstrations and writes its checkpoints, ``progress.json`` and
``result.json`` there, so a run resumed on another node finds its checkpoint, and the driver
and ``sb3-sail status`` see every node's runs. Each task checks first that it sees the folder
the driver wrote, and fails with a message saying so if it does not.
"""

from __future__ import annotations

import socket
from collections.abc import Callable, Iterator, Sequence
from pathlib import Path
from typing import Any

from sb3_sail.experiments.checkpoint import read_json

__all__ = ["DRIVER", "import_ray", "run_on_ray"]

#: Written by the driver in the benchmark folder: which driver runs the grid (its token, host).
DRIVER = "driver.json"


def import_ray() -> Any:
    """:return: the ``ray`` module; an ``ImportError`` naming the extra to install without it"""
    try:
        import ray
    except ImportError as error:
        raise ImportError('The ray backend needs Ray: pip install "sb3-sail[ray]"') from error
    return ray


def check_address(address: str, timeout_s: float = 5.0) -> None:
    """
    Refuse a ``HOST:PORT`` where nothing listens, before a benchmark writes anything (``auto``
    and other forms are left to Ray).

    :raises ConnectionError: saying that no Ray cluster answered there
    """
    host, _, port = address.rpartition(":")
    if not host or not port.isdigit():
        return
    try:
        socket.create_connection((host, int(port)), timeout=timeout_s).close()
    except OSError as error:
        raise ConnectionError(
            f"No Ray cluster answered at {address} ({error.strerror or error}): start one there (`ray start --head`) "
            "or give another --address."
        ) from None


def _run_on_node(run_one: Callable[..., Any], job: tuple[Any, ...], root: str, token: str) -> Any:
    """``run_one(*job)`` in a Ray worker, once it has checked that it sees the driver's benchmark folder."""
    driver = Path(root) / DRIVER
    seen = read_json(driver).get("token") if driver.exists() else None
    if seen != token:
        raise FileNotFoundError(
            f"{root} on node {socket.gethostname()} is not the driver's benchmark folder ({DRIVER} "
            f"{'missing' if seen is None else 'of another driver'}): the nodes must share it at the same path."
        )
    return run_one(*job)


def run_on_ray(
    run_one: Callable[..., Any],
    jobs: Sequence[tuple[Any, ...]],
    names: Sequence[str],
    root: Path,
    token: str,
    address: str | None,
    cpus_per_run: int,
    local_cpus: int,
    poll_s: float,
) -> Iterator[tuple[str, Any] | None]:
    """
    Submit each job of :func:`~sb3_sail.experiments.benchmark.run_benchmark` as a Ray task.

    :param run_one: runs one job (a module-level function: Ray's workers import it by name)
    :param jobs: the arguments of ``run_one``, one tuple per run
    :param names: the run of each job
    :param root: the benchmark folder
    :param token: the driver's token in ``root / DRIVER``
    :param address: the cluster to join (``ray.init(address=...)``); ``None``: the Ray this
        process already joined, else a new local one with ``local_cpus`` CPUs
    :param cpus_per_run: CPUs each task asks for
    :param local_cpus: CPUs of a new local Ray
    :param poll_s: longest wait without a finished run
    :return: yields ``(name, outcome or exception)`` per finished run, ``None`` after ``poll_s``
        without one
    """
    ray = import_ray()
    started_here = not ray.is_initialized()
    if started_here:
        kwargs: dict[str, Any] = {"address": address} if address else {"num_cpus": local_cpus}
        try:
            ray.init(include_dashboard=False, log_to_driver=False, **kwargs)
        except Exception as error:
            if not address:
                raise
            # Ray's own message (about tokens, say) misleads when nothing listens at the address
            raise ConnectionError(
                f"No Ray cluster answered at {address}: start one there (`ray start --head`) or give another "
                f"--address (Ray said {type(error).__name__})."
            ) from error
    try:
        task = ray.remote(_run_on_node).options(num_cpus=cpus_per_run, max_retries=0)
        pending = {task.remote(run_one, job, str(root), token): name for job, name in zip(jobs, names, strict=True)}
        while pending:
            ready, _ = ray.wait(list(pending), num_returns=1, timeout=poll_s)
            if not ready:
                yield None
            for ref in ready:
                name = pending.pop(ref)
                try:
                    yield name, ray.get(ref)
                except Exception as error:  # the task raised, or its worker or node died
                    yield name, error
    finally:
        if started_here:
            ray.shutdown()
