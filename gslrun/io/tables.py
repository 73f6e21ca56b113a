"""DataFrames as Markdown tables, numbers to four significant digits."""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence

import pandas as pd


def format_cell(value) -> str:
    if isinstance(value, float):
        return "" if not math.isfinite(value) else f"{value:.4g}"
    return str(value)


def omega_in_pi(value: float) -> str:
    """An angular speed in rad/s as a multiple of pi, as the study files write it."""
    return f"{value / math.pi:.3g} pi"


#: The formatter of an ``omega`` column, for :func:`markdown`.
OMEGA = {"omega": omega_in_pi}


def markdown(
    df: pd.DataFrame, columns: Sequence[str], formatters: dict[str, Callable[[object], str]] | None = None
) -> list[str]:
    """Lines of a Markdown table of ``columns`` of ``df``."""
    formatters = formatters or {}
    lines = ["| " + " | ".join(columns) + " |", "|" + "---|" * len(columns)]
    for _, row in df.iterrows():
        cells = [formatters.get(c, format_cell)(row[c]) for c in columns]
        lines.append("| " + " | ".join(cells) + " |")
    return lines
