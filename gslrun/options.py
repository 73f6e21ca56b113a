"""Checks of the CLI's numeric options that Typer's ranges cannot express.

Typer (click) ranges let NaN through (every comparison with NaN is false)
and cannot say "finite"; these callbacks refuse such values with the
option's name, as a usage error (exit 2).
"""

from __future__ import annotations

import math
from typing import Optional

import typer


def positive_seconds(value: Optional[float]) -> Optional[float]:
    """A wall-time limit: positive and finite, or none."""
    if value is not None and not (math.isfinite(value) and value > 0):
        raise typer.BadParameter(f"must be a positive, finite number of seconds, got {value:g}")
    return value


def fidelity_with_settings(fid, assignments: list[str]):
    """``fid`` with --set FIELD=VALUE changes (values read as in a study file: 2e7, true, null)."""
    from .yamlio import parse_assignments

    if not assignments:
        return fid
    return fid.with_named_changes(parse_assignments(assignments, where="--set"), where="--set fidelity")
