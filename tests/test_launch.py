"""The drive may start at a slip instead of from rest (`launch: {slip: ...}`):
the same dimensionless state for a GSL test and its target, in the deck only when asked."""

import math
from pathlib import Path

import pandas as pd
import pytest
from conftest import FJS1, run_on_cached_bed, tiny_drive_context

from gslrun.errors import ConfigError
from gslrun.model.geometry import WheelGeometry
from gslrun.model.materials import load_material
from gslrun.model.presets import get_fidelity
from gslrun.model.run_spec import RunSpec
from gslrun.plan.study import load_study
from gslrun.run import wheel_run
from gslrun.scene import decks

ROOT = Path(__file__).resolve().parents[1]


def _study(tmp_path, launch: str) -> Path:
    text = (
        (ROOT / "studies" / "quick.yaml").read_text().replace("materials/", str(ROOT / "studies" / "materials") + "/")
    )
    path = tmp_path / "s.yaml"
    path.write_text(text + launch)
    return path


def test_a_gsl_test_starts_at_the_slip_of_its_target(tmp_path):
    study = load_study(_study(tmp_path, "launch: {slip: 0.25}\n"), tmp_path / "out")
    case = study.cases[0]
    runs = [case.target, *case.tests.values()]
    assert all(r.launch_slip == 0.25 for r in runs)
    # V0 / (omega D/2) is the same number, so V0 scales like omega D: as the GSL maps speeds
    speeds = [(1 - r.launch_slip) * r.omega * r.wheel.diameter / 2 for r in runs]
    for r, v in zip(runs, speeds):
        assert v / (r.omega * r.wheel.diameter / 2) == pytest.approx(0.75)


def test_a_study_without_it_starts_from_rest(tmp_path):
    study = load_study(_study(tmp_path, ""), tmp_path / "out")
    assert all(c.target.launch_slip == 1.0 for c in study.cases)


def test_a_slip_outside_0_1_is_refused_by_name(tmp_path):
    from gslrun.errors import ConfigError as Err

    with pytest.raises(Err, match="launch.slip"):
        load_study(_study(tmp_path, "launch: {slip: 1.5}\n"), tmp_path / "out")
    with pytest.raises(ConfigError, match="launch_slip"):
        RunSpec(
            gravity=1.6,
            theta_deg=0,
            omega=3.0,
            wheel=WheelGeometry(),
            sink_time=0.1,
            drive_time=0.1,
            output_interval=0.01,
            launch_slip=-0.1,
        )


def test_the_deck_sets_the_axle_speed_only_when_launched():
    fid = get_fidelity("tiny")
    rest = decks.render_text("wheel_drive.j2", tiny_drive_context(fid, omega=7.7, sink_time=0.1))
    assert "velocity hub set" not in rest.split("variable free equal 1")[1]
    ctx = tiny_drive_context(fid, omega=7.7, sink_time=0.1)
    ctx.update(launch_slip=0.2, launch_speed=0.8 * 7.7 * 0.075)
    launched = decks.render_text("wheel_drive.j2", ctx).split("variable free equal 1")[1]
    line = next(ln for ln in launched.splitlines() if ln.startswith("velocity hub set"))
    assert float(line.split()[3]) == pytest.approx(0.8 * 7.7 * 0.075, rel=1e-6)


def test_a_run_from_rest_keeps_the_key_it_had():
    run = RunSpec(
        gravity=1.6,
        theta_deg=0,
        omega=3.0,
        wheel=WheelGeometry(),
        sink_time=0.1,
        drive_time=0.1,
        output_interval=0.01,
    )
    spec = wheel_run.WheelRunSpec(run, load_material(FJS1), get_fidelity("tiny"))
    assert "launch_slip" not in spec.inputs()


@pytest.mark.solver
def test_a_launched_wheel_starts_the_drive_at_that_speed(tmp_path):
    """Real LIGGGHTS, tiny bed: the first sample of a launch at slip 0.2 moves near 0.8 omega D/2,
    where the same run from rest has barely started."""
    omega, wheel = math.pi, WheelGeometry()
    first = {}
    for slip in (1.0, 0.2):
        run = RunSpec(
            gravity=1.635,
            theta_deg=0,
            omega=omega,
            wheel=wheel,
            sink_time=0.1,
            drive_time=0.05,
            output_interval=0.01,
            launch_slip=slip,
        )
        spec = wheel_run.WheelRunSpec(run, load_material(FJS1), get_fidelity("tiny"))
        res = run_on_cached_bed(spec, tmp_path / f"s{slip}", tmp_path / "beds")
        first[slip] = float(pd.DataFrame(res.series)["s"].iloc[0])
    assert first[0.2] == pytest.approx(0.2, abs=0.1), first
    assert first[1.0] > 0.6, first
