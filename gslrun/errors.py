"""The project's errors, one class per phase.

Only the CLI catches :class:`GslrunError`; it prints the message and exits
with the error's ``exit_code``. Library code raises, never prints.
"""

from __future__ import annotations

from pathlib import Path


class GslrunError(Exception):
    """Base of every error the project raises on purpose."""

    exit_code = 1


class ConfigError(GslrunError):
    """Bad input: a study, material or option. The message names the field or file."""

    exit_code = 2


class LaunchError(GslrunError):
    """The solver (or MPI, or stdbuf) could not be started."""

    exit_code = 3


class SolverError(GslrunError):
    """LIGGGHTS ran but failed. Carries the case folder, the solver's return code and the log's tail."""

    exit_code = 4

    def __init__(
        self,
        message: str,
        folder: Path | None = None,
        returncode: int | None = None,
        log_tail: str = "",
    ) -> None:
        self.message = message
        self.folder = Path(folder) if folder is not None else None
        self.returncode = returncode  # the solver's; ``exit_code`` is gslrun's own, for the CLI
        self.log_tail = log_tail
        super().__init__(str(self))

    def __str__(self) -> str:
        parts = [self.message]
        if self.folder is not None:
            parts.append(f"case folder: {self.folder}")
        if self.returncode is not None:
            parts.append(f"solver return code: {self.returncode}")
        if self.log_tail:
            tail = "\n".join("    " + line for line in self.log_tail.splitlines())
            parts.append("log tail:\n" + tail)
        return "\n".join(parts)


class SolverTimeout(SolverError):
    """The run exceeded its wall-time limit and was killed."""


class SolverBlowUp(SolverError):
    """The run went unphysical; ``kind`` says how.

    Kinds: ``lost_grains``, ``energy``, ``wheel_left_bed``, ``nan``.
    """

    KINDS = ("lost_grains", "energy", "wheel_left_bed", "nan")

    def __init__(self, kind: str, message: str, **kwargs) -> None:
        if kind not in self.KINDS:
            raise ValueError(f"unknown blow-up kind {kind!r}")
        self.kind = kind
        super().__init__(f"blow-up ({kind}): {message}", **kwargs)


class Interrupted(GslrunError):
    """A run was stopped by a signal to gslrun (Ctrl-C, SIGTERM), not by its own failure."""

    exit_code = 130

    def __init__(self, message: str, folder: Path | None = None) -> None:
        self.folder = Path(folder) if folder is not None else None
        super().__init__(message + (f" (case folder: {self.folder})" if self.folder else ""))


class ParseError(GslrunError):
    """Solver output could not be read into a result."""

    exit_code = 5
