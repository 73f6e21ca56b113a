"""gslrun: granular-scaling-law studies of rover wheels, driving LIGGGHTS."""

__version__ = "0.1.0"

# The `paper` fidelity preset lives in paper_scene.py, outside fidelity.py
# (whose code keys every cached run); importing the package adds it to
# fidelity.PRESETS.
from . import paper_scene as _paper_scene  # noqa: E402

_paper_scene.register()
