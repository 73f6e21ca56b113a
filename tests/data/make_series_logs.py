"""Make the canned solver output that tests/test_series.py parses, from real runs.

    nice -n 19 .venv/bin/python tests/data/make_series_logs.py

Runs the wheel deck with the Debian ``liggghts`` binary on the tiny preset
(Earth gravity, flat, the paper's wheel, a short sink-in and drive) twice on
one freshly settled short bed: once as it is, on a bed so short that the
wheel reaches its far end before the drive time is up (a real
``GSLRUN_STOP=end_of_bed``), and once with a soil kinetic-energy limit so
low that the deck's own check stops it (a real ``GSLRUN_BLOWUP``).
It writes next to itself:

- ``wheel_series.txt``: the deck's ``fix print`` table (``series.txt``) as the solver wrote it;
- ``wheel_log.txt``: the run's whole log (``stdout.txt``: LIGGGHTS' own lines, thermo blocks
  and the deck's ``GSLRUN_*`` markers), which :func:`gslrun.io.series.parse_log` reads;
- ``wheel_blowup_log.txt``: the stopped run's whole log;
- ``wheel_surface.csv``: the settled surface under the wheel's track the run used;
- ``wheel_series.csv``: the tidy series :func:`gslrun.run.wheel_run.run_wheel` made of them;
- ``wheel_run.json``: the numbers the parsers need (time step, omega, D, grains) and how the files were made.

The files are small (a run of half a second); regenerate them whenever the deck's output changes
(tests/test_series.py then checks the parsers against the new output).
"""

from __future__ import annotations

import json
import math
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent.parent
sys.path.insert(0, str(ROOT))

from gslrun.batch.bedcache import bed_of_run  # noqa: E402
from gslrun.errors import SolverBlowUp  # noqa: E402
from gslrun.model.geometry import WheelGeometry  # noqa: E402
from gslrun.model.materials import load_material  # noqa: E402
from gslrun.model.presets import get_fidelity  # noqa: E402
from gslrun.model.run_spec import RunSpec  # noqa: E402
from gslrun.run.engine import STDOUT_NAME, LaunchProfile  # noqa: E402
from gslrun.run.wheel_run import WheelRunSpec, run_wheel  # noqa: E402

GRAVITY = 9.81
OMEGA = math.pi * math.sqrt(6)  # rad/s: the paper's slow lunar case (pi) as its Earth test (alpha = 6)
SINK, DRIVE = 0.1, 0.4  # s
BED_LENGTH = 0.34  # m: the shortest bed the tiny preset allows is 0.332 m; the wheel meets its end


def spec(**scene) -> WheelRunSpec:
    """The logs' wheel run; ``scene``: the WheelRunSpec's own knobs (ke_blowup_factor, ...)."""
    fid = get_fidelity("tiny")
    run = RunSpec(
        gravity=GRAVITY,
        theta_deg=0.0,
        omega=OMEGA,
        wheel=WheelGeometry(),
        sink_time=SINK,
        drive_time=DRIVE,
        output_interval=fid.output_interval,
    )
    material = load_material(ROOT / "studies" / "materials" / "fjs1.yaml")
    return WheelRunSpec(run, material, fid, bed_length=BED_LENGTH, **scene)


def main() -> int:
    profile = LaunchProfile(ranks=1, timeout_s=900)
    with tempfile.TemporaryDirectory(prefix="gslrun-series-logs-") as tmp:
        tmp = Path(tmp)
        start = time.perf_counter()
        bed, _ = bed_of_run(spec(), tmp / "beds", profile)  # both runs drive on this bed
        result = run_wheel(spec(), tmp / "run", bed, profile)
        run = tmp / "run"
        try:
            run_wheel(spec(ke_blowup_factor=1e-9), tmp / "blowup", bed, profile)
        except SolverBlowUp as err:
            blowup = err.kind
        else:
            raise SystemExit("the run with a tiny kinetic-energy limit did not blow up")
        shutil.copyfile(run / "series.txt", HERE / "wheel_series.txt")
        shutil.copyfile(run / STDOUT_NAME, HERE / "wheel_log.txt")
        shutil.copyfile(tmp / "blowup" / STDOUT_NAME, HERE / "wheel_blowup_log.txt")
        shutil.copyfile(run / "surface.csv", HERE / "wheel_surface.csv")
        shutil.copyfile(run / "series.csv", HERE / "wheel_series.csv")
        meta = result.metadata
        version = (
            subprocess.run(
                ["dpkg-query", "-W", "-f", "${Version}", "liggghts"], capture_output=True, text=True
            ).stdout.strip()
            or None
        )
        facts = {
            "made_by": "tests/data/make_series_logs.py",
            "made_at": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()),
            "liggghts_debian_package": version,
            "preset": "tiny",
            "gravity": GRAVITY,
            "theta_deg": 0.0,
            "omega": OMEGA,
            "diameter": result.metadata["inputs"]["wheel"]["diameter"],
            "sink_time": SINK,
            "drive_time": DRIVE,
            "bed_length": BED_LENGTH,
            "timestep": meta["timestep"],
            "n_grains": meta["particle_count"],
            "hub_mass": meta["hub_mass"],
            "rayleigh_fraction": meta["rayleigh_fraction"],
            "blowup_kind": blowup,
            "wall_s": round(time.perf_counter() - start, 1),
        }
        (HERE / "wheel_run.json").write_text(json.dumps(facts, indent=2, sort_keys=True) + "\n")
    for name in (
        "wheel_series.txt",
        "wheel_log.txt",
        "wheel_blowup_log.txt",
        "wheel_surface.csv",
        "wheel_series.csv",
        "wheel_run.json",
    ):
        print(f"{HERE / name}: {(HERE / name).stat().st_size} bytes")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
