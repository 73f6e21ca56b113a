"""Preset figures against the wheel (issue #14.1) and the cost estimate of a sweep (issue #15.5); no solver."""

import dataclasses
import math

import pytest
from typer.testing import CliRunner

from gslrun.batch import estimate
from gslrun.cli import app
from gslrun.errors import ConfigError
from gslrun.model.fidelity import BedDims
from gslrun.model.geometry import WheelGeometry
from gslrun.model.paper_scene import PAPER_GRAIN_DIAMETER
from gslrun.model.presets import get_fidelity
from gslrun.scene.resolution import PATCH_SINKAGE, contact_length, preset_row, preset_table

runner = CliRunner()
WHEEL = WheelGeometry()  # the paper's: D 150 mm, B 80 mm, grousers 8.5 mm


def test_grain_sizes_are_diameters():
    rows = preset_table().set_index("preset")
    assert rows.loc["reference", "grain_diameter"] == pytest.approx(3.5e-3)  # radius 1.75 mm
    assert rows.loc["standard", "grain_diameter"] == pytest.approx(10e-3)
    assert rows.loc["paper", "grain_diameter"] == pytest.approx(PAPER_GRAIN_DIAMETER)
    assert rows.loc["reference", "over_paper_grain"] == pytest.approx(1.0)
    assert rows.loc["reference", "grouser_over_d"] > 2  # the paper's parcel in the standard's box
    assert list(rows.index) == ["tiny", "quick", "standard", "fine", "reference", "paper"]  # coarsest first


def test_the_papers_wheel_in_paper_grains():
    # the figures: a grouser about 2.4 parcels tall, the wheel 23 wide
    row = preset_row(get_fidelity("paper"), WHEEL)
    assert row["grouser_over_d"] == pytest.approx(0.0085 / 0.0035)
    assert row["width_over_d"] == pytest.approx(0.08 / 0.0035)
    standard = preset_row(get_fidelity("standard"), WHEEL)
    assert standard["grouser_over_d"] < 1  # shorter than one grain


def test_contact_patch_from_the_sinkage_geometry():
    r = WHEEL.radius
    assert contact_length(WHEEL, r) == pytest.approx(r * math.pi / 2)  # sunk to the axle: a quarter rim
    small = 1e-4
    assert contact_length(WHEEL, small) == pytest.approx(math.sqrt(2 * r * small), rel=1e-3)
    row = preset_row(get_fidelity("reference"), WHEEL, PATCH_SINKAGE)
    assert row["grains_under_patch"] == pytest.approx(WHEEL.width * contact_length(WHEEL, PATCH_SINKAGE) / 0.0035**2)
    # doubling the grain puts a quarter as many under the patch
    assert preset_row(get_fidelity("standard").with_named_changes({"particle_radius": 0.0035}, where="test"), WHEEL)[
        "grains_under_patch"
    ] == pytest.approx(row["grains_under_patch"] / 4)
    for bad in (0.0, -0.01, 0.2):
        with pytest.raises(ConfigError, match="sinkage"):
            contact_length(WHEEL, bad)


def test_presets_command_prints_the_table():
    result = runner.invoke(app, ["presets", "--markdown"])
    assert result.exit_code == 0, result.output
    assert "| reference | 3.5 mm ± 10 % | 1.00 |" in result.output
    assert "| paper | 3.5 mm ± 10 % | 1.00 |" in result.output
    assert "R arccos(1 - h/R)" in result.output
    bad = runner.invoke(app, ["presets", "--sinkage", "1"])
    assert bad.exit_code == 2 and "sinkage" in bad.output and "Traceback" not in bad.output


def test_grain_count_estimate_matches_measured_beds():
    # beds settled on this machine: the standard's 0.65 m bed (docs/reference/presets.md) and the
    # 2-rank smoke slice of tests/test_paper_scene.py
    assert estimate.grains_in(get_fidelity("standard"), BedDims(0.65, 0.2, 0.075)) == pytest.approx(8926, rel=0.03)
    from gslrun.model.paper_scene import segment

    assert estimate.grains_in(segment(0.26, 0.0105, width=0.08), BedDims(0.26, 0.094, 0.0105)) == pytest.approx(
        5453, rel=0.03
    )


def test_cost_per_rank_count():
    m = estimate.MEASURED
    assert estimate.core_hours(3.6e9, 1) == pytest.approx(3.6e9 / m.psteps_per_cpu_s / 3600)
    assert estimate.core_hours(3.6e9, 8) == pytest.approx(estimate.core_hours(3.6e9, 1) / (m.efficiency_2 or 1.0))
    assert estimate.core_hours(3.6e9, 8, dataclasses.replace(m, efficiency_2=0.5)) == pytest.approx(
        2 * estimate.core_hours(3.6e9, 1)
    )
    assert estimate.memory_per_rank(1_000_000, 4) < estimate.memory_per_rank(1_000_000, 1)


