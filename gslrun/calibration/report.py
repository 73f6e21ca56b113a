"""Calibration report: measured versus target, per-test table, two figures.

Writes ``report.md`` (human), ``report.json`` (machine), ``shear_curves.png``
(shear stress versus displacement per normal stress) and
``mohr_coulomb.png`` (peaks, residuals and the fitted lines).
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np

from ..io.workspace import atomic_savefig, atomic_write_json, atomic_write_text
from ..store import provenance
from . import direct_shear
from .bulk_density import RANDOM_CLOSE_PACKING, RANDOM_LOOSE_PACKING, RANDOM_LOOSE_PACKING_FRICTIONAL, mould_geometry
from .runner import Evaluation

QUANTITIES = (
    # key, label, unit, scale for display
    ("min_bulk_density", "minimum bulk density", "kg/m3", 1.0),
    ("cohesion", "cohesion c (peak)", "kPa", 1e-3),
    ("friction_angle", "friction angle phi (peak)", "deg", 1.0),
)


def comparison(ev: Evaluation, packings: list[Evaluation] | None = None) -> list[dict[str, Any]]:
    """One row per calibrated quantity: measured (the mean over ``packings`` when
    given, with each packing's value and their spread), target, error, source, assumed."""
    rows = []
    evs = packings or [ev]
    for key, label, unit, k in QUANTITIES:
        t = ev.material.targets.get(key)
        values = [e.measured()[key] * k for e in evs]
        m = float(np.mean(values)) / k
        row: dict[str, Any] = {
            "quantity": key,
            "label": label,
            "unit": unit,
            "measured": m * k,
            "target": None,
            "error": None,
            "relative_error": None,
            "source": None,
            "assumed": None,
            "state": None,
            "packings": values,
            "spread": float(max(values) - min(values)),
            "std": float(np.std(values, ddof=1)) if len(values) > 1 else None,
        }
        if t is not None:
            tv = t.value * k
            row.update(
                target=tv,
                error=m * k - tv,
                relative_error=(m * k - tv) / tv if tv else None,
                source=t.source,
                assumed=t.assumed,
                state=t.state,
            )
        rows.append(row)
    return rows


def _series(shear: dict[str, Any], area: float, gravity: float) -> dict[str, np.ndarray] | None:
    path = Path(shear["folder"]) / direct_shear.SERIES_FILE
    if not path.exists():
        return None
    return direct_shear.curves(direct_shear.read_series(path.read_text()), area, gravity)


def figures(ev: Evaluation, out: Path) -> dict[str, str]:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out = Path(out)
    g = direct_shear.box_geometry(ev.settings)
    paths: dict[str, str] = {}

    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    drawn = 0
    for sh in ev.shears:
        c = _series(sh, g.area, ev.settings.gravity)
        r = sh["shear"]
        if c is None:
            continue
        (line,) = ax.plot(
            c["disp"] * 1e3, c["tau"] / 1e3, lw=0.8, label=f"sigma_n = {r['normal_stress_nominal'] / 1e3:.3g} kPa"
        )
        ax.plot([r["disp_peak"] * 1e3], [r["tau_peak"] / 1e3], "o", color=line.get_color())
        drawn += 1
    ax.set_xlabel("shear displacement [mm]")
    ax.set_ylabel("shear stress tau [kPa]")
    ax.set_title(f"{ev.material.name}: direct shear ({ev.settings.fidelity.name}); dots: peaks")
    ax.grid(alpha=0.3)
    if drawn:
        ax.legend(fontsize=8)
    fig.tight_layout()
    p = out / "shear_curves.png"
    atomic_savefig(fig, p, dpi=120)
    plt.close(fig)
    paths["shear_curves"] = p.name

    fig, ax = plt.subplots(figsize=(5.6, 4.2))
    sp = np.array([s["shear"]["sigma_peak"] for s in ev.shears])
    tp = np.array([s["shear"]["tau_peak"] for s in ev.shears])
    sr = np.array([s["shear"]["sigma_residual"] for s in ev.shears])
    tr = np.array([s["shear"]["tau_residual"] for s in ev.shears])
    smax = 1.1 * max(sp.max(), sr.max())
    xs = np.linspace(0.0, smax, 50)
    pf, rf = ev.peak_fit, ev.residual_fit
    ax.plot(sp / 1e3, tp / 1e3, "o", color="C0", label="peaks")
    ax.plot(
        xs / 1e3,
        pf.tau(xs) / 1e3,
        "-",
        color="C0",
        label=f"peak: c = {pf.cohesion / 1e3:.2f} kPa, phi = {pf.friction_angle:.1f} deg",
    )
    ax.plot(sr / 1e3, tr / 1e3, "s", color="C1", mfc="none", label="residuals")
    ax.plot(
        xs / 1e3,
        rf.tau(xs) / 1e3,
        "--",
        color="C1",
        label=f"residual: c = {rf.cohesion / 1e3:.2f} kPa, phi = {rf.friction_angle:.1f} deg",
    )
    t = ev.material.targets
    if "cohesion" in t and "friction_angle" in t:
        tt = t["cohesion"].value + xs * math.tan(math.radians(t["friction_angle"].value))
        tag = " (assumed)" if (t["cohesion"].assumed or t["friction_angle"].assumed) else ""
        ax.plot(xs / 1e3, tt / 1e3, ":", color="k", label=f"target{tag}")
    ax.set_xlabel("normal stress on the shear plane [kPa]")
    ax.set_ylabel("shear stress [kPa]")
    ax.set_xlim(0, smax / 1e3)
    ax.set_ylim(bottom=min(0.0, pf.cohesion / 1e3))
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    fig.tight_layout()
    p = out / "mohr_coulomb.png"
    atomic_savefig(fig, p, dpi=120)
    plt.close(fig)
    paths["mohr_coulomb"] = p.name
    return paths


def reachable_figure(search: dict[str, Any], out: Path) -> str | None:
    """phi against c of every evaluation of a search, coloured by bulk density,
    with the target's tolerance box: the set of soils the bounds reach."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    evs = search.get("evaluations") or []
    if not evs:
        return None
    c = np.array([e["measured"]["cohesion"] for e in evs]) / 1e3
    phi = np.array([e["measured"]["friction_angle"] for e in evs])
    rho = np.array([e["measured"]["min_bulk_density"] for e in evs])
    fig, ax = plt.subplots(figsize=(5.8, 4.4))
    sc = ax.scatter(c, phi, c=rho, cmap="viridis", s=36, edgecolor="k", linewidth=0.4)
    for e, x, y in zip(evs, c, phi):
        ax.annotate(str(e["index"]), (x, y), textcoords="offset points", xytext=(4, 3), fontsize=7)
    fig.colorbar(sc, ax=ax, label="minimum bulk density [kg/m3]")
    tg, tol = search.get("targets") or {}, search.get("tolerances") or {}
    if "cohesion" in tg and "friction_angle" in tg:
        tc, tp = tg["cohesion"] / 1e3, tg["friction_angle"]
        dc, dp = tol.get("cohesion", 0.0) / 1e3, tol.get("friction_angle", 0.0)
        ax.add_patch(
            matplotlib.patches.Rectangle(
                (tc - dc, tp - dp), 2 * dc, 2 * dp, fill=False, ls="--", color="r", label="target within tolerance"
            )
        )
        ax.plot([tc], [tp], "r+", ms=10)
        ax.legend(fontsize=7, loc="lower right")
    ax.set_xlabel("cohesion c [kPa]")
    ax.set_ylabel("friction angle phi [deg]")
    ax.set_title("every evaluation of the search (numbers: index)", fontsize=9)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    path = Path(out) / "reachable.png"
    atomic_savefig(fig, path, dpi=120)
    plt.close(fig)
    return path.name


def _f(v: Any, nd: int = 3) -> str:
    if v is None:
        return "-"
    if isinstance(v, bool):
        return "yes" if v else "no"
    if isinstance(v, float):
        if not math.isfinite(v):
            return "-"
        return f"{v:.{nd}g}"
    return str(v)


def build(
    ev: Evaluation, command: str, extra: dict[str, Any] | None = None, packings: list[Evaluation] | None = None
) -> dict[str, Any]:
    s = ev.settings
    g = direct_shear.box_geometry(s)
    mg = mould_geometry(s)
    d = s.diameter
    bulk = ev.bulk["bulk_density"]
    evs = packings or [ev]  # every packing the report averages; its costs are theirs together
    return {
        "material": ev.material.name,
        "command": command,
        "fidelity": s.fidelity.name,
        "grain": {
            "mean_radius_m": s.radius,
            "radii_m": list(s.fidelity.radii),
            "volume_shares": list(s.fidelity.radius_weights),
            "youngs_modulus_pa": s.youngs_modulus,
            "timestep_s": ev.bulk.get("timestep"),
        },
        "parameters": ev.to_dict()["parameters"],
        "cohesion_after_pour": ev.material.cohesion_after_pour,
        # the k_c the decks ran with: the file's, carried to this preset's E and the lab's g
        "cohesion_energy_density_acting": ev.material.cohesion_at(s.gravity, s.youngs_ratio(ev.material)),
        "comparison": comparison(ev, packings),
        "packings": len(evs),
        "agitated": {k: v for e in evs for k, v in e.agitated.items()},
        "bulk_density": bulk,
        "packing_bounds": {
            "random_loose": RANDOM_LOOSE_PACKING,
            "random_loose_frictional": RANDOM_LOOSE_PACKING_FRICTIONAL,
            "random_close": RANDOM_CLOSE_PACKING,
        },
        "shears": [sh["shear"] for sh in ev.shears],
        "peak_fit": ev.peak_fit.to_dict(),
        "residual_fit": ev.residual_fit.to_dict(),
        "core_fit": ev.core_fit.to_dict(),
        "sizes": {
            "box_m": [g.length, g.width, 2 * g.h_split],
            "box_in_diameters": [g.length / d, g.width / d, 2 * g.h_split / d],
            "box_in_max_diameters": [
                g.length / (2 * s.fidelity.max_radius),
                g.width / (2 * s.fidelity.max_radius),
                2 * g.h_split / (2 * s.fidelity.max_radius),
            ],
            "mould_m": [2 * mg.radius, mg.height],
            "mould_in_diameters": [2 * mg.radius / d, mg.height / d],
        },
        "rates": {
            "shear_velocity_m_s": s.shear_velocity,
            "final_displacement_m": s.shear_strain * g.length,
            "normal_stresses_pa": list(s.normal_stresses),
        },
        # not packing 0's alone: a run that added packings to reused ones would call itself free
        "wall_time_s": max(e.wall_time_s for e in evs),  # packings run side by side
        "cpu_time_s": sum(e.cpu_time_s for e in evs),
        "case_time_s": sum(e.case_time_s for e in evs),
        "solver_cpu_s": [e.solver_cpu_s for e in evs],
        "case_wall_s": [
            {"bulk": e.bulk.get("wall_time_s"), "shears": [s.get("wall_time_s") for s in e.shears]} for e in evs
        ],
        "runs": sum(2 + len(e.shears) for e in evs),  # bulk, fill and the shears
        "reused": all(e.reused for e in evs),
        **(extra or {}),
    }


def _acting_cohesion(rep: dict[str, Any]) -> list[str]:
    """A line when the decks' k_c is not the file's (another E or gravity than the file's reference)."""
    acting, given = rep.get("cohesion_energy_density_acting"), rep["parameters"].get("cohesion_energy_density")
    if acting is None or given is None or math.isclose(acting, given, rel_tol=1e-9):
        return []
    return [
        f"The decks ran with k_c = {_f(acting, 4)} J/m3: the file's value carried by the contact law to "
        f"this preset's E and the lab's gravity (x {acting / given:.4g}; docs/explanation/cohesion-under-gravity.md).",
        "",
    ]


def markdown(rep: dict[str, Any]) -> str:
    lines = [
        f"# Calibration report: {rep['material']}",
        "",
        f"Command: `{rep['command']}`",
        "",
        f"Fidelity `{rep['fidelity']}`: mean grain radius {rep['grain']['mean_radius_m'] * 1e3:.3g} mm "
        f"(radii {', '.join(f'{r * 1e3:.3g}' for r in rep['grain']['radii_m'])} mm, volume shares "
        f"{':'.join(f'{w:g}' for w in rep['grain']['volume_shares'])}), "
        f"E = {rep['grain']['youngs_modulus_pa']:.3g} Pa, dt = {_f(rep['grain']['timestep_s'])} s.",
        "",
        "Contact parameters (soil-soil): " + ", ".join(f"{k} = {_f(v, 4)}" for k, v in rep["parameters"].items()),
        "",
        *_acting_cohesion(rep),
        *(
            [
                "Cohesion after the pour: the mould and the shear specimens are poured without cohesion; "
                "the shear decks switch it on before they consolidate the specimen.",
                "",
            ]
            if rep.get("cohesion_after_pour")
            else []
        ),
        "## Measured versus target",
        "",
        f"Measured: the mean of {rep.get('packings', 1)} independent packing(s), each packing's value "
        "and their spread (max - min) beside it. The detail sections below are those of packing 0.",
        "",
        "| quantity | measured | packings | spread | target | error | rel. error | state of the target "
        "| target source | assumed |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rep["comparison"]:
        rel = f"{100 * r['relative_error']:+.0f} %" if r["relative_error"] is not None else "-"
        each = ", ".join(_f(v, 4) for v in r.get("packings", [r["measured"]]))
        lines.append(
            f"| {r['label']} [{r['unit']}] | {_f(r['measured'], 4)} | {each} | "
            f"{_f(r.get('spread'), 3)} | {_f(r['target'], 4)} | "
            f"{_f(r['error'], 3)} | {rel} | {r.get('state') or '-'} | {r['source'] or '-'} | "
            f"{'**assumed**' if r['assumed'] else ('no' if r['assumed'] is False else '-')} |"
        )
    pf, rf = rep["peak_fit"], rep["residual_fit"]
    b = rep["bulk_density"]
    pb = rep["packing_bounds"]
    sz = rep["sizes"]
    if rep.get("agitated"):
        lines += [
            "",
            "**Not a static soil:** settling stalled far above its threshold in "
            + ", ".join(f"{k} ({v:.0f} times)" for k, v in rep["agitated"].items())
            + "; the packing jittered, and the figures below describe no soil at rest.",
        ]
    lines += [
        "",
        f"Mohr-Coulomb fit through the peaks: c = {pf['cohesion'] / 1e3:.3g} ± {pf['cohesion_stderr'] / 1e3:.2g} kPa, "
        f"phi = {pf['friction_angle']:.3g} ± {pf['friction_angle_stderr']:.2g} deg, "
        f"rms residual {pf['rms_residual'] / 1e3:.2g} kPa, R² = {pf['r_squared']:.4f} ({pf['n_points']} points).",
        f"Through the residuals: c = {rf['cohesion'] / 1e3:.3g} kPa, phi = {rf['friction_angle']:.3g} deg, "
        f"rms residual {rf['rms_residual'] / 1e3:.2g} kPa.",
        f"Diagnostic, from the grains' own stress in a core block around the shear plane clear of "
        f"every wall: c = {rep['core_fit']['cohesion'] / 1e3:.3g} kPa, phi = "
        f"{rep['core_fit']['friction_angle']:.3g} deg, rms residual "
        f"{rep['core_fit']['rms_residual'] / 1e3:.2g} kPa (few grains in a small box: noisy).",
        "",
        f"Bulk density {b['bulk_density']:.4g} kg/m3 = solid fraction {b['solid_fraction']:.3f} "
        f"(equal spheres: random loose packing {pb['random_loose']:.3f}, "
        f"{pb['random_loose_frictional']:.3f} for infinite friction; random close {pb['random_close']:.2f}); "
        f"{b['grains']} grains in the mould.",
        "",
        "## Direct shear tests",
        "",
        "| sigma_n target [kPa] | plate [kPa] | sigma at peak [kPa] | tau peak [kPa] | at [mm] | "
        "sigma resid. [kPa] | tau resid. [kPa] | grains | lost |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for s in rep["shears"]:
        lines.append(
            f"| {s['normal_stress_nominal'] / 1e3:.3g} | {s['plate_stress_mean'] / 1e3:.3g} | "
            f"{s['sigma_peak'] / 1e3:.3g} | {s['tau_peak'] / 1e3:.3g} | {s['disp_peak'] * 1e3:.3g} | "
            f"{s['sigma_residual'] / 1e3:.3g} | {s['tau_residual'] / 1e3:.3g} | {s['grains']} | {s['lost_grains']} |"
        )
    lines += [
        "",
        "sigma is the normal stress on the shear plane: plate force plus the weight of the grains above "
        "the plane plus the vertical force the upper walls take, over the box area. tau: x force on the "
        "fixed upper half and the plate over the box area. Peak: largest value of the curve smoothed over "
        "1 % of the box length; residual: mean over the last quarter of the displacement.",
        "",
        "## Sizes",
        "",
        f"- Shear box {sz['box_m'][0] * 1e3:.0f} x {sz['box_m'][1] * 1e3:.0f} mm, specimen halves "
        f"{sz['box_m'][2] * 1e3 / 2:.0f} mm each: **{sz['box_in_diameters'][0]:.0f} x "
        f"{sz['box_in_diameters'][1]:.0f} x {sz['box_in_diameters'][2]:.0f} mean grain diameters** "
        f"({sz['box_in_max_diameters'][0]:.1f} largest-grain diameters wide, "
        f"{sz['box_in_max_diameters'][2]:.1f} thick; ASTM D3080 asks for at least 10 and 6). "
        "A lab box holds hundreds of real grains; coarse DEM grains make this one small.",
        f"- Mould {sz['mould_m'][0] * 1e3:.0f} mm across, {sz['mould_m'][1] * 1e3:.0f} mm tall: "
        f"**{sz['mould_in_diameters'][0]:.0f} x {sz['mould_in_diameters'][1]:.0f} grain diameters**",
        f"- Shear at {rep['rates']['shear_velocity_m_s'] * 1e3:.3g} mm/s to "
        f"{rep['rates']['final_displacement_m'] * 1e3:.3g} mm.",
        "",
        "## Cost",
        "",
        f"The {rep['runs']} LIGGGHTS runs behind this report took {rep['case_time_s']:.0f} s of solver "
        f"wall time in all (summed; from each case's result.json). This invocation: "
        f"{rep.get('total_wall_time_s', rep['wall_time_s']):.0f} s wall; new runs took "
        f"{rep['cpu_time_s']:.0f} s of solver wall time"
        + (" (every run reused from an earlier invocation)" if rep["reused"] else "")
        + ".",
        "Solver CPU per packing (all its runs, sampled from /proc): "
        + ", ".join("-" if c is None else f"{c:.0f} s" for c in rep.get("solver_cpu_s", []))
        + ".",
        "",
    ]
    if rep.get("figures"):
        lines += ["## Figures", ""] + [f"![{k}]({v})" for k, v in rep["figures"].items()] + [""]
    if rep.get("search"):
        srch = rep["search"]
        lines += [
            "## Search",
            "",
            f"Method: {srch['method']}.",
            "",
            f"Budget {srch['budget']} evaluations, spent {len(srch['evaluations'])}; "
            f"stopped: {srch['stopped_because']}; best: #{srch['best_index']}.",
            "",
            "| # | mu | mu_r | k_c [J/m3] | bulk density | c [kPa] | phi [deg] | misfit |",
            "|---|---|---|---|---|---|---|---|",
        ]
        for e in srch["evaluations"]:
            p, m = e["parameters"], e["measured"]
            lines.append(
                f"| {e['index']} | {p['sliding_friction']:.3g} | {p['rolling_friction']:.3g} | "
                f"{p['cohesion_energy_density']:.4g} | {m['min_bulk_density']:.4g} | "
                f"{m['cohesion'] / 1e3:.3g} | {m['friction_angle']:.3g} | {e['misfit']:.3g} |"
            )
        lines.append("")
        if rep.get("tuned_material"):
            lines += [f"Tuned material written to `{rep['tuned_material']}`.", ""]
    return "\n".join(lines)


def write(
    ev: Evaluation,
    out: Path,
    command: str,
    extra: dict[str, Any] | None = None,
    make_figures: bool = True,
    packings: list[Evaluation] | None = None,
) -> dict[str, Any]:
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    rep = build(ev, command, extra, packings)
    rep["provenance"] = provenance.record()
    if make_figures:
        rep["figures"] = figures(ev, out)
        if rep.get("search"):
            name = reachable_figure(rep["search"], out)
            if name:
                rep["figures"]["reachable"] = name
    atomic_write_json(out / "report.json", rep)
    made = "\n".join(provenance.report_lines(rep["provenance"]))
    atomic_write_text(out / "report.md", markdown(rep) + "\n" + made + "\n")
    return rep
