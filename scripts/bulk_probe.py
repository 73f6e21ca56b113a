"""One loose-pour bulk density test of a material with changed contact values (a probe, not a test).

usage: python scripts/bulk_probe.py MATERIAL OUT [mu=..] [mur=..] [kc=..] [pd=..] [seed=..] [fidelity=..]
Prints the bulk density as JSON. Used for docs/explanation/cohesion-under-gravity.md, "Cohesion after the pour":
    python scripts/bulk_probe.py studies/materials/fjs1-search-epsd2.yaml runs/probe mu=0.4 mur=0.45 kc=0 seed=1
"""

import dataclasses
import json
import sys
import time
from pathlib import Path

from gslrun.calibration.runner import Slots, run_bulk_density
from gslrun.calibration.settings import settings_for
from gslrun.model.materials import load_material
from gslrun.run.engine import LaunchProfile

material_file, out = sys.argv[1:3]
kw = dict(a.split("=", 1) for a in sys.argv[3:])
material = load_material(Path(material_file)).with_contact(
    sliding_friction=float(kw["mu"]) if "mu" in kw else None,
    rolling_friction=float(kw["mur"]) if "mur" in kw else None,
    cohesion_energy_density=float(kw["kc"]) if "kc" in kw else None,
)
settings = settings_for(kw.get("fidelity", "standard"), seed_offset=int(kw.get("seed", 0)))
if "pd" in kw:  # a wider or narrower size spread than the preset's
    settings = dataclasses.replace(
        settings, fidelity=dataclasses.replace(settings.fidelity, polydispersity=float(kw["pd"]))
    )
start = time.time()
result = run_bulk_density(material, settings, Path(out), Slots(1), LaunchProfile(ranks=1, timeout_s=5400))
print(
    json.dumps(
        {"params": kw, "bulk_density": result["bulk_density"]["bulk_density"], "wall_s": round(time.time() - start, 1)}
    )
)
