"""The estimate's solver figures are data (studies/machines/), and learn from finished runs."""

import pytest

from gslrun.batch import estimate
from gslrun.errors import ConfigError
from gslrun.io.shipped import shipped_dir


def test_the_shipped_machine_file_is_what_the_estimate_uses():
    shipped = estimate.load_measured(shipped_dir("studies") / "machines" / "reference.yaml")
    assert shipped == estimate.MEASURED
    assert shipped.psteps_per_cpu_s == 2.29e6 and shipped.efficiency_2 == 0.98


@pytest.mark.parametrize(
    "change, field",
    [
        ({"psteps_per_cpu_s": -1}, "psteps_per_cpu_s"),
        ({"memory_base_mb": "big"}, "memory_base_mb"),
        ({"efficiency_2": 3.0}, "efficiency_2"),
        ({"extra": 1}, "exactly the fields"),
    ],
)
def test_a_bad_machine_file_is_refused_naming_the_field(tmp_path, change, field):
    import yaml

    data = yaml.safe_load((shipped_dir("studies") / "machines" / "reference.yaml").read_text())
    data.update(change)
    path = tmp_path / "m.yaml"
    path.write_text(yaml.safe_dump(data))
    with pytest.raises(ConfigError, match=field):
        estimate.load_measured(path)


def test_finished_runs_replace_the_throughput_by_their_median_on_one_rank():
    runs = [{"ranks": 1, "particle_steps_per_cpu_s": r} for r in (1e6, 3e6, 2e6)]
    runs += [{"ranks": 2, "particle_steps_per_cpu_s": 9e6}, {"ranks": 1, "particle_steps_per_cpu_s": None}]
    got = estimate.learned(runs)
    assert got.psteps_per_cpu_s == 2e6 and "3 finished run(s)" in got.scene
    assert got.efficiency_2 == estimate.MEASURED.efficiency_2  # what one rank cannot tell stays measured
    assert estimate.learned([]) == estimate.MEASURED
    assert estimate.core_hours(2e6 * 3600, 1, got) == pytest.approx(1.0)
