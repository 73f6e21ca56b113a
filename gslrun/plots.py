"""Figures of a comparison, in the spirit of the paper's Figs. 3 and 4, and of the benchmark."""

from __future__ import annotations

import math
import textwrap
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

from .metrics import METRICS  # noqa: E402
from .workspace import atomic_savefig  # noqa: E402

LABELS = {
    "s": "slip ratio s [-]",
    "h": "sinkage h [mm]",
    "P": "power P [W]",
    "V": "velocity V [m/s]",
}
SCALE = {"s": 1.0, "h": 1e3, "P": 1.0, "V": 1.0}  # sinkage plotted in mm
METHOD_TITLES = {
    "gsl": "GSL prediction from the Earth test",
    "reduced_weight": "reduced-weight baseline (M/alpha, Earth g, same omega)",
    "equal_mass": "equal-mass baseline (same M and omega, Earth g)",
}


def method_title(method: str) -> str:
    if method.startswith("gsl_g"):  # study.scaled_wheel_name
        return f"GSL prediction from an Earth test of a wheel scaled by gamma = {method[len('gsl_g') :]}"
    return METHOD_TITLES.get(method, method)


def _omega_label(omega: float) -> str:
    return f"{omega / math.pi:.3g}$\\pi$ rad/s"


def write_figures(study, table: pd.DataFrame, series, folder: Path) -> list[Path]:
    """Time series per method and omega, and RMSE bars per method."""
    paths: list[Path] = []
    first_seed = min(case.seed for case in study.cases)
    methods = sorted({m.name for _, m, _, _ in series})
    for method in methods:
        chosen = [(c, tgt, pred) for c, m, tgt, pred in series if m.name == method and c.seed == first_seed]
        for omega in sorted({c.condition.omega for c, _, _ in chosen}):
            items = [(c.condition.theta_deg, tgt, pred) for c, tgt, pred in chosen if c.condition.omega == omega]
            paths.append(_timeseries_figure(study.name, study.target_gravity, method, omega, items, folder))
        paths.append(_rmse_figure(study.name, method, table[table["method"] == method], folder))
    return paths


def single_run_figures(
    name: str,
    target_gravity: float,
    method: str,
    omega: float,
    theta_deg: float,
    target: pd.DataFrame | None,
    prediction: pd.DataFrame,
    table: pd.DataFrame,
    folder: Path,
) -> list[Path]:
    """The figures of :func:`write_figures` for one prediction (``gslrun predict``).

    ``target`` is the direct run to compare with, or None: then the time
    series shows the prediction alone and there is no RMSE figure.
    """
    paths = [_timeseries_figure(name, target_gravity, method, omega, [(theta_deg, target, prediction)], folder)]
    if target is not None:
        paths.append(_rmse_figure(name, method, table, folder))
    return paths


def _timeseries_figure(name, target_gravity, method, omega, items, folder: Path) -> Path:
    """Panels of METRICS (rows) per slope (columns); items are (theta_deg, target or None, prediction)."""
    items = sorted(items, key=lambda x: x[0])
    ncols = len(items)
    fig, axes = plt.subplots(
        len(METRICS), ncols, figsize=(3.2 * ncols + 1, 2.3 * len(METRICS)), sharex="col", squeeze=False
    )
    for j, (theta_deg, target, prediction) in enumerate(items):
        for i, metric in enumerate(METRICS):
            ax = axes[i][j]
            if target is not None and metric in target:
                ax.plot(
                    target["t"],
                    target[metric] * SCALE[metric],
                    color="tab:red",
                    lw=1.2,
                    label=f"direct run, g={target_gravity:.3g} m/s$^2$",
                )
            if metric in prediction:
                ax.plot(
                    prediction["t"],
                    prediction[metric] * SCALE[metric],
                    color="black",
                    lw=1.0,
                    ls="--",
                    label="prediction",
                )
            else:
                ax.text(0.5, 0.5, "not measured", transform=ax.transAxes, ha="center", va="center", color="grey")
            if i == 0:
                ax.set_title(f"$\\theta$ = {theta_deg:+g}$^\\circ$")
            if j == 0:
                ax.set_ylabel(LABELS[metric])
            if i == len(METRICS) - 1:
                ax.set_xlabel("time since driving started [s]")
            ax.grid(alpha=0.3)
    if axes[0][0].get_legend_handles_labels()[0]:
        axes[0][0].legend(fontsize=7, loc="best")
    # one column (a single slope, or gslrun predict) is narrow: the title wraps rather than spills
    title = f"{name}: {method_title(method)}, $\\omega$ = {_omega_label(omega)}"
    fig.suptitle(textwrap.fill(title, max(30, int(10 * (3.2 * ncols + 1)))))
    fig.tight_layout()
    path = folder / f"timeseries_{method}_omega{omega / math.pi:.3g}pi.png"
    atomic_savefig(fig, path, dpi=110)
    plt.close(fig)
    return path


