"""compare.bias_summary: the common-bias sentence says only what its table holds."""

import math

import pandas as pd

from gslrun.analysis.compare import bias_summary


def _table(conditions: int, scatter: float) -> pd.DataFrame:
    return pd.DataFrame(
        [
            {
                "method": "gsl",
                "metric": "s",
                "scope": "all",
                "conditions": conditions,
                "left_out": 0,
                "bias": -0.11,
                "bias_ci95": 0.074,
                "t95": 4.3,
                "dof": 2,
                "seeds_common": 3,
                "scatter_sd": scatter,
                "spread_sd": scatter,
                "noise_sd": scatter,
                "conditions_excluding_bias": 0,
            }
        ]
    )


def test_one_condition_has_no_scatter_clause_with_empty_numbers():
    line = bias_summary(_table(1, math.nan))
    assert "over 1 condition:" in line and "-0.11" in line
    assert "scatter" not in line and "by  (" not in line


def test_several_conditions_say_how_they_scatter():
    line = bias_summary(_table(2, 0.04))
    assert "over 2 conditions" in line and "scatter around it by 0.04" in line
