"""Print the five trust counts of issue 12 in one table (make reliability).

    .venv/bin/python scripts/reliability_report.py

- tracebacks and wrong acceptances: every case of the input fuzz suite
  (scripts/fuzz_inputs.py, no solver);
- silent drops, damaged results believed, orphans: the fault tests, each
  of which runs the real thing (sweeps, kills, damaged files) and fails if
  the tool drops a run, believes a damaged file or leaves a solver behind;
- issue 36's hostile inputs: strings into decks and job scripts, numbers
  and flags, input size and shape, verified store writes, every command's
  arguments (one test file or two each, as listed).
  A failing test counts as one.

Exit 0 only when every count is 0.
"""

from __future__ import annotations

import logging
import sys
import tempfile
from pathlib import Path

HERE = Path(__file__).resolve().parent
TESTS = HERE.parent / "tests"
sys.path.insert(0, str(HERE))

import pytest  # noqa: E402
from fuzz_inputs import all_cases, run  # noqa: E402

# count -> the test files whose every test is one check of it
FAULT_TESTS = {
    "silent drops": ["test_run_identity.py"],
    "damaged results believed": ["test_integrity.py", "test_bed_integrity.py"],
    "orphans": ["test_orphans.py"],
    "two sweeps in one folder": ["test_lock.py"],
    "faults (segfault, disk full) not handled": ["test_faults.py"],
    "bench and calibration stores": ["test_case_stores.py"],
    # issue 36: hostile and unusual input
    "strings into a deck or a job script": ["test_deck_paths.py", "test_slurm_strings.py"],
    "numbers and flags read two ways": ["test_numbers.py", "test_same_value_twice.py"],
    "size and shape (bombs, special files)": ["test_input_shape.py"],
    "store writes not verified": ["test_verified_writes.py", "test_full_disk_records.py"],
    "command arguments": ["test_command_arguments.py"],
}


class _Outcomes:
    """A pytest plugin that keeps each test's outcome."""

    def __init__(self) -> None:
        self.passed = 0
        self.failed: list[str] = []

    def pytest_runtest_logreport(self, report) -> None:
        if report.when == "call" or (report.when == "setup" and report.outcome != "passed"):
            if report.outcome == "passed":
                self.passed += 1
            elif report.outcome == "failed":
                self.failed.append(report.nodeid)


def fuzz_counts() -> tuple[int, int, int]:
    logging.disable(logging.CRITICAL)
    tracebacks = wrong = n = 0
    with tempfile.TemporaryDirectory(prefix="gslrun-reliability-") as tmp:
        for i, case in enumerate(all_cases()):
            verdict, _outcome, _written = run(case, Path(tmp) / str(i))
            n += 1
            tracebacks += verdict == "traceback"
            wrong += verdict != "ok" and verdict != "traceback"
    logging.disable(logging.NOTSET)
    return n, tracebacks, wrong


def fault_counts(files: list[str]) -> _Outcomes:
    plugin = _Outcomes()
    pytest.main(["-q", "-p", "no:cacheprovider", *[str(TESTS / f) for f in files]], plugins=[plugin])
    return plugin


def main() -> int:
    n, tracebacks, wrong = fuzz_counts()
    rows = [
        ("tracebacks", n, tracebacks, "input fuzz cases"),
        ("wrong acceptances or refusals", n, wrong, "input fuzz cases"),
    ]
    failures: list[str] = []
    for name, files in FAULT_TESTS.items():
        out = fault_counts(files)
        rows.append((name, out.passed + len(out.failed), len(out.failed), ", ".join(files)))
        failures += out.failed
    print()
    print(f"{'count':<42} {'checks':>7} {'found':>6}  from")
    for name, checks, found, source in rows:
        print(f"{name:<42} {checks:>7} {found:>6}  {source}")
    for nodeid in failures:
        print(f"  failing: {nodeid}")
    return 0 if all(found == 0 for _, _, found, _ in rows) else 1


if __name__ == "__main__":
    raise SystemExit(main())
