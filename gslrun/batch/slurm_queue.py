"""What Slurm says about jobs: their states (squeue, scontrol) and cancelling them (scancel).

submitit follows job states through ``sacct``, which needs Slurm's
accounting database; many small clusters (and the test cluster of
``tests/slurm/start.sh``) have none. ``squeue`` answers everywhere: it
lists a job while it is queued or running and, for ``MinJobAge`` seconds
(300 by default) after it ended, with its final state. A job it no longer
knows has ended; the case store then says how.
"""

from __future__ import annotations

import logging
import shutil
import subprocess
from dataclasses import dataclass

from ..errors import LaunchError

log = logging.getLogger(__name__)

#: States of a job that has not ended yet (``COMPLETING``: its processes are exiting).
ALIVE = {
    "PENDING",
    "CONFIGURING",
    "RUNNING",
    "COMPLETING",
    "REQUEUED",
    "REQUEUE_FED",
    "REQUEUE_HOLD",
    "RESIZING",
    "SUSPENDED",
    "STOPPED",
    "SIGNALING",
    "STAGE_OUT",
    "RESV_DEL_HOLD",
}
#: Our name for a job squeue no longer lists.
GONE = "ENDED"
TIMEOUT_S = 60


@dataclass(frozen=True)
class JobInfo:
    state: str  # squeue's state (PENDING, RUNNING, COMPLETED, FAILED, CANCELLED, TIMEOUT...) or GONE
    reason: str = ""  # why it waits or why it ended (Resources, Dependency, NonZeroExitCode...)

    @property
    def alive(self) -> bool:
        return self.state in ALIVE

    @property
    def running(self) -> bool:
        return self.state in ("RUNNING", "COMPLETING")

    def describe(self) -> str:
        reason = "" if self.reason in ("", "None", "(null)") else f" ({self.reason})"
        return f"{self.state}{reason}"


def command(name: str) -> str:
    path = shutil.which(name)
    if path is None:
        raise LaunchError(
            f"{name} not found on PATH: the Slurm executor needs Slurm's client commands "
            "(Debian: apt-get install --no-install-recommends slurm-client)"
        )
    return path


def states(job_ids: list[str]) -> dict[str, JobInfo]:
    """The state of each job in ``job_ids``; a job squeue does not know is GONE.

    Raises :class:`LaunchError` when squeue itself fails (the controller
    does not answer), so a caller can retry rather than take every job for
    ended.
    """
    ids = sorted(set(job_ids), key=lambda j: (len(j), j))
    if not ids:
        return {}
    found: dict[str, JobInfo] = {}
    # in slices: a command line of thousands of ids is refused by some shells and by Slurm
    for start in range(0, len(ids), 500):
        part = ids[start : start + 500]
        out = _run(
            [command("squeue"), "--noheader", "--states=all", "--jobs", ",".join(part), "--format=%i|%T|%r"],
            allow_invalid=True,
        )
        for line in out.splitlines():
            fields = line.strip().split("|")
            if len(fields) >= 3 and fields[0] in part:
                found[fields[0]] = JobInfo(fields[1], fields[2])
    return {job: found.get(job, JobInfo(GONE)) for job in ids}


def cancel(job_ids: list[str]) -> None:
    """scancel these jobs (those that ended already are ignored by Slurm)."""
    ids = sorted(set(job_ids))
    for start in range(0, len(ids), 500):
        _run([command("scancel"), *ids[start : start + 500]], allow_invalid=True)


def _run(cmd: list[str], allow_invalid: bool = False) -> str:
    try:
        done = subprocess.run(cmd, capture_output=True, text=True, timeout=TIMEOUT_S, stdin=subprocess.DEVNULL)
    except (OSError, subprocess.TimeoutExpired) as err:
        raise LaunchError(f"`{' '.join(cmd[:2])} ...` failed: {err}") from err
    if done.returncode != 0:
        message = (done.stderr or done.stdout).strip()
        # one id Slurm has forgotten makes squeue/scancel fail although the others answered
        if allow_invalid and "Invalid job id" in message:
            return done.stdout
        raise LaunchError(f"`{' '.join(cmd[:2])} ...` exited with {done.returncode}: {message}")
    return done.stdout
