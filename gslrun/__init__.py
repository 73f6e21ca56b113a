"""gslrun: granular-scaling-law studies of rover wheels, driving LIGGGHTS."""

__version__ = "0.1.0"

# The fidelity presets live in presets.py and paper_scene.py, outside
# fidelity.py (whose code keys every cached run); importing the package adds
# them to fidelity.PRESETS, coarsest first.
from . import paper_scene as _paper_scene  # noqa: E402
from . import presets as _presets  # noqa: E402

_presets.register()
_paper_scene.register()
