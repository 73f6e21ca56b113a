"""The input fuzz suite of issue 12: malformed study files, material files and
command-line arguments, each generated from a valid base by one mutation.

One assertion per case: a clean refusal (non-zero exit, a message naming the
file and the field, no traceback, nothing written) or, where the mutated
input is still valid, a clean dry run. No solver runs. The counts:
``python scripts/fuzz_report.py``.
"""

import pytest
from fuzz_inputs import all_cases, cli_cases, material_cases, run, study_cases

CASES = all_cases()


def test_the_suite_is_at_least_as_large_as_the_issues_trial():
    assert len(study_cases()) >= 82 and len(material_cases()) >= 25 and len(cli_cases()) >= 20
    assert len({(c.family, c.id) for c in CASES}) == len(CASES)


@pytest.mark.parametrize("case", CASES, ids=[f"{c.family}:{c.id}" for c in CASES])
def test_input_is_refused_cleanly_or_runs_clean(case, tmp_path):
    verdict, outcome, written = run(case, tmp_path / "case")
    assert verdict == "ok", f"{case.expect} expected, got {verdict}; written {written}\n{outcome.describe()}"
