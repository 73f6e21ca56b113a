"""How a wheel deck's box is cut between MPI ranks (LIGGGHTS' `processors` grid).

LIGGGHTS cuts the box into equal slabs once and never rebalances
(processors.html: no load balancing on the fly). A bed that is all active
is uniform along x, so slabs along x, the long side, hold equal work. A
scene with a frozen far field is not: its work (and, where the far field is
parked, all its grains) sits in a window that travels with the wheel along
x, and an x slab holds all of it or none. Measured on a 3.5 mm lunar run on
2 ranks cut along x (docs/results/speed-and-cost.md, "Ranks on a travelling window"):
one rank held every grain for 39 % of the steps, at 43-56 ms a step,
against 37-42 ms while the wheel sat across the cut; on the standard scene
the cut across the width made a 2-rank run 1.44 times faster.

So a windowed scene is cut across its width: the wheel runs along the
middle of the bed, so slabs in y hold equal shares at every moment. A slab
is kept at least :data:`MIN_SLAB_CUTOFFS` neighbour cutoffs wide (thinner
ones would be mostly ghost grains); ranks beyond that go to x, where they
idle part of the time.
"""

from __future__ import annotations

__all__ = ["MIN_SLAB_CUTOFFS", "wheel_grid", "wheel_grid_for"]

#: The thinnest y slab, in neighbour cutoffs (largest grain diameter plus the skin):
#: a slab then has at most 2/3 of its own grains again as ghosts across its two faces.
MIN_SLAB_CUTOFFS = 3.0


def wheel_grid(ranks: int, bed_width: float, cutoff: float, windowed: bool) -> tuple[int, int, int]:
    """The (Px, Py, Pz) grid of a wheel deck on ``ranks`` ranks."""
    if ranks < 1:
        raise ValueError(f"ranks must be 1 or more, not {ranks}")
    if not windowed:
        return (ranks, 1, 1)
    across = max(
        p for p in range(1, ranks + 1) if ranks % p == 0 and (p == 1 or bed_width / p >= MIN_SLAB_CUTOFFS * cutoff)
    )
    return (ranks // across, across, 1)


def wheel_grid_for(fidelity, ranks: int, bed_width: float, windowed: bool) -> tuple[int, int, int]:
    """:func:`wheel_grid` with the fidelity's neighbour cutoff (largest grain diameter plus the skin)."""
    return wheel_grid(ranks, bed_width, 2 * fidelity.max_radius + fidelity.skin, windowed)
