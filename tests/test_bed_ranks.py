"""A bed settled on 2 ranks pours the grains a 1-rank bed pours (real solver, tiny beds).

LIGGGHTS' insert/pack places no grain across the boundary between two ranks'
slabs; a bed poured from grains placed on 2 ranks kept a loose band there,
3.4-4.7 % below the rest of the bed in solid fraction (four 10 mm lunar beds,
docs/results/grain-size.md, "Beds settled on several ranks"), under the wheel's steady
window. So a bed's grains are placed on one rank whatever the profile
(templates/bed_insert.j2), and only the pour and the settling use its ranks.
"""

import re

import pytest
from test_bed_integrity import _bed_spec

from gslrun.batch import bedcache
from gslrun.run.bed import DATA, read_data_atoms
from gslrun.run.engine import LaunchProfile

pytestmark = pytest.mark.solver

INSERTED = re.compile(r"inserted (\d+) particle templates \(mass (\S+)\)")


def _grid(log: str) -> str:
    return re.search(r"(\d+ by \d+ by \d+) MPI processor grid", log).group(1)


def test_the_grains_are_placed_on_one_rank_and_poured_on_two(tmp_path):
    one = bedcache.get_bed(_bed_spec(), tmp_path / "one", LaunchProfile(ranks=1, timeout_s=300))
    two = bedcache.get_bed(_bed_spec(), tmp_path / "two", LaunchProfile(ranks=2, timeout_s=300))
    placed_one, placed_two = ((bed.folder / "bed_insert.log.liggghts").read_text() for bed in (one, two))
    assert _grid(placed_two) == "1 by 1 by 1"
    assert _grid((two.folder / "log.liggghts").read_text()) == "2 by 1 by 1"
    # the same grains, to the last digit of their mass, whatever the ranks that pour them
    assert INSERTED.search(placed_one).groups() == INSERTED.search(placed_two).groups()
    assert two.n_grains == one.n_grains
    # and the bed is as dense where the slabs meet as elsewhere: the grains' volume in
    # the middle twentieth of its length, over a twentieth of the whole (cut along x on
    # 2 ranks, grains placed on 2 ranks left 0.90-0.92 there in these tiny beds, seeds 1-3;
    # placed on one, 1.02-1.07)
    length = two.meta["inputs"]["dims"]["length"]
    soil = read_data_atoms((two.folder / DATA).read_text())
    soil = soil[soil["type"] == 1]
    volume = soil["diameter"] ** 3
    middle = volume[(soil["x"] - length / 2).abs() < length / 40].sum() / volume.sum()
    assert middle * 20 > 0.96
    assert not (two.folder / "inserted.restart").exists(), "the placed grains are scratch"
