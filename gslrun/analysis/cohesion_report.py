"""compare's cohesion table: the soil's cohesion over each run's ground pressure.

The cohesion is the calibration's measured value (the material file's
provenance, at its reference gravity), or its target when the soil was not
calibrated. A soil whose cohesion scales with gravity is taken to carry
c * g / g_ref under gravity g: that is what the paper's constant-adhesion
model intends; an SJKR soil with k_c ~ g holds it only approximately (its
contact areas also depend on the load), which the table does not measure.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pandas as pd

from ..errors import ConfigError
from ..io import numbers, tables
from ..io.yamlio import load_yaml
from ..law import bond
from ..law.metrics import steady_mean
from ..model.run_spec import RunSpec
from ..plan.study import Study


def calibrated_cohesion(study: Study) -> tuple[float, str]:
    """(c [Pa] at the material's reference gravity, where the figure comes from)."""
    data = load_yaml(study.material_path) or {}
    prov = data.get("provenance") or {}
    measured = (prov.get("best_measured") or {}).get("cohesion")
    if measured is not None and not numbers.not_finite(measured):  # a NaN: no fit, the target stands
        try:
            value = numbers.real_value(measured)  # calibrate writes it in Pa
        except numbers.NumberError as err:
            raise ConfigError(f"{study.material_path}: provenance.best_measured.cohesion: {err}") from None
        n = len(prov.get("best_measured_packings") or [])
        return value, f"measured by the calibration (mean of {n} packings)"
    target = study.material.targets.get("cohesion")  # in Pa, its unit converted
    if target is not None:
        return target.value, "the calibration target (the soil was not calibrated)"
    return 0.0, "none given"


def _row(role: str, spec: RunSpec, series: pd.DataFrame, c_ref: float, study: Study) -> dict[str, Any] | None:
    mat = study.material
    h = steady_mean(series, "h")
    # the cohesion the contact law makes at this gravity (Material.macroscopic_cohesion_ratio)
    c = c_ref * mat.macroscopic_cohesion_ratio(spec.gravity, study.fidelity.youngs_ratio(spec.gravity, mat))
    try:
        p = bond.ground_pressure(spec.wheel.mass, spec.gravity, spec.wheel.width, spec.wheel.diameter, h)
    except ConfigError:
        return None  # no positive steady sinkage: no contact patch to speak of
    return {
        "omega": spec.omega,
        "theta_deg": spec.theta_deg,
        "run": role,
        "seed": spec.seed,
        "gravity": spec.gravity,
        "sinkage_mm": 1e3 * h,
        "ground_pressure_kpa": p / 1e3,
        "cohesion_kpa": c / 1e3,
        "c_over_p": c / p,
        # a physical cohesion keeps its Earth value under every gravity
        "c_over_p_unscaled": c_ref / p,
    }


def cohesion_table(study: Study, done: dict[RunSpec, pd.DataFrame]) -> pd.DataFrame:
    """Per condition: c / p of the target runs and of their GSL tests, means over seeds."""
    c_ref, _ = calibrated_cohesion(study)
    rows = []
    for case in study.cases:
        for role, spec in [("target", case.target)] + [(f"test {m}", s) for m, s in case.tests.items() if m == "gsl"]:
            if spec in done:
                row = _row(role, spec, done[spec], c_ref, study)
                if row:
                    rows.append(row)
    if not rows:
        return pd.DataFrame()
    df = pd.DataFrame(rows)
    keys = ["omega", "theta_deg", "run", "gravity"]
    out = df.groupby(keys, sort=True).mean(numeric_only=True).reset_index()
    out["seeds"] = df.groupby(keys, sort=True).size().to_numpy()
    return out.drop(columns=["seed"])


def markdown(study: Study, table: pd.DataFrame) -> str:
    c_ref, source = calibrated_cohesion(study)
    mat = study.material
    if mat.cohesion_gravity_exponent is not None:
        law = (
            f"its k_c is prescribed to go like g^{mat.cohesion_gravity_exponent:g}, so c goes with "
            "k_c times the contact area (Material.cohesion_at). "
        )
    elif mat.cohesion_scales_with_gravity:
        law = "it scales with gravity in these runs (c g / g_ref, k_c set for it by the contact law). "
    else:
        law = "it does not scale with gravity in these runs (k_c set for a fixed c by the contact law). "
    softened = study.fidelity.stiffness_scales_with_gravity  # the measurement must have had the runs' E
    measured = [
        m
        for m in mat.cohesion_measured_here
        if m.scales_with_gravity == mat.cohesion_scales_with_gravity and m.stiffness_scales_with_gravity == softened
    ]
    if measured and mat.cohesion_gravity_exponent is None:
        law += (
            "Where the law does not hold, k_c is the one measured to make that c: "
            + "; ".join(
                f"{m.energy_density:.3g} J/m3 at {m.gravity:g} m/s2{' on grains softened with g' if softened else ''} "
                f"({m.sources.get('energy_density', 'no source')})"
                for m in measured
            )
            + ". "
        )
    lines = [
        f"# {study.name}: cohesion against ground pressure",
        "",
        f"c = {c_ref / 1e3:.3g} kPa at {study.material.reference_gravity:g} m/s2 ({source}); "
        + law
        + "Ground pressure p = M g / (B sqrt(D h - h^2)), h the steady sinkage (gslrun/law/bond.py). "
        "`c_over_p_unscaled` is the ratio a physical cohesion, the same under every gravity, "
        "would give. Means over seeds.",
        "",
    ]
    lines += tables.markdown(
        table,
        [
            "omega",
            "theta_deg",
            "run",
            "gravity",
            "seeds",
            "sinkage_mm",
            "ground_pressure_kpa",
            "cohesion_kpa",
            "c_over_p",
            "c_over_p_unscaled",
        ],
        tables.OMEGA,
    )
    return "\n".join(lines) + "\n"


def write(study: Study, done: dict[RunSpec, pd.DataFrame], folder: Path) -> pd.DataFrame:
    from ..io.workspace import atomic_write_text

    table = cohesion_table(study, done)
    if not table.empty:
        atomic_write_text(folder / "cohesion.csv", table.to_csv(index=False))
        atomic_write_text(folder / "cohesion.md", markdown(study, table))
    return table


__all__ = ["calibrated_cohesion", "cohesion_table", "markdown", "write"]
