"""Run a gslrun command in-process and judge its outcome: clean refusal, clean run, or a fault.

Shared by the refusal tests and the fuzz suite. CliRunner catches every
exception; ``outcome`` looks at ``result.exception`` so that a crash
(anything but SystemExit) counts as a traceback even when the runner hid it.
"""

from __future__ import annotations

import traceback
from dataclasses import dataclass
from pathlib import Path

from typer.testing import CliRunner

from gslrun.cli import app

runner = CliRunner()


@dataclass
class Outcome:
    exit_code: int
    output: str
    crashed: bool  # an exception other than SystemExit escaped the command
    wrote: list[str]  # files left under the output folder

    @property
    def traceback(self) -> bool:
        return self.crashed or "Traceback" in self.output

    def describe(self) -> str:
        return f"exit {self.exit_code}, wrote {self.wrote}\n{self.output}"


def invoke(args: list[str], output_dir: Path | None = None, env: dict | None = None) -> Outcome:
    result = runner.invoke(app, [str(a) for a in args], env=env)
    exc = result.exception
    crashed = exc is not None and not isinstance(exc, SystemExit)
    text = result.output
    if crashed:
        text += "\n" + "".join(traceback.format_exception(exc))
    wrote = []
    if output_dir is not None and Path(output_dir).exists():
        root = Path(output_dir)
        wrote = [str(p.relative_to(root)) for p in root.rglob("*")] if root.is_dir() else [str(root)]
    return Outcome(result.exit_code, text, crashed, wrote)


def assert_refused(outcome: Outcome, *words: str) -> None:
    """Non-zero exit, a message naming each of ``words``, no traceback, nothing written."""
    assert outcome.exit_code != 0, outcome.describe()
    assert not outcome.traceback, outcome.describe()
    for word in words:
        assert word in outcome.output, f"{word!r} not named:\n{outcome.describe()}"
    assert not outcome.wrote, outcome.describe()


def assert_clean_dry_run(outcome: Outcome) -> None:
    assert outcome.exit_code == 0, outcome.describe()
    assert not outcome.traceback, outcome.describe()
    assert "runs (" in outcome.output, outcome.describe()
    assert not outcome.wrote, outcome.describe()
