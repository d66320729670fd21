import os
import socket
import subprocess
import sys

import pytest

from sb3_sail.experiments.lock import RunFolderLocked, lock_holder, run_folder_lock


def test_one_holder_at_a_time_named_by_pid_and_host(tmp_path):
    run = tmp_path / "run"
    with run_folder_lock(run):
        assert lock_holder(run) == {"pid": os.getpid(), "host": socket.gethostname()}
        with pytest.raises(RunFolderLocked, match=f"process {os.getpid()} on {socket.gethostname()}"):
            with run_folder_lock(run):
                pass
    assert lock_holder(run) is None and not (run / "lock").exists()
    with run_folder_lock(run):  # free again
        pass


def test_a_killed_holder_frees_the_folder(tmp_path):
    run = tmp_path / "run"
    code = (
        "from sb3_sail.experiments.lock import run_folder_lock\n"
        f"with run_folder_lock({str(run)!r}):\n    print('held', flush=True)\n    input()\n"
    )
    holder = subprocess.Popen([sys.executable, "-c", code], stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True)
    try:
        assert holder.stdout.readline().strip() == "held"
        assert lock_holder(run)["pid"] == holder.pid
        with pytest.raises(RunFolderLocked, match=f"process {holder.pid}"):
            with run_folder_lock(run):
                pass
    finally:
        holder.kill()
        holder.wait()
    assert (run / "lock").exists() and lock_holder(run) is None  # the file stays, no process holds it
    with run_folder_lock(run):
        pass