def test_dry_run_prints_grains_steps_memory_and_core_hours(write_study, tmp_path):
    study = write_study({"fidelity": "paper", "conditions": {"grid": {"omega": ["pi"], "theta_deg": [0]}}})
    result = runner.invoke(app, ["sweep", str(study), "--dry-run", "--ranks", "16", "--output", str(tmp_path / "o")])
    assert result.exit_code == 0, result.output
    for word in (
        "grains",
        "steps",
        "MB/rank",
        "core-h",
        "estimate at 16 rank(s)",
        "measured 2026-12-15",
        "docs/results/speed-and-cost.md",
    ):
        assert word in result.output
    assert "2.4 x 0.2 x 0.3 m" in result.output  # the paper's box
    assert not (tmp_path / "o").exists()


def test_dry_run_estimate_counts_grains_and_steps_of_the_runs(write_study, tmp_path):
    from gslrun.batch.sweep import plan
    from gslrun.plan.study import load_study

    # the paper scene with its whole bed integrated: every grain of the bed counts
    whole = {"preset": "paper", "freeze_beyond": None}
    study = load_study(write_study({"fidelity": whole}), output_dir=tmp_path / "o")
    states = plan(study)
    costs = estimate.estimate_runs(study, [(s.label, s.spec) for s in states], ranks=2)
    fid, mat = study.fidelity, study.material
    for state, cost in zip(states, costs):
        dt = fid.timestep(mat.grain_density, mat.poisson_ratio, state.spec.gravity)
        assert cost.steps == pytest.approx((state.spec.sink_time + state.spec.drive_time) / dt, abs=2)
        assert cost.grains == estimate.grains_in(fid, BedDims(2.4, 0.2, 0.3)) > 2_500_000
        assert cost.wall_hours == pytest.approx(cost.core_hours / 2)
    assert len({c.bed.key for c in costs}) == 2  # one bed per gravity
    # the preset parks its far field: the same beds, a tenth to a quarter of their grains in the scene
    parked = load_study(write_study({"fidelity": "paper"}, name="parked.yaml"), output_dir=tmp_path / "p")
    parked_states = plan(parked)
    parked_costs = estimate.estimate_runs(parked, [(s.label, s.spec) for s in parked_states], ranks=2)
    assert [c.bed.key for c in parked_costs] == [c.bed.key for c in costs]
    for cost, full in zip(parked_costs, costs):
        assert cost.steps == full.steps and 0.1 * full.grains < cost.grains < 0.25 * full.grains
        assert cost.core_hours < 0.25 * full.core_hours


def test_dry_run_on_slurm_estimates_at_the_profiles_ranks(write_study, tmp_path, monkeypatch):
    import yaml

    monkeypatch.setenv("GSLRUN_BED_CACHE", str(tmp_path / "beds"))
    profile = tmp_path / "site.yaml"
    profile.write_text(yaml.safe_dump({"partition": "compute", "ranks": 4}))
    result = runner.invoke(
        app,
        [
            "sweep",
            str(write_study()),
            "--executor",
            "slurm",
            "--cluster",
            str(profile),
            "--dry-run",
            "--output",
            str(tmp_path / "out"),
        ],
    )
    assert result.exit_code == 0, result.output
    assert "estimate at 4 rank(s) per run" in result.output and "--ntasks=4" in result.output


def test_a_windowed_run_on_more_x_slabs_than_it_spans_costs_its_waiting_ranks(write_study, tmp_path):
    """The standard scene parks its far field: on 2 or 4 ranks its box is cut across the
    width only (every rank busy); on 64 most x slabs hold no grain at a time, and their
    ranks' core-hours count. The paper scene's window spans up to 14 slabs across its
    0.2 m width; with its whole bed integrated every rank is busy."""
    from gslrun.batch.sweep import plan
    from gslrun.plan.study import load_study

    def first(fidelity, ranks):
        name = fidelity if isinstance(fidelity, str) else "whole"
        study = load_study(write_study({"fidelity": fidelity}, name=f"{name}.yaml"), output_dir=tmp_path / name)
        state = plan(study)[0]
        cost = estimate.estimate_runs(study, [(state.label, state.spec)], ranks=ranks)[0]
        return cost, estimate.busy_share(study.fidelity, state.spec, cost.bed, ranks)

    for ranks in (1, 2, 4):
        assert first("standard", ranks)[1] == 1.0
    one, _ = first("standard", 1)
    many, share = first("standard", 64)
    assert 0.2 < share < 0.9
    # the same work, divided by the efficiency at 2 or more ranks and by the busy share
    assert many.core_hours == pytest.approx(one.core_hours / estimate.MEASURED.efficiency_2 / share)
    assert first("paper", 8)[1] == 1.0 and first("paper", 64)[1] < 0.5
    assert first({"preset": "paper", "freeze_beyond": None}, 64)[1] == 1.0
