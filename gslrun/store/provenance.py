"""Who made a result, and with what: gslrun's version, the LIGGGHTS build, the host, the command line, the time.

:func:`record` is what every run record (``done.json``), bed record
(``bed.json``) and report carries under ``provenance``.

The LIGGGHTS build is not part of any key (stored results keep their keys);
it decides reuse instead. A run or bed recorded with another build than the
one here is refused (:class:`OtherBuild`, naming both builds and what to
do) unless other builds are accepted (``gslrun sweep --accept-build``, or
``GSLRUN_ACCEPT_BUILD=1``); one recorded before gslrun kept the build is
reused as it is. A build is named by the banner line the binary prints
(``LIGGGHTS (Version LIGGGHTS-PUBLIC 3.8.0, compiled 2022-01-26-19:42:32 by
buildd, git commit unknown)``: version, compile time and commit), or, when
it prints none, by the Debian package that owns it.
"""

from __future__ import annotations

import functools
import os
import re
import shlex
import shutil
import socket
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

from .. import __version__
from ..errors import GslrunError

#: Set (to 1) to reuse runs and beds recorded with another LIGGGHTS build.
ACCEPT_ENV = "GSLRUN_ACCEPT_BUILD"
_BANNER = re.compile(r"^LIGGGHTS \(Version[^\n]*\)", re.MULTILINE)


class OtherBuild(GslrunError):
    """Stored results were made with another LIGGGHTS build than the one here."""

    exit_code = 8


def solver_build(binary: str = "liggghts") -> dict[str, Any] | None:
    """The LIGGGHTS build ``binary`` names on PATH: its banner line, Debian package and path; None if not found."""
    path = shutil.which(binary)
    if path is None:
        return None
    real = os.path.realpath(path)
    try:
        st = os.stat(real)
    except OSError:
        return None
    return dict(_build_of(real, st.st_size, st.st_mtime_ns))


@functools.cache
def _build_of(path: str, size: int, mtime_ns: int) -> tuple:
    """Asked once per binary (and per change of it) in a process: ``liggghts -h`` takes about a second."""
    banner = None
    try:
        # in a scratch folder: LIGGGHTS writes log.liggghts into its working folder, even for -h
        with tempfile.TemporaryDirectory(prefix="gslrun-build-") as scratch:
            out = subprocess.run(
                [path, "-h"], capture_output=True, text=True, timeout=60, stdin=subprocess.DEVNULL, cwd=scratch
            )
        found = _BANNER.search(out.stdout or "")
        banner = found.group(0).strip() if found else None
    except (OSError, subprocess.TimeoutExpired):
        pass
    return tuple({"version": banner, "package": _debian_package(path), "binary": path}.items())


def _debian_package(path: str) -> str | None:
    """``liggghts 3.8.0+repack1-9+b2`` when dpkg knows the file ``path``; else None."""
    if shutil.which("dpkg-query") is None:
        return None
    try:
        owner = subprocess.run(["dpkg-query", "-S", path], capture_output=True, text=True, timeout=30)
        if owner.returncode != 0 or ":" not in owner.stdout:
            return None
        name = owner.stdout.split(":", 1)[0].strip()
        version = subprocess.run(
            ["dpkg-query", "-W", "-f=${Version}", name], capture_output=True, text=True, timeout=30
        ).stdout.strip()
    except (OSError, subprocess.TimeoutExpired):
        return None
    return f"{name} {version}" if version else name


def build_id(build: dict | None) -> str | None:
    """What tells two builds apart: the banner line, else the Debian package; None when unknown."""
    if not isinstance(build, dict):
        return None
    return build.get("version") or build.get("package") or None


def describe(build: dict | None) -> str:
    """A build in words, for messages."""
    if not isinstance(build, dict) or build_id(build) is None:
        return "an unknown LIGGGHTS build"
    extra = [str(build[k]) for k in ("binary", "package") if build.get(k) and build.get(k) != build_id(build)]
    return build_id(build) + (f" ({', '.join(extra)})" if extra else "")


def command_line() -> str:
    """The command as typed: ``gslrun sweep study.yaml -j 2``."""
    first = Path(sys.argv[0]).name if sys.argv and sys.argv[0] else "gslrun"
    if first in ("__main__.py", "-m", "-c"):
        first = "gslrun"
    return shlex.join([first, *sys.argv[1:]])


def record(binary: str = "liggghts") -> dict[str, Any]:
    """The provenance of what this process makes now."""
    return {
        "gslrun": __version__,
        "liggghts": solver_build(binary),
        "host": socket.gethostname(),
        "command": command_line(),
        "cwd": os.getcwd(),
        "time": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()),
    }


def recorded_build(record_: dict | None) -> tuple[bool, dict | None]:
    """(whether ``record_`` keeps a build at all, the build) of a done.json or bed.json."""
    if not isinstance(record_, dict) or not isinstance(record_.get("provenance"), dict):
        return False, None
    return "liggghts" in record_["provenance"], record_["provenance"].get("liggghts")


def accepting_other_builds() -> bool:
    return os.environ.get(ACCEPT_ENV, "").strip().lower() in ("1", "yes", "true", "on")


def differs(build: dict | None, current: dict | None) -> bool:
    """Whether a recorded ``build`` is another than ``current`` (unknown on either side: no)."""
    ours, theirs = build_id(current), build_id(build)
    return ours is not None and theirs is not None and ours != theirs


def report_lines(prov: dict) -> list[str]:
    """A report's provenance as Markdown lines: who made it, and (``runs_by_build``) with which builds its runs were."""
    lines = [
        "## Provenance",
        "",
        f"Made by gslrun {prov.get('gslrun')} with {describe(prov.get('liggghts'))} on {prov.get('host')} "
        f"at {prov.get('time')}, in `{prov.get('cwd')}`, by:",
        "",
        f"    {prov.get('command')}",
    ]
    runs = prov.get("runs_by_build")
    if runs:
        lines += ["", "The runs it reads, by the LIGGGHTS build that made them:", ""]
        lines += [f"- {count} run(s): {build}" for build, count in runs.items()]
    return lines


def builds_of(records: list[dict]) -> dict[str, int]:
    """How many of ``records`` (done.json records) each build made; 'not recorded' for those that predate the field."""
    counts: dict[str, int] = {}
    for rec in records:
        kept, build = recorded_build(rec)
        name = describe(build) if kept else "not recorded (made before gslrun kept the build)"
        counts[name] = counts.get(name, 0) + 1
    return counts


def refuse_other_build(record_: dict | None, what: str, advice: str, binary: str = "liggghts") -> None:
    """Raise :class:`OtherBuild` when ``record_`` was made with another build than the one here (unless accepted)."""
    kept, build = recorded_build(record_)
    if not kept or accepting_other_builds():
        return
    current = solver_build(binary)
    if differs(build, current):
        raise OtherBuild(
            f"{what} was made with {describe(build)}; the LIGGGHTS here is {describe(current)}. "
            f"It is not reused: {advice}"
        )
