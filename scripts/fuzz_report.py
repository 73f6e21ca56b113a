"""Print the counts of the input fuzz suite: tracebacks, wrong acceptances, ...

    .venv/bin/python scripts/fuzz_report.py            # counts by family and verdict
    .venv/bin/python scripts/fuzz_report.py --list     # and every case that is not ok

No solver runs; every case is a `gslrun sweep --dry-run` (or another command
that stops before any solver) in a fresh temporary folder.
"""

from __future__ import annotations

import logging
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from fuzz_inputs import VERDICTS, all_cases, counts, run  # noqa: E402


def main(argv: list[str]) -> int:
    logging.disable(logging.CRITICAL)
    show = "--list" in argv
    results: dict[str, list[str]] = {}
    bad = []
    with tempfile.TemporaryDirectory(prefix="gslrun-fuzz-") as tmp:
        for i, case in enumerate(all_cases()):
            verdict, outcome, written = run(case, Path(tmp) / str(i))
            results.setdefault(case.family, []).append(verdict)
            if verdict != "ok":
                bad.append((case, verdict, outcome))
    width = max(len(v) for v in VERDICTS)
    families = list(results)
    print(f"{'':<{width}}  " + "  ".join(f"{f:>8}" for f in families) + f"  {'all':>8}")
    print(
        f"{'cases':<{width}}  "
        + "  ".join(f"{len(results[f]):>8}" for f in families)
        + f"  {sum(len(r) for r in results.values()):>8}"
    )
    table = {f: counts(results[f]) for f in families}
    for verdict in VERDICTS:
        row = [table[f][verdict] for f in families]
        print(f"{verdict:<{width}}  " + "  ".join(f"{n:>8}" for n in row) + f"  {sum(row):>8}")
    if show:
        for case, verdict, outcome in bad:
            first = next((line for line in outcome.output.splitlines() if line.strip()), "")
            print(f"\n[{verdict}] {case.family}: {case.id} (expected: {case.expect})\n    {first[:200]}")
    return 0 if not bad else 1


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
