"""One wheel run outside a study (``gslrun wheel-run``, a developer's tool): its spec from options, then the run.

The options are refused by the study file's rules, and every number of the
decks checked, before a bed settles.
"""

from __future__ import annotations

import logging
from pathlib import Path

from ..io import shipped
from ..model.geometry import WheelGeometry
from ..model.materials import load_material
from ..model.presets import fidelity_with_settings, get_fidelity
from ..model.run_spec import RunSpec
from ..plan.study import check_run_options, omega_option
from ..plan.study_checks import check_deck_numbers, check_output_dir
from ..run import engine
from ..run.wheel_run import WheelRunSpec, run_summary, run_wheel
from .bedcache import bed_of_run


def spec_from_options(
    case: Path,
    beds: Path,
    *,
    fidelity: str,
    material: Path | None,
    gravity: float,
    theta: float,
    omega: str,
    mass: float | None,
    sink: float,
    drive: float,
    interval: float | None,
    seed: int,
    launch_slip: float,
    vtk: bool,
    assignments: list[str],
) -> WheelRunSpec:
    """The run's spec from ``gslrun wheel-run``'s options, each checked (and its folders) before anything runs."""
    check_output_dir(case, "--case")
    check_output_dir(beds, "--beds")
    omega_value = omega_option(omega)
    check_run_options(
        gravity=gravity, theta=theta, omega=omega_value, mass=mass, sink=sink, drive=drive, interval=interval, seed=seed
    )
    fid = fidelity_with_settings(get_fidelity(fidelity), assignments)
    wheel = WheelGeometry() if mass is None else WheelGeometry(mass=mass)
    run = RunSpec(
        gravity=gravity,
        theta_deg=theta,
        omega=omega_value,
        wheel=wheel,
        sink_time=sink,
        drive_time=drive,
        output_interval=interval or fid.output_interval,
        seed=seed,
        launch_slip=launch_slip,
    )
    soil = load_material(material or shipped.material_path()).for_fidelity(fid)
    spec = WheelRunSpec(run, soil, fid, write_vtk=vtk)
    check_deck_numbers("wheel-run", spec)  # every number of its decks LIGGGHTS can read, before a bed settles
    return spec


def run_one(spec: WheelRunSpec, case: Path, beds: Path, ranks: int) -> dict:
    """Run ``spec`` in ``case`` on its bed from ``beds``; the summary (grains, wall times, steady values)."""
    # progress on stderr from here on only: a refused run leaves the process's logging as it was
    logging.basicConfig(level=logging.INFO, format="%(message)s")
    profile = engine.LaunchProfile(ranks=ranks)
    bed, waited = bed_of_run(spec, beds, profile)
    result = run_wheel(spec, case, bed, profile, bed_wall_s=waited)
    steady = result.metadata["steady_state"]
    reached = {
        m: {"steady": steady[m]["steady"], "t_steady": steady[m]["t_steady"]} for m in ("s", "h", "P") if m in steady
    }
    return {**run_summary(result), "steady_state": reached}
