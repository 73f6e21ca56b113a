"""compare's cohesion table on synthetic series (pure: no solver)."""

import numpy as np
import pandas as pd
import pytest

from gslrun.analysis import cohesion_report
from gslrun.law import bond
from gslrun.plan.study import load_study


def _series(h):
    t = np.linspace(0, 1, 50)
    return pd.DataFrame({"t": t, "s": 0.2, "h": h, "P": 1.0, "V": 0.05})


def test_the_table_gives_c_over_p_for_target_and_test(write_study):
    study = load_study(write_study())
    done = {}
    for case in study.cases:
        done[case.target] = _series(0.01)
        done[case.tests["gsl"]] = _series(0.01)
    table = cohesion_report.cohesion_table(study, done)
    c_ref, _ = cohesion_report.calibrated_cohesion(study)
    assert set(table["run"]) == {"target", "test gsl"}
    for _, row in table.iterrows():
        spec = next(s for s in done if s.gravity == row["gravity"])
        p = bond.ground_pressure(spec.wheel.mass, spec.gravity, spec.wheel.width, spec.wheel.diameter, 0.01)
        scaled = c_ref * row["gravity"] / study.material.reference_gravity
        assert row["c_over_p"] == pytest.approx(scaled / p)
        assert row["c_over_p_unscaled"] == pytest.approx(c_ref / p)
    # with the cohesion scaled by g, target and test share c / p; a fixed one does not
    by_run = table.groupby("run").mean(numeric_only=True)
    assert by_run.loc["target", "c_over_p"] == pytest.approx(by_run.loc["test gsl", "c_over_p"])
    assert by_run.loc["target", "c_over_p_unscaled"] == pytest.approx(6 * by_run.loc["test gsl", "c_over_p_unscaled"])
    assert "c_over_p" in cohesion_report.markdown(study, table)


def test_a_run_without_sinkage_has_no_row(write_study):
    study = load_study(write_study())
    done = {case.target: _series(0.0) for case in study.cases}
    assert cohesion_report.cohesion_table(study, done).empty


def test_the_report_names_a_measured_lunar_k_c_where_it_replaces_the_law(write_study):
    fixed = load_study(write_study({"fidelity": "standard", "cohesion": {"scales_with_gravity": False}}))
    text = cohesion_report.markdown(fixed, pd.DataFrame())
    assert "k_c is the one measured" in text and "3e+05 J/m3 at 1.635 m/s2" in text
    # the shipped entry was measured at fixed E: a study softening its grains with g has the law's k_c
    softened = load_study(
        write_study(
            {
                "fidelity": {"preset": "standard", "stiffness_scales_with_gravity": True},
                "cohesion": {"scales_with_gravity": False},
            },
            name="softened.yaml",
        )
    )
    assert "k_c is the one measured" not in cohesion_report.markdown(softened, pd.DataFrame())
    similar = load_study(write_study({"fidelity": "standard"}, name="similar.yaml"))
    assert "measured" not in cohesion_report.markdown(similar, pd.DataFrame()).split("Ground pressure")[0].replace(
        "measured by the calibration", ""
    )
