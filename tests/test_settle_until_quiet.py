"""A bed that ends its settle on its kinetic-energy threshold alone (`settle_until_quiet`).

Off by default: beds and runs keyed before the field existed keep their keys.
On, the settle needs only the pour's chunk and two more before the threshold
may end it (docs/results/speed-and-cost.md, "Where a bed's steps go").
"""

import dataclasses
import math

import pytest
from test_bed_integrity import _bed_spec

from gslrun.batch import bedcache
from gslrun.errors import ConfigError
from gslrun.model.fidelity import KEYED_ONLY_WHEN_SET
from gslrun.model.presets import PRESETS, get_fidelity
from gslrun.run.bed import settle_context
from gslrun.run.engine import LaunchProfile
from gslrun.store import keys


def _quiet(spec):
    return dataclasses.replace(spec, fidelity=spec.fidelity.with_changes(settle_until_quiet=True))


def test_no_preset_sets_it_and_its_default_is_in_no_key():
    for fid in PRESETS.values():
        assert fid.settle_until_quiet is False
        assert "settle_until_quiet" not in fid.to_dict() and "settle_until_quiet" not in fid.settling_dict()
    assert KEYED_ONLY_WHEN_SET["settle_until_quiet"] is False
    spec = _bed_spec()
    explicit = dataclasses.replace(spec, fidelity=spec.fidelity.with_changes(settle_until_quiet=False))
    assert explicit.key() == spec.key()


def test_on_it_keys_a_new_bed_and_lets_the_threshold_end_the_settle_after_two_chunks():
    spec, quiet = _bed_spec(), _quiet(_bed_spec())
    assert quiet.key() != spec.key()
    assert keys.bed_inputs(quiet)["fidelity"]["settle_until_quiet"] is True
    before, after = settle_context(spec), settle_context(quiet)
    fid = spec.fidelity
    settle_time = fid.settle_time * math.sqrt(9.81 / spec.gravity)
    assert before["min_chunks"] == math.ceil(settle_time / (before["chunk_steps"] * before["dt"])) > 2
    assert after["min_chunks"] == 2
    assert after["max_chunks"] == before["max_chunks"]  # the cap stays 3 settle_time


def test_the_field_takes_true_or_false_only():
    fid = get_fidelity("standard")
    assert fid.with_named_changes({"settle_until_quiet": True}).settle_until_quiet is True
    with pytest.raises(ConfigError, match="settle_until_quiet"):
        fid.with_named_changes({"settle_until_quiet": 1})


@pytest.mark.solver
def test_a_bed_ended_on_its_threshold_is_quiet_sooner(tmp_path):
    """Real solver, a tiny lunar bed (the tiny Earth bed meets its threshold only at its
    minimum time): ended on the threshold it stops chunks sooner (13 of the minimum's 17
    when written) and is quiet."""
    profile = LaunchProfile(ranks=1, timeout_s=300)
    lunar = dataclasses.replace(_bed_spec(), gravity=1.635)
    timed = bedcache.get_bed(lunar, tmp_path / "timed", profile)
    quiet = bedcache.get_bed(_quiet(lunar), tmp_path / "quiet", profile)
    assert timed.meta["settled_quiet"] and quiet.meta["settled_quiet"]
    assert quiet.meta["settle_chunks"] < timed.meta["settle_chunks"]
    assert quiet.meta["ke_per_grain_final"] < quiet.meta["ke_threshold"]
    # the same grains poured: only the settling ends sooner
    assert quiet.n_grains == timed.n_grains
