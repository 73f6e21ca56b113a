"""Study options that were removed are refused by name, with the reason, not as unknown keys.

``beds: {shared_packing: ...}`` (common random numbers for a GSL pair) was
measured and did not narrow the spread of the GSL difference at equal cost,
so it went (docs/results/shared-packing.md, "Common random numbers").
"""

import pytest
from cli_checks import assert_refused, invoke

from gslrun.errors import ConfigError
from gslrun.plan.study import load_study


@pytest.mark.parametrize("value", [True, False])
def test_shared_packing_is_refused_as_removed_either_way(write_study, value):
    path = write_study({"beds": {"shared_packing": value}})
    with pytest.raises(ConfigError) as info:
        load_study(path)
    message = str(info.value)
    assert str(path) in message and "beds.shared_packing" in message
    assert "removed" in message and "Common random numbers" in message
    assert "unknown key" not in message


def test_the_dry_run_refuses_it_cleanly(write_study, tmp_path):
    path = write_study({"beds": {"shared_packing": True}})
    out = tmp_path / "out"
    assert_refused(invoke(["sweep", path, "--dry-run", "--output", out], out), "beds.shared_packing", "removed")


def test_a_study_without_it_loads(write_study):
    assert load_study(write_study()).cases
