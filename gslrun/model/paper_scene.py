"""The paper's own scene: its grain, its soil box, and the ``paper`` fidelity preset.

Source: Omura & Ishigami, the paper in ``/work/shared/paper/``
(``omura-ishigami-gsl-slopes.txt``). This module is the one place that holds
the paper's grain; the preset table (``gslrun presets``, docs/reference/presets.md)
and the cost estimate (``gslrun sweep --dry-run``) read it from here.

The preset table (:mod:`gslrun.model.presets`) lists the ``paper`` preset built here.
"""

from __future__ import annotations

from dataclasses import dataclass

from .fidelity import Fidelity
from .geometry import WheelGeometry

__all__ = ["PAPER_GRAIN_DIAMETER", "PAPER_BOX", "PaperBox", "PAPER"]

#: Mean DEM grain (parcel) DIAMETER of the paper's wheel runs [m].
#: Sec. 3.2: "the particle diameter was set to the average grain size of
#: FJS-1", scaled up by f_CGM = 15 for the wheel runs; Sec. 4 (sinkage):
#: "the scaled-up grain size was approximately 3.5 mm". A diameter, so the
#: radius is 1.75 mm.
PAPER_GRAIN_DIAMETER = 3.5e-3


@dataclass(frozen=True)
class PaperBox:
    """The paper's sandbox [m] (Sec. 3.3: "2400 mm long, 200 mm wide, and 300 mm deep")."""

    length: float = 2.4
    width: float = 0.2
    depth: float = 0.3


PAPER_BOX = PaperBox()
#: The paper's wheel (Sec. 3.3: D = 150 mm, B = 80 mm): gslrun's default wheel.
_WHEEL = WheelGeometry()

#: The paper's scene for clusters: its grain and its box, the far field parked
#: as the studies' presets park it. The box is written in the preset's wheel units (bed width / B,
#: depth / D, a minimum length in D), so the paper's wheel gets exactly
#: 2.4 x 0.2 x 0.3 m; a GSL test with gamma != 1 gets the box scaled with its
#: wheel. Values not from the paper are marked assumed.
PAPER = Fidelity(
    name="paper",
    particle_radius=PAPER_GRAIN_DIAMETER / 2,
    polydispersity=0.1,  # assumed: as every preset (radii r(1-p), r, r(1+p)); the paper gives one size
    # assumed: the 7 mm scene's (the reference preset until 2026-12-23); the paper's Table 2 is not in our copy
    youngs_modulus=2e7,
    rayleigh_fraction=0.15,  # as the 7 mm scene (dt / t_R of the smallest grain)
    bed_width_factor=round(PAPER_BOX.width / _WHEEL.width, 9),  # 0.2 m / 0.08 m
    bed_depth_factor=round(PAPER_BOX.depth / _WHEEL.diameter, 9),  # 0.3 m / 0.15 m
    output_interval=0.005,
    max_bed_length=PAPER_BOX.length,
    min_bed_length_factor=round(PAPER_BOX.length / _WHEEL.diameter, 9),  # always the full 2.4 m
    # assumed: the 0.4 s of the 0.075 m deep standard bed, times sqrt(0.3 / 0.075)
    # (free fall time goes as the square root of the fill height); the deck
    # settles until the bed is quiet, for up to 3 times this
    settle_time=0.8,
    # assumed: the `standard` preset's window (soil beyond 0.5 D of the rim frozen and
    # parked; docs/results/presets.md, "Repeated runs": within the noise of the whole bed
    # integrated at the 10 mm grain); not shown at the paper's grain, whose runs are too
    # big for this machine (docs/results/speed-and-cost.md, "The paper-size scene")
    freeze_beyond=0.5,
)


def segment(
    length: float,
    depth: float,
    width: float | None = None,
    settle_time: float | None = None,
    freeze_beyond: float | None = None,
) -> Fidelity:
    """A piece of the paper scene: its grain, stiffness and time step on a shorter, shallower bed.

    For smoke tests and throughput measurements, never for results. The bed
    is ``length`` long (an end margin of 0.05 D beyond the wheel's own room:
    the wheel deck needs a grain's clearance from the end walls),
    ``depth`` deep and ``width`` wide (default: the paper's 0.2 m; at least
    the wheel plus four grains, as every preset). The settling time scales
    as the square root of the depth, as the preset's does, unless given.
    The whole segment is integrated unless ``freeze_beyond`` is given (the
    preset's is ``PAPER.freeze_beyond``): a short bed is mostly window, and
    the 2-rank tests cut it along x, as a bed without a window is cut.
    """
    wheel = _WHEEL
    changes = {
        "end_margin_factor": 0.05,
        "max_bed_length": length,
        "min_bed_length_factor": length / wheel.diameter,
        "bed_depth_factor": depth / wheel.diameter,
        "bed_width_factor": (PAPER_BOX.width if width is None else width) / wheel.width,
        "settle_time": settle_time if settle_time is not None else PAPER.settle_time * (depth / PAPER_BOX.depth) ** 0.5,
        "freeze_beyond": freeze_beyond,
    }
    return PAPER.with_named_changes(changes, where="paper segment").with_changes(name="paper-segment")
