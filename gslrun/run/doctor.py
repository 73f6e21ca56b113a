"""`gslrun doctor`: are LIGGGHTS, MPI and stdbuf installed, and does the solver run?

:func:`diagnose` finds each tool's version and, when LIGGGHTS is there, runs
the one-grain probe deck (``templates/doctor_probe.j2``) on one rank and,
with MPI, on two; the command prints what it returns.
"""

from __future__ import annotations

import sys
import tempfile
from dataclasses import dataclass, field
from pathlib import Path

from ..errors import GslrunError
from ..scene import decks
from . import engine

#: How to install what is missing.
HINTS = {
    "liggghts": "apt-get install --no-install-recommends liggghts liggghts-doc (or `make install`)",
    "mpirun": "apt-get install --no-install-recommends openmpi-bin (or `make install`)",
    "stdbuf": "apt-get install coreutils",
}


@dataclass
class Diagnosis:
    """Each tool's version (None: missing), Python's, and the smoke runs' outcomes by name."""

    versions: dict[str, str | None]
    python: str = field(default_factory=lambda: sys.version.split()[0])
    smoke: dict[str, tuple[bool, str]] = field(default_factory=dict)

    @property
    def missing(self) -> list[str]:
        return [tool for tool, version in self.versions.items() if version is None]


def diagnose() -> Diagnosis:
    """The tools' versions and, where the solver is there, its smoke runs."""
    found = Diagnosis(engine.versions())
    if "liggghts" not in found.missing:
        found.smoke["smoke run"] = smoke_run(ranks=1)
        if "mpirun" not in found.missing:
            found.smoke["smoke run, 2 MPI ranks"] = smoke_run(ranks=2)
    return found


def smoke_run(ranks: int) -> tuple[bool, str]:
    """Run the one-grain probe deck on ``ranks`` ranks: (it ran, how it went)."""
    with tempfile.TemporaryDirectory(prefix="gslrun-doctor-") as tmp:
        deck = decks.render(
            "doctor_probe.j2", Path(tmp) / "probe.in", {"steps": 1000, "timestep": 1e-5, "atom_type": 1}
        )
        try:
            run = engine.run_deck(deck, Path(tmp), engine.LaunchProfile(ranks=ranks, timeout_s=120))
        except GslrunError as exc:
            return False, str(exc).splitlines()[0]
        return True, f"ok ({run.wall_time_s:.2f} s)"
