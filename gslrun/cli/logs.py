"""The library's log records as lines on stderr: warnings always, progress as the command's verbosity says."""

from __future__ import annotations

import logging
import sys

#: Loggers whose INFO records are progress a person wants by default (a bed settle begins and ends).
PROGRESS_LOGGERS = ("gslrun.batch.bedcache",)


def log_warnings(verbosity: int = 0) -> None:
    """The library's warnings (a damaged bed settled again, a lock taken over) as lines on stderr.

    ``verbosity`` -1 (--quiet): warnings only; 0: and the progress loggers' INFO (a bed settle
    begins and ends); 1 (--verbose): and every INFO record of gslrun.
    """
    root = logging.getLogger("gslrun")
    handler = next((h for h in root.handlers if isinstance(h, _StderrLines)), None)
    if handler is None:
        handler = _StderrLines()
        root.addHandler(handler)
    handler.verbosity = verbosity
    if verbosity >= 0 and root.getEffectiveLevel() > logging.INFO:
        root.setLevel(logging.INFO)


class _StderrLines(logging.Handler):
    """``warning: message`` lines on whatever sys.stderr is when a record comes (INFO as :func:`log_warnings` says).

    Not errors: a failed run is reported by the command itself, once.
    """

    def __init__(self) -> None:
        super().__init__(logging.INFO)
        self.verbosity = 0

    def emit(self, record) -> None:
        if record.levelno >= logging.ERROR:
            return  # errors reach the user through the command's own report
        if record.levelno < logging.WARNING:
            wanted = self.verbosity >= 1 or (self.verbosity == 0 and record.name in PROGRESS_LOGGERS)
            if not wanted:
                return
        try:
            prefix = f"{record.levelname.lower()}: " if record.levelno >= logging.WARNING else ""
            sys.stderr.write(f"{prefix}{record.getMessage()}\n")
            sys.stderr.flush()
        except Exception:  # noqa: BLE001 - logging must not break a sweep
            self.handleError(record)
