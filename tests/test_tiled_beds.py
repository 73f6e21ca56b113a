"""Beds tiled from a settled periodic block (the preset's ``bed_block_length``).

Off by default and out of every key at its default; set, a bed is a block of
that length, periodic along x, settled by the bed's rule, copied end to end
and settled briefly between the end walls (gslrun/run/tiled_bed.py). The tiling
logic runs on a synthetic data file; the solver tests settle tiny Earth beds
(about 4 s each) and drive one tiny run on a tiled bed.
"""

import dataclasses
import math

import numpy as np
import pytest
import yaml
from conftest import FJS1, STUDIES, run_on_cached_bed
from test_bed_integrity import _bed_spec
from test_wheel_scene import _spec as wheel_spec

from gslrun.batch import bedcache, estimate
from gslrun.errors import ConfigError, ParseError
from gslrun.law.packing import core_bulk_density
from gslrun.model.fidelity import KEYED_ONLY_WHEN_SET, grains_in
from gslrun.model.presets import PRESETS
from gslrun.plan.study import load_study
from gslrun.run import bed_tiling, tiled_bed
from gslrun.run.bed import read_data_atoms, settle_context
from gslrun.run.engine import LaunchProfile
from gslrun.run.wheel_run import bed_spec_for
from gslrun.store import keys

PROFILE = LaunchProfile(ranks=1, timeout_s=300)
BLOCK = 0.35  # m: two blocks make the tiny Earth bed (0.7 m)


def _tiled(spec, block=BLOCK):
    return dataclasses.replace(spec, fidelity=spec.fidelity.with_changes(bed_block_length=block))


# ---- keys -------------------------------------------------------------------------


def test_off_by_default_and_out_of_every_key_at_its_default():
    for fid in PRESETS.values():
        assert fid.bed_block_length is None
        assert "bed_block_length" not in fid.to_dict() and "bed_block_length" not in fid.settling_dict()
    assert KEYED_ONLY_WHEN_SET["bed_block_length"] is None
    spec = _bed_spec()
    explicit = dataclasses.replace(spec, fidelity=spec.fidelity.with_changes(bed_block_length=None))
    assert explicit.key() == spec.key()
    assert keys.bed_inputs(spec)["decks"] == keys.bed_templates()


def test_set_it_keys_another_bed_and_another_run_through_the_bed_key_code():
    spec, tiled = _bed_spec(), _tiled(_bed_spec())
    assert tiled.key() != spec.key()
    inputs = keys.bed_inputs(tiled)
    assert inputs["fidelity"]["bed_block_length"] == BLOCK
    assert inputs["decks"] == keys.bed_templates(tiled=True) != keys.bed_templates()
    assert keys.bed_is_tiled(inputs["fidelity"]) and not keys.bed_is_tiled(keys.bed_inputs(spec)["fidelity"])
    run = wheel_spec(0.0)
    tiled_run = dataclasses.replace(run, fidelity=run.fidelity.with_changes(bed_block_length=BLOCK))
    assert keys.wheel_run_key(keys.wheel_run_inputs(tiled_run)) != keys.wheel_run_key(keys.wheel_run_inputs(run))
    assert "tiled_bed_decks" in keys.wheel_run_inputs(tiled_run)
    assert "tiled_bed_decks" not in keys.wheel_run_inputs(run)


def test_the_field_takes_a_positive_length_or_null():
    fid = PRESETS["standard"]
    assert fid.with_named_changes({"bed_block_length": 0.4}).bed_block_length == 0.4
    assert fid.with_named_changes({"bed_block_length": None}).bed_block_length is None
    for bad in (0, -0.4, "long"):
        with pytest.raises(ConfigError, match="bed_block_length"):
            fid.with_named_changes({"bed_block_length": bad})


# ---- the tiling, on a synthetic data file ---------------------------------------------

# a block 0.1 m long: grain 2 sits across the period's end (x > 0.1, image flag 0), grain 3
# was written with a crossing count (x in the box, ix = -1), grain 4 touches x = 0
BLOCK_TEXT = """LIGGGHTS data file via write_data

4 atoms
3 atom types

0 0.1 xlo xhi
-0.05 0.05 ylo yhi
0 0.2 zlo zhi

Atoms

1 1 0.01 2890 0.05 0.0 0.005 0 0 0
2 1 0.01 2890 0.1002 0.01 0.005 0 0 0
3 1 0.012 2890 0.03 -0.02 0.015 -1 0 0
4 1 0.01 2890 0.002 0.02 0.005 2 0 0

Velocities

3 0 0 -1e-4 0 0 0
1 1e-5 0 0 0 0 0
2 0 2e-5 0 0 0 3e-3
4 0 0 0 0 0 0
"""


