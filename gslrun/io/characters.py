"""Characters that may not stand in a line gslrun hands on or reads line by line.

A job script (Slurm's ``#SBATCH`` lines, a profile's shell lines) and a
measured CSV are read line by line, and readers disagree on what ends a
line: Python's ``str.splitlines`` breaks at U+2028, U+0085, a form feed or a
vertical tab, sbatch and the shell at a newline only, a terminal obeys
escape sequences and bidirectional overrides that hide what a line says.
Such a character is refused wherever it could make one reader see other
lines than another.
"""

from __future__ import annotations

import unicodedata

#: Unicode categories refused: controls, format (invisible: bidi overrides, zero-width
#: spaces), line and paragraph separators, surrogates, private use, unassigned.
_REFUSED = ("Cc", "Cf", "Zl", "Zp", "Cs", "Co", "Cn")


def unsafe_character(text: str, allowed: str = "") -> str | None:
    """The first character of ``text`` (not in ``allowed``) that may break or hide a line, described
    as "U+2028 (line separator)"; None if there is none."""
    for char in text:
        if char in allowed:
            continue
        if unicodedata.category(char) in _REFUSED:
            name = unicodedata.name(char, "a control character")
            return f"U+{ord(char):04X} ({name.lower()})"
    return None
