"""The pairing behind the "what the scaling adds" table of docs/results/scaled-wheels.md (scripts/scaled_vs_control.py)."""

import pandas as pd
import pytest
from scaled_vs_control import added_error  # scripts/: tests/conftest.py puts it on the path


def _errors(rows):
    return pd.DataFrame(rows, columns=["method", "omega", "theta_deg", "seed", "metric", "steady_predicted"])


def test_added_error_is_the_scaled_prediction_minus_the_controls_of_the_same_seed():
    errors = _errors(
        [
            ("gsl", 3.14, 0.0, 1, "s", -0.10),
            ("gsl_g0.5", 3.14, 0.0, 1, "s", -0.07),
            ("gsl", 3.14, 0.0, 2, "s", -0.05),
            ("gsl_g0.5", 3.14, 0.0, 2, "s", -0.04),
            ("gsl", 3.14, 10.0, 1, "s", 0.01),
            ("gsl_g0.5", 3.14, 10.0, 1, "s", 0.05),
        ]
    )
    added = added_error(errors, "gsl").set_index(["theta_deg", "seed"])["added"]
    assert added.loc[(0.0, 1)] == pytest.approx(0.03, abs=1e-12)
    assert added.loc[(0.0, 2)] == pytest.approx(0.01, abs=1e-12)
    assert added.loc[(10.0, 1)] == pytest.approx(0.04, abs=1e-12)
    assert "gsl" not in set(added_error(errors, "gsl")["method"])


def test_a_seed_without_its_control_or_with_a_failed_test_is_left_out():
    errors = _errors(
        [
            ("gsl", 3.14, 0.0, 1, "s", -0.10),
            ("gsl_g0.5", 3.14, 0.0, 1, "s", -0.07),
            ("gsl_g0.5", 3.14, 0.0, 2, "s", -0.04),  # seed 2: no control finished
            ("gsl", 3.14, 0.0, 3, "s", -0.09),
            ("gsl_g0.5", 3.14, 0.0, 3, "s", float("nan")),  # seed 3: test failed
        ]
    )
    added = added_error(errors, "gsl")
    assert list(added["seed"]) == [1]