def test_a_block_of_the_wrong_length_is_refused_naming_the_field():
    assert bed_tiling.block_count(0.8, 0.4) == 2 and bed_tiling.block_count(2.0, 0.4) == 5
    assert bed_tiling.block_count(0.7, 0.35) == 2
    for length, block in ((0.7, 0.4), (0.45, 0.5), (1.25, 0.4)):
        with pytest.raises(ConfigError, match=r"fidelity\.bed_block_length: the bed is .* not a whole number"):
            bed_tiling.block_count(length, block)


def test_copies_are_wrapped_by_their_image_flags_and_cut_at_the_end_walls():
    block = bed_tiling.read_grains(BLOCK_TEXT)
    tiling = bed_tiling.tile(block, 0.1, 3)
    g = tiling.grains
    # grain 2 wraps to x = 0.0002 and grain 4 sits at 0.002: both cut the wall at x = 0 in the
    # first copy only; none cuts x = 0.3 (the last copy's grains wrap below 0.1)
    assert tiling.dropped == 2 and len(g) == 3 * len(block) - tiling.dropped == 10
    assert list(g.ids) == list(range(1, 11))
    r = g.diameter / 2
    assert np.all(g.pos[:, 0] - r >= 0) and np.all(g.pos[:, 0] + r <= 0.3)
    xs = sorted(np.round(g.pos[:, 0], 9))
    assert xs == sorted([0.05, 0.03, 0.15, 0.1002 - 0.1 + 0.1, 0.13, 0.102, 0.25, 0.2002, 0.23, 0.202])
    assert np.all(g.image == 0)
    # each copy keeps its grain's velocity, y and z
    by_x = {round(x, 9): i for i, x in enumerate(g.pos[:, 0])}
    assert g.vel[by_x[0.2002], 1] == 2e-5 and g.vel[by_x[0.2002], 5] == 3e-3
    assert g.vel[by_x[0.13], 2] == -1e-4 and g.pos[by_x[0.13], 1] == -0.02


def test_the_tiled_data_file_reads_back_in_the_bed_reader():
    tiling = bed_tiling.tile(bed_tiling.read_grains(BLOCK_TEXT), 0.1, 3)
    box = {"xlo": -0.005, "xhi": 0.305, "ylo": -0.055, "yhi": 0.055, "zlo": -0.005, "zhi": 0.2}
    text = bed_tiling.data_text(tiling.grains, box, 3, "test")
    atoms = read_data_atoms(text)
    assert len(atoms) == 10 and set(atoms["type"]) == {1}
    again = bed_tiling.read_grains(text)
    assert np.array_equal(again.pos, tiling.grains.pos) and np.array_equal(again.vel, tiling.grains.vel)
    assert "-0.005 0.305 xlo xhi" in text


def test_a_block_holding_other_atoms_than_soil_is_refused():
    text = BLOCK_TEXT.replace("4 1 0.01 2890 0.002", "4 3 0.01 2890 0.002")
    with pytest.raises(ParseError, match="soil grains"):
        bed_tiling.tile(bed_tiling.read_grains(text), 0.1, 2)


# ---- the decks and the estimate --------------------------------------------------------


def test_the_block_deck_is_one_period_long_and_pours_by_the_beds_rule():
    spec = _tiled(_bed_spec())
    block, bed = tiled_bed.block_context(spec), settle_context(spec)
    assert (block["box"]["xlo"], block["box"]["xhi"]) == (0.0, BLOCK)
    assert block["fill_fraction"] == bed["fill_fraction"] and block["primes"] == bed["primes"]
    assert (block["min_chunks"], block["max_chunks"], block["chunk_steps"]) == (
        bed["min_chunks"],
        bed["max_chunks"],
        bed["chunk_steps"],
    )
    again = tiled_bed.resettle_context(spec)
    assert again["box"] == bed["box"] and again["blocks"] == 2 and again["min_chunks"] == 2
    assert again["max_chunks"] == bed["min_chunks"]  # never longer than a fresh bed's minimum


def test_the_estimate_prices_the_block_settle_and_the_resettle():
    spec = dataclasses.replace(_bed_spec(), gravity=1.635)
    tiled = _tiled(spec)
    plain, est = estimate.estimate_bed(spec), estimate.estimate_bed(tiled)
    block = tiled_bed.block_context(tiled)
    block_grains = grains_in(tiled.fidelity, tiled_bed.block_spec(tiled).dims)
    assert est.block_grains == block_grains and est.grains == plain.grains
    assert est.block_steps_min == plain.steps_min and est.block_steps_max == plain.steps_max
    assert est.steps_min == 2 * block["chunk_steps"]
    assert est.grain_steps_min == block_grains * plain.steps_min + plain.grains * 2 * block["chunk_steps"]
    assert est.core_hours_min == pytest.approx(estimate.core_hours(est.grain_steps_min, 1))
    # a lunar bed of two blocks costs less at its minimum than one poured whole
    assert est.core_hours_min < plain.core_hours_min
    assert plain.grain_steps_min == plain.grains * plain.steps_min  # an untiled bed's figure is as before


