"""Who a process is, and whether it still lives.

An *owner* record names a process by host, pid and the kernel's start time
of that pid (``/proc/<pid>/stat`` field 22), so a pid the kernel has reused
for another process does not pass for the owner. Twenty lines of /proc
reading; psutil would add a compiled dependency for the same two facts.
"""

from __future__ import annotations

import os
import socket
import sys
import time


def start_ticks(pid: int) -> int | None:
    """Start time of ``pid`` in clock ticks since boot, or None (no /proc, no such pid)."""
    try:
        with open(f"/proc/{pid}/stat", "rb") as handle:
            stat = handle.read().decode(errors="replace")
    except OSError:
        return None
    try:
        return int(stat[stat.rindex(")") + 2 :].split()[19])
    except (ValueError, IndexError):
        return None


def me() -> dict:
    """This process as an owner record."""
    pid = os.getpid()
    return {
        "pid": pid,
        "host": socket.gethostname(),
        "start_ticks": start_ticks(pid),
        "started": time.strftime("%Y-%m-%d %H:%M:%S %Z", time.localtime()),
        "command": " ".join(os.path.basename(a) if i == 0 else a for i, a in enumerate(sys.argv))[:200],
    }


def alive(owner: dict) -> bool:
    """Whether the process of ``owner`` still runs.

    A process on another host cannot be checked from here: it counts as
    alive, so nothing of a live owner elsewhere is ever taken over.
    """
    if owner.get("host") not in (None, socket.gethostname()):
        return True
    try:
        pid = int(owner["pid"])
    except (KeyError, TypeError, ValueError):
        return False
    if pid <= 0:
        return False
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        pass  # exists, another user's
    recorded = owner.get("start_ticks")
    if recorded is not None:
        now = start_ticks(pid)
        if now is not None and now != recorded:
            return False  # the pid was reused
    return True


def describe(owner: dict) -> str:
    return f"pid {owner.get('pid', '?')} on {owner.get('host', '?')}, started {owner.get('started', '?')}" + (
        f" ({owner['command']})" if owner.get("command") else ""
    )


def usable_cpus() -> int:
    """The CPUs this process may run on (its affinity mask: taskset, cgroups' cpusets, Slurm's binding), at least 1."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except (AttributeError, OSError):  # not Linux
        return max(1, os.cpu_count() or 1)


def default_jobs(ranks: int = 1) -> int:
    """Runs at once when none is asked for: the usable CPUs divided by the MPI ranks of each run, at least 1."""
    return max(1, usable_cpus() // max(1, ranks))