def _rmse_figure(name, method, rows: pd.DataFrame, folder: Path) -> Path:
    fig, axes = plt.subplots(1, len(METRICS), figsize=(4 * len(METRICS), 3.4), squeeze=False)
    omegas = sorted(rows["omega"].unique())
    thetas = sorted(rows["theta_deg"].unique())
    width = 0.8 / max(1, len(omegas))
    x = np.arange(len(thetas))
    for k, metric in enumerate(METRICS):
        ax = axes[0][k]
        sel = rows[rows["metric"] == metric]
        for n, omega in enumerate(omegas):
            per = sel[sel["omega"] == omega].groupby("theta_deg")
            avg = per["rmse_pitch_avg"].mean().reindex(thetas) * SCALE[metric]
            raw = per["rmse_raw"].mean().reindex(thetas) * SCALE[metric]
            pos = x + (n - (len(omegas) - 1) / 2) * width
            ax.bar(pos, raw, width, color=f"C{n}", alpha=0.3, label=f"raw, $\\omega$={_omega_label(omega)}")
            ax.bar(pos, avg, width * 0.6, color=f"C{n}", label=f"pitch-averaged, $\\omega$={_omega_label(omega)}")
        ax.set_xticks(x, [f"{t:+g}" for t in thetas])
        ax.set_xlabel("slope $\\theta$ [deg]")
        ax.set_ylabel("RMSE of " + LABELS[metric])
        ax.grid(alpha=0.3, axis="y")
    axes[0][0].legend(fontsize=7)
    fig.suptitle(f"{name}: RMSE of the {method_title(method)}")
    fig.tight_layout()
    path = folder / f"rmse_{method}.png"
    atomic_savefig(fig, path, dpi=110)
    plt.close(fig)
    return path


def pareto_figure(rows: list[dict], path: Path, title: str) -> Path:
    """The benchmark's runtime against error, each condition's points and the Pareto front."""
    df = pd.DataFrame(rows)
    df = df[(df["status"] == "ok") & np.isfinite(df["error"].astype(float))]
    fig, ax = plt.subplots(figsize=(7, 4.8))
    front = df[df["pareto"]].sort_values("cpu_s")
    for cond, sub in df.groupby("condition"):
        ax.scatter(sub["cpu_s"], 100 * sub["error"], label=f"{cond} condition", s=28)
    for _, r in df.iterrows():
        ax.annotate(
            r["variant"].split(" ", 1)[-1],
            (r["cpu_s"], 100 * r["error"]),
            fontsize=6,
            xytext=(3, 2),
            textcoords="offset points",
        )
    ax.step(front["cpu_s"], 100 * front["error"], where="post", color="black", lw=1, label="Pareto front")
    ax.set_xscale("log")
    ax.set_xlabel("solver CPU time of the wheel run [s] (log)")
    ax.set_ylabel("error vs reference [%]\n(max of |ds|/0.3, |dh|/h, |dP|/P)")
    ax.set_title(title)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    fig.tight_layout()
    atomic_savefig(fig, path, dpi=120)
    plt.close(fig)
    return path
