"""The shipped FJS-1 is the soil its provenance record says the search found."""

import math
from pathlib import Path

import pytest

from gslrun.calibration import search
from gslrun.io.yamlio import load_yaml
from gslrun.model.materials import load_material

SHIPPED = Path(__file__).resolve().parents[1] / "studies" / "materials" / "fjs1.yaml"


@pytest.fixture(scope="module")
def record():
    data = load_yaml(SHIPPED)
    assert "provenance" in data, f"{SHIPPED} carries no provenance record of its calibration"
    return data, load_material(SHIPPED)


def test_contact_values_are_the_chosen_evaluation(record):
    data, mat = record
    prov = data["provenance"]
    chosen = prov["evaluations"][prov["best_index"]]
    assert not chosen.get("failed") and chosen.get("settled", True)
    p = chosen["parameters"]
    assert mat.soil_soil.sliding_friction == pytest.approx(p["sliding_friction"], rel=1e-9)
    assert mat.soil_soil.rolling_friction == pytest.approx(p["rolling_friction"], rel=1e-9)
    assert mat.cohesion_energy_density == pytest.approx(p["cohesion_energy_density"], rel=1e-9)


def test_the_reported_measurement_is_the_mean_of_its_packings(record):
    data, _ = record
    prov = data["provenance"]
    packs = prov["best_measured_packings"]
    assert len(packs) >= 2, "the shipped soil's figures must rest on at least 2 packings"
    for q in search.TARGETS:
        mean = sum(p[q] for p in packs) / len(packs)
        assert prov["best_measured"][q] == pytest.approx(mean, rel=1e-9)


def test_the_record_is_about_these_targets_and_this_rolling_model(record):
    data, mat = record
    prov = data["provenance"]
    targets = search.targets_of(mat)
    chosen = prov["evaluations"][prov["best_index"]]
    for q in search.TARGETS:
        assert prov["tolerances"][q] == pytest.approx(search.tolerances(targets)[q])
    # within_tolerance is what the errors say, not a hand-set flag
    errs = [(prov["best_measured"][q] - targets[q]) / prov["tolerances"][q] for q in search.TARGETS]
    assert prov["best_within_tolerance"] == all(abs(e) <= 1 for e in errs)
    assert prov["rolling_model"] == mat.rolling_model
    assert math.isfinite(chosen["misfit"])


def test_every_tuned_value_says_it_was_tuned(record):
    _, mat = record
    for key in ("soil_soil.sliding_friction", "soil_soil.rolling_friction", "cohesion.energy_density"):
        assert "tuned" in mat.sources[key]
