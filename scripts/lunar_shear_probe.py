"""Direct shear of a material at another gravity, stresses scaled with it (a probe, not a test).

Under the GSL every stress scales with g, so a soil that is similar at two
gravities has c(g) = c(g_ref) g / g_ref and the same phi. SJKR cohesion with a
fixed Young's modulus need not be: its force follows the contact area, which
follows the load like F^(2/3).

The shear runs at the lab's rate times sqrt(g / g_earth) (and its times by
the inverse), as the GSL scales a test's clock: the soil is rate-sensitive
(docs/reference/calibration-tests.md, "Numbers the decks fix, and why"), and at the lab's 20 mm/s under a sixth of
the stress the inertial number would be sqrt(6) times the lab's. ``lab``
as the sixth argument keeps the lab's rate (the first probes did). Any
FIELD=VALUE after it changes a field of the fidelity preset, as `wheel-run
--set` does (e.g. stiffness_scales_with_gravity=true for the E ~ g soil).

usage: python scripts/lunar_shear_probe.py MATERIAL OUT GRAVITY [fidelity] [seed] [scaled|lab] [FIELD=VALUE ...]

PROBE_SLOTS (default 2) is how many of its LIGGGHTS cases run at once.
"""

import json
import os
import sys
from pathlib import Path

from gslrun.calibration.runner import Slots, evaluate
from gslrun.calibration.settings import DEFAULT_NORMAL_STRESSES, EARTH_G, settings_for
from gslrun.io.yamlio import parse_assignments
from gslrun.model.materials import load_material
from gslrun.model.presets import get_fidelity
from gslrun.run.engine import LaunchProfile

material_file, out, gravity = sys.argv[1], sys.argv[2], float(sys.argv[3])
preset = sys.argv[4] if len(sys.argv) > 4 else "standard"
fidelity = get_fidelity(preset).with_named_changes(parse_assignments(sys.argv[7:], where="overrides"))
seed = int(sys.argv[5]) if len(sys.argv) > 5 else 0
rate = sys.argv[6] if len(sys.argv) > 6 else "scaled"
stresses = tuple(s * gravity / EARTH_G for s in DEFAULT_NORMAL_STRESSES)
lab = settings_for(fidelity)
clock = (EARTH_G / gravity) ** 0.5 if rate == "scaled" else 1.0  # test time per lab time
settings = settings_for(
    fidelity,
    normal_stresses=stresses,
    gravity=gravity,
    seed_offset=seed,
    shear_velocity=lab.shear_velocity / clock,
    servo_vel_cap=lab.servo_vel_cap / clock,
    consolidate_time=lab.consolidate_time * clock,
    output_every=lab.output_every * clock,
)
# for_fidelity: the preset's grain entry and its measured lunar k_c (cohesion.measured_at), if any
ev = evaluate(
    load_material(Path(material_file)).for_fidelity(fidelity),
    settings,
    Path(out),
    Slots(int(os.environ.get("PROBE_SLOTS", "2"))),
    LaunchProfile(ranks=1, timeout_s=7200),
)
fit = ev.peak_fit
print(
    json.dumps(
        {
            "gravity": gravity,
            "rate": rate,
            "overrides": sys.argv[7:],
            "youngs_modulus": settings.youngs_modulus,
            "shear_velocity": settings.shear_velocity,
            "normal_stresses": stresses,
            "cohesion_pa": fit.cohesion,
            "friction_angle_deg": fit.friction_angle,
            "r_squared": fit.r_squared,
            "cohesion_scaled_to_earth_pa": fit.cohesion * EARTH_G / gravity,
        }
    )
)