def test_a_study_whose_beds_are_not_whole_blocks_is_refused_before_running(tmp_path):
    study = yaml.safe_load((STUDIES / "benchmarks" / "tiled-beds.yaml").read_text())
    study["material"] = str(FJS1)
    assert load_study(_write(tmp_path / "ok.yaml", study)).fidelity.bed_block_length == 0.4
    study["fidelity"]["bed_block_length"] = 0.3  # neither 2.0 m nor 0.8 m is whole blocks of it
    with pytest.raises(
        ConfigError, match=r"fidelity: .*fidelity\.bed_block_length: the bed is 2 m long, not a whole number of 0\.3 m"
    ):
        load_study(_write(tmp_path / "bad.yaml", study))


def _write(path, data):
    path.write_text(yaml.safe_dump(data))
    return path


# ---- the solver --------------------------------------------------------------------------


@pytest.fixture(scope="module")
def beds(tmp_path_factory):
    """The tiny Earth bed poured whole and tiled from two 0.35 m blocks (about 4 s each)."""
    cache = tmp_path_factory.mktemp("tiled-beds")
    return bedcache.get_bed(_bed_spec(), cache, PROFILE), bedcache.get_bed(_tiled(_bed_spec()), cache, PROFILE)


@pytest.mark.solver
def test_a_tiled_bed_holds_the_blocks_grains_less_those_dropped_all_inside_the_box(beds):
    whole, tiled = beds
    t = tiled.meta["tiled"]
    assert t["blocks"] == 2 and t["block_length"] == pytest.approx(BLOCK, abs=1e-9)
    assert (
        tiled.n_grains == t["blocks"] * t["block_grains"] - t["dropped_at_end_walls"] - tiled.meta["n_lost_in_settling"]
    )
    assert 0 < t["dropped_at_end_walls"] < 0.05 * tiled.n_grains
    # as many grains per metre as a bed poured whole, to within the insertion's spread
    assert tiled.n_grains == pytest.approx(whole.n_grains, rel=0.06)
    atoms = read_data_atoms(tiled.data.read_text())
    box = tiled.meta["box"]
    dims = tiled.meta["inputs"]["dims"]
    soil = atoms[atoms["type"] == 1]
    r = soil["diameter"] / 2
    assert (soil["x"] - r >= -1e-4).all() and (soil["x"] + r <= dims["length"] + 1e-4).all()
    for axis in "xyz":
        assert ((atoms[axis] > box[f"{axis}lo"]) & (atoms[axis] < box[f"{axis}hi"])).all()
    assert set(whole.meta) <= set(tiled.meta)  # every field a reader of an untiled bed finds


@pytest.mark.solver
def test_a_tiled_bed_settles_quiet_and_packs_like_one_poured_whole(beds):
    """Margin 0.02 in solid fraction: the tiny bed is 3.5 grains deep, so its core (clear of floor,
    walls and surface by two grains) is thin; tiled and whole beds of it were 0.5466-0.5612
    against 0.5581 when written. The standard bed's figure is in docs/results/presets.md."""
    whole, tiled = beds
    t = tiled.meta["tiled"]
    assert t["block_settled_quiet"] and tiled.meta["settled_quiet"]
    assert tiled.meta["ke_per_grain_final"] < tiled.meta["ke_threshold"]
    assert t["resettle_chunks"] < settle_context(_bed_spec())["min_chunks"]
    assert t["block_settle_steps"] == whole.meta["settle_steps"]  # the block settles by the bed's rule
    assert abs(tiled.meta["solid_fraction"] - whole.meta["solid_fraction"]) < 0.02
    dims = tiled.meta["inputs"]["dims"]
    atoms = read_data_atoms(tiled.data.read_text())
    top = float(tiled.surface["z"].mean())
    margin = tiled.meta["bulk_density_margin"]
    core = core_bulk_density(atoms, (0.0, dims["length"], -dims["width"] / 2, dims["width"] / 2, 0.0, top), margin)
    assert core["solid_fraction"] == pytest.approx(tiled.meta["solid_fraction"])
    assert math.isclose(tiled.surface["z"].mean(), whole.surface["z"].mean(), rel_tol=0.08)


@pytest.mark.solver
def test_a_wheel_run_on_a_tiled_bed_completes(tmp_path):
    run = wheel_spec(0.0)
    run = dataclasses.replace(run, fidelity=run.fidelity.with_changes(bed_block_length=BLOCK))
    result = run_on_cached_bed(run, tmp_path / "case", tmp_path / "beds", PROFILE)
    (bed,) = bedcache.finished_beds(tmp_path / "beds")
    assert "tiled" in bed.record and result.metadata["bed"]["key"] == bed_spec_for(run).key() == bed.key
    assert result.metadata["grains_lost"] == 0 and result.metadata["particle_count"] == bed.record["n_grains"]
    assert len(result.series) > 10 and math.isfinite(result.steady["s_mean"])
    assert result.steady["Fz_mean"] == pytest.approx(run.run.wheel.mass * 9.81, rel=0.10)
