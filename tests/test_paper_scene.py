"""The paper-size scene (issue #15.5): its preset, its box, and a 2-rank slice of it on the real binary."""

import math
import re
import shutil
from pathlib import Path

import pandas as pd
import pytest
from conftest import FJS1, earth_test_of_moon, run_on_cached_bed

from gslrun.model.geometry import WheelGeometry
from gslrun.model.materials import load_material
from gslrun.model.paper_scene import PAPER_BOX, PAPER_GRAIN_DIAMETER, segment
from gslrun.model.presets import PRESETS, get_fidelity
from gslrun.run.engine import LaunchProfile


def test_paper_preset_has_the_papers_grain_diameter_and_box():
    paper = get_fidelity("paper")
    assert 2 * paper.particle_radius == pytest.approx(PAPER_GRAIN_DIAMETER) == pytest.approx(3.5e-3)
    wheel = WheelGeometry()  # the paper's wheel
    for omega, drive in ((math.pi, 1.5), (2 * math.pi, 1.5)):
        dims = paper.bed_dims(wheel, omega, drive)
        assert (dims.length, dims.width, dims.depth) == pytest.approx(
            (PAPER_BOX.length, PAPER_BOX.width, PAPER_BOX.depth)
        )
    test = earth_test_of_moon(2 * math.pi, wheel, drive=1.5)
    assert paper.bed_dims(wheel, test.condition.omega, test.times["drive"]) == paper.bed_dims(wheel, 2 * math.pi, 1.5)
    assert "paper" in PRESETS


def test_existing_presets_keep_their_grain_radius():
    # running studies are keyed by these values: they must not move by accident
    # (`reference` moved on purpose on 2026-12-23, from 7 mm grains to the paper's 3.5 mm)
    radii = {n: PRESETS[n].particle_radius for n in ("tiny", "quick", "standard", "fine", "reference")}
    assert radii == {"tiny": 0.0065, "quick": 0.006, "standard": 0.005, "fine": 0.0035, "reference": 0.00175}


def test_a_segment_keeps_the_grain_and_time_step_on_a_small_bed():
    part = segment(0.26, 0.0105, width=0.08, settle_time=0.05)
    paper = get_fidelity("paper")
    assert part.name == "paper-segment"
    assert (part.particle_radius, part.youngs_modulus, part.rayleigh_fraction) == (
        paper.particle_radius,
        paper.youngs_modulus,
        paper.rayleigh_fraction,
    )
    dims = part.bed_dims(WheelGeometry(), math.pi, 0.01)
    assert dims.length == pytest.approx(0.26) and dims.depth == pytest.approx(0.0105)
    assert dims.width == pytest.approx(0.08 + 8 * paper.particle_radius)


def _grid(log: Path) -> tuple[int, int, int] | None:
    m = re.search(r"(\d+) by (\d+) by (\d+) MPI processor grid", log.read_text(errors="replace"))
    return tuple(int(v) for v in m.groups()) if m else None


@pytest.mark.solver
@pytest.mark.skipif(shutil.which("mpirun") is None, reason="needs mpirun (openmpi-bin)")
def test_a_slice_of_the_paper_scene_runs_on_two_ranks_split_along_x(tmp_path):
    """A 0.26 m bed segment of paper grains (about 5 k), settled and driven on 2 ranks.

    The wheel spans both ranks' halves of the box. The wheel deck then runs
    again on 1 rank from the same bed: the mesh forces summed over two ranks
    must match one rank's (a rank that lost the wheel's contacts would not).
    """
    from gslrun.model.run_spec import RunSpec
    from gslrun.run.wheel_run import WheelRunSpec

    # a shallow bed needs no quiet settling to show that the ranks work together
    fid = segment(0.26, 0.0105, width=0.08, settle_time=0.05).with_changes(settle_ke_per_grain=1e-3)
    run = RunSpec(
        gravity=9.81,
        theta_deg=0.0,
        omega=math.pi,
        wheel=WheelGeometry(),
        sink_time=0.02,
        drive_time=0.005,
        output_interval=0.001,
    )
    spec = WheelRunSpec(run, load_material(FJS1), fid)
    beds = tmp_path / "beds"
    two = run_on_cached_bed(spec, tmp_path / "two", beds, LaunchProfile(ranks=2, timeout_s=240))
    one = run_on_cached_bed(spec, tmp_path / "one", beds, LaunchProfile(ranks=1, timeout_s=240))

    # the decomposition: 2 slabs along x, in the bed deck and the wheel deck
    assert _grid(Path(two.metadata["bed"]["folder"]) / "log.liggghts") == (2, 1, 1)
    assert _grid(two.case_dir / "log.liggghts") == (2, 1, 1)
    assert _grid(one.case_dir / "log.liggghts") == (1, 1, 1)
    # the wheel straddles the slab boundary at the box's middle
    x0, r_out = two.metadata["placement"]["x0"], WheelGeometry().outer_radius
    assert x0 - r_out < 0.13 < x0 + r_out
    meta = two.metadata
    assert meta["ranks"] == 2 and meta["grains_lost"] == 0 and one.metadata["ranks"] == 1
    assert 3000 < meta["particle_count"] < 8000
    assert meta["hub_mass"] == pytest.approx(WheelGeometry().mass, rel=1e-6)
    # the wheel mesh met the soil: it carries load at the end (N; its weight is 29 N)
    s2, s1 = (pd.read_csv(r.case_dir / "series.csv") for r in (two, one))
    assert len(s2) == len(s1) >= 3
    assert s2["Fz"].iloc[-1] > 1.0
    # and two ranks give one rank's run: same forces, same path (rounding only)
    assert s2["Fz"].to_numpy() == pytest.approx(s1["Fz"].to_numpy(), rel=1e-3)
    assert s2["Fx"].to_numpy() == pytest.approx(s1["Fx"].to_numpy(), rel=1e-3, abs=1e-3)
    assert s2["z"].to_numpy() == pytest.approx(s1["z"].to_numpy(), abs=1e-8)
