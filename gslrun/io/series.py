"""Pure readers of a wheel run's solver output, and its derived quantities.

Nothing here touches the file system or the solver: every function takes
text (or a DataFrame) and returns plain data, so the parsers are tested on
canned output.

The wheel deck (``templates/wheel_drive.j2``) writes ``series.txt`` with
``fix print``: a title line of the :data:`RAW_COLUMNS` (the deck is handed
this list and prints one value per name, so the two cannot drift) then one
line per output step; ``free`` is 0 while the wheel sinks in and 1 while it
drives.  Its log carries ``GSLRUN_*`` marker lines and
LAMMPS-style thermo blocks.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field

import numpy as np
import pandas as pd

from ..errors import ParseError

__all__ = [
    "RAW_COLUMNS",
    "SERIES_COLUMNS",
    "parse_raw_series",
    "tidy_series",
    "STEADY_FRACTION",
    "steady_window",
    "steady_summary",
    "LogFacts",
    "parse_log",
    "abort_kind",
]

RAW_COLUMNS = ["step", "free", "x", "z", "vx", "vz", "fx", "fy", "fz", "tx", "ty", "tz", "ax", "az", "ke", "n_soil"]
SERIES_COLUMNS = ["t", "x", "z", "V", "s", "h", "T", "P", "Fx", "Fz"]


def parse_raw_series(text: str) -> pd.DataFrame:
    """The ``fix print`` table as numbers (NaN kept; a torn last line dropped)."""
    lines = [ln for ln in text.splitlines() if ln.strip()]
    if not lines:
        raise ParseError("series output is empty")
    header = lines[0].lstrip("#").split()
    if header != RAW_COLUMNS:
        raise ParseError(f"series output has an unexpected title line: {lines[0]!r}")
    rows = []
    for ln in lines[1:]:
        parts = ln.split()
        if len(parts) != len(RAW_COLUMNS):
            continue  # torn line of a killed run
        try:
            rows.append([float(p) for p in parts])
        except ValueError:
            # LAMMPS prints "nan"/"inf" which float() reads; anything else is garbage
            continue
    if not rows:
        raise ParseError("series output has a title but no data")
    df = pd.DataFrame(rows, columns=RAW_COLUMNS)
    df["step"] = df["step"].astype(np.int64)
    return df


def tidy_series(
    raw: pd.DataFrame,
    *,
    dt: float,
    omega: float,
    diameter: float,
    surface_x: np.ndarray,
    surface_z: np.ndarray,
    drive_start_step: int | None = None,
) -> pd.DataFrame:
    """The drive phase as ``t, x, z, V, s, h, T, P, Fx, Fz``.

    - t = 0 at the start of driving (``drive_start_step``, else the last
      sinking step); x is the axle's travel since then, z its height above
      the bed floor.
    - V: axle velocity along x; s = 1 - V / (omega D / 2).
    - h: local settled surface height at the axle's x minus the lowest point
      of the rim (z - D/2).
    - T: driving torque about the axle (-t_y for omega about +y); P = T omega.
    - Fx, Fz: contact force of the soil on the wheel.
    The first output line of the drive phase carries the solver's doubled
    mesh forces at a run's first step and is dropped.
    """
    if drive_start_step is None:
        sink = raw[raw["free"] < 0.5]
        if sink.empty:
            raise ParseError("series has no sinking phase to anchor t = 0")
        drive_start_step = int(sink["step"].iloc[-1])
    drive = raw[(raw["free"] > 0.5) & (raw["step"] > drive_start_step)]
    if drive.empty:
        raise ParseError("series has no driving phase")
    drive = drive.iloc[1:] if len(drive) > 1 else drive
    start = raw[raw["step"] <= drive_start_step]
    x0 = float(start["x"].iloc[-1]) if not start.empty else float(drive["x"].iloc[0])
    rim_speed = omega * diameter / 2.0
    out = pd.DataFrame()
    out["t"] = (drive["step"].to_numpy() - drive_start_step) * dt
    out["x"] = drive["x"].to_numpy() - x0
    out["z"] = drive["z"].to_numpy()
    out["V"] = drive["vx"].to_numpy()
    with np.errstate(divide="ignore", invalid="ignore"):
        out["s"] = 1.0 - out["V"] / rim_speed if rim_speed != 0 else np.nan
    surf = np.interp(drive["x"].to_numpy(), surface_x, surface_z)
    out["h"] = surf - (drive["z"].to_numpy() - diameter / 2.0)
    out["T"] = -drive["ty"].to_numpy()
    out["P"] = out["T"] * omega
    out["Fx"] = drive["fx"].to_numpy()
    out["Fz"] = drive["fz"].to_numpy()
    return out.reset_index(drop=True)


#: Steady state: the last part of the driving time, as a fraction of it.
STEADY_FRACTION = 0.5


def steady_window(t, fraction: float = STEADY_FRACTION) -> np.ndarray:
    """Where the times ``t`` lie in the steady window: the last ``fraction`` of the
    driving time, which starts at t = 0 and ends at the last sample.

    The one definition of the window: a run's summary (:func:`steady_summary`)
    and the comparison's steady values (:mod:`gslrun.law.metrics`) both use it.
    """
    t = np.asarray(t, float)
    if not len(t):
        return np.zeros(0, bool)
    return t >= float(t[-1]) * (1.0 - fraction)


def steady_summary(series: pd.DataFrame, t_from: float | None = None, fraction: float = STEADY_FRACTION) -> dict:
    """Means and standard deviations over the steady window.

    The window is ``t >= t_from`` or, by default, :func:`steady_window`.
    """
    if series.empty:
        raise ParseError("empty series: nothing to summarise")
    t_end = float(series["t"].iloc[-1])
    in_window = (series["t"] >= t_from).to_numpy() if t_from is not None else steady_window(series["t"], fraction)
    win = series[in_window]
    if len(win) < 2:
        win = series.tail(max(2, len(series) // 2))
    out: dict = {"t_from": float(win["t"].iloc[0]), "t_to": t_end, "n": int(len(win))}
    for col in ("V", "s", "h", "T", "P", "Fx", "Fz"):
        out[f"{col}_mean"] = float(win[col].mean())
        out[f"{col}_std"] = float(win[col].std(ddof=0))
    # slip from the travelled distance: less noisy than the mean of 1 - V/v
    dtw = float(win["t"].iloc[-1] - win["t"].iloc[0])
    out["V_travel"] = float((win["x"].iloc[-1] - win["x"].iloc[0]) / dtw) if dtw > 0 else math.nan
    return out


# ---- log --------------------------------------------------------------------

_LOOP = re.compile(r"^Loop time of (\S+) on (\d+) procs for (\d+) steps with (\d+) atoms", re.MULTILINE)
_MARK = re.compile(r"^GSLRUN_(\w+)(?:=(\w+))?(.*)$", re.MULTILINE)
_KV = re.compile(r"(\w+)=(\S+)")
_TS = re.compile(r"^GSLRUN_TS rayleigh=(\S+) hertz=\S+ skin=(\S+)", re.MULTILINE)


@dataclass
class LogFacts:
    """What a wheel run's log says about itself."""

    blowup: str | None = None  # lost_grains | energy | wheel_left_bed (the deck's markers)
    blowup_phase: str | None = None  # sink | drive: where the deck stopped the run
    stop: str | None = None  # end_of_bed when the wheel reached the far end early
    done: dict = field(default_factory=dict)  # step, x, z, lost at the end
    sunk: dict = field(default_factory=dict)
    hub_mass: float | None = None
    drive_start_step: int | None = None
    runs: list = field(default_factory=list)  # (phase, loop_s, procs, steps, atoms)
    rayleigh_measured: float | None = None  # f_ts[1] as LIGGGHTS computed it
    skin_ratio_max: float | None = None  # f_ts[3]: displacement per step / skin
    complete: bool = False
    active_counts: list = field(default_factory=list)  # grains in the frozen far field's window, per update
    resident_counts: list = field(default_factory=list)  # soil grains in the scene (active + frozen), per update

    def phase_totals(self, phase: str) -> dict:
        runs = [r for r in self.runs if r[0] == phase]
        wall = sum(r[1] for r in runs)
        psteps = sum(r[3] * r[4] for r in runs)
        procs = max((r[2] for r in runs), default=1)
        return {
            "wall_time_s": wall,
            "steps": sum(r[3] for r in runs),
            "particle_steps": psteps,
            "particle_steps_per_s_per_core": psteps / wall / procs if wall > 0 else math.nan,
        }


def _num(s: str) -> float:
    try:
        return float(s)
    except ValueError:
        return math.nan


def parse_log(text: str) -> LogFacts:
    facts = LogFacts()
    phase = "setup"
    # walk markers and loop lines in order
    events = sorted(
        [(m.start(), "mark", m) for m in _MARK.finditer(text)] + [(m.start(), "loop", m) for m in _LOOP.finditer(text)],
        key=lambda e: e[0],
    )
    for _, kind, m in events:
        if kind == "loop":
            facts.runs.append((phase, float(m.group(1)), int(m.group(2)), int(m.group(3)), int(m.group(4))))
            continue
        name, value, rest = m.group(1), m.group(2), m.group(3)
        kv = dict(_KV.findall(rest))
        if name == "PHASE":
            phase = rest.split()[0] if rest.split() else phase
            if phase == "drive" and "step" in kv:
                facts.drive_start_step = int(_num(kv["step"]))
        elif name == "BLOWUP":
            facts.blowup, facts.blowup_phase = value, phase
        elif name == "STOP":
            facts.stop = value
        elif name == "DONE":
            facts.done = {k: _num(v) for k, v in kv.items()}
            facts.complete = True
        elif name == "SUNK":
            facts.sunk = {k: _num(v) for k, v in kv.items()}
        elif name == "WINDOW":
            facts.active_counts.append(int(_num(kv.get("active", "nan"))))
            if "resident" in kv:
                facts.resident_counts.append(int(_num(kv["resident"])))
        elif name == "HUB":
            facts.hub_mass = _num(kv.get("mass", "nan"))
    facts.rayleigh_measured, facts.skin_ratio_max = _timestep_check(text)
    ts = [(float(a), float(c)) for a, c in _TS.findall(text)]
    if ts:
        facts.rayleigh_measured = max(a for a, _ in ts)
        facts.skin_ratio_max = max(c for _, c in ts)
    return facts


def _timestep_check(text: str) -> tuple[float | None, float | None]:
    """Largest f_ts[1] and f_ts[3] over the thermo blocks."""
    r_max = s_max = None
    lines = text.splitlines()
    i = 0
    while i < len(lines):
        head = lines[i].split()
        if head and head[0] == "Step" and ("f_ts[1]" in head or "ts[1]" in head):
            key1, key3 = ("f_ts[1]", "f_ts[3]") if "f_ts[1]" in head else ("ts[1]", "ts[3]")
            c1, c3 = head.index(key1), head.index(key3) if key3 in head else None
            i += 1
            while i < len(lines):
                parts = lines[i].split()
                if len(parts) != len(head) or not parts[0].lstrip("-").isdigit():
                    break
                v1 = _num(parts[c1])
                if v1 > 0:
                    r_max = v1 if r_max is None else max(r_max, v1)
                if c3 is not None:
                    v3 = _num(parts[c3])
                    if math.isfinite(v3):
                        s_max = v3 if s_max is None else max(s_max, v3)
                i += 1
            continue
        i += 1
    return r_max, s_max


# ---- LIGGGHTS aborts that are blow-ups ------------------------------------------

# The deck checks only between chunks (~0.05 s, sinking and driving), so a
# wheel can go unphysical inside a chunk, and LIGGGHTS then aborts on
# its own.  Two of its errors can only mean that (LIGGGHTS 3.8 sources):
# - the wheel mesh left the simulation box: the wheel left the bed;
# - "Internal error" in tri_mesh_I.h: the sphere-triangle contact found no
#   barycentric sign pattern, which finite coordinates cannot give (the three
#   coordinates sum to 1), so the mesh or a grain position is NaN or inf.
_WHEEL_ABORTS = (
    (re.compile(r"^ERROR.*Mesh \(id wheel\): Mesh elements have been lost", re.MULTILINE), "wheel_left_bed"),
    (re.compile(r"^ERROR.*Internal error \(\S*tri_mesh_I\.h:\d+\)", re.MULTILINE), "nan"),
)


def abort_kind(log_text: str, raw: pd.DataFrame | None, *, n_grains: int, max_lost: int, ke_limit: float) -> str | None:
    """The blow-up kind of a wheel deck that LIGGGHTS aborted, or None.

    None when the log holds none of the aborts in ``_WHEEL_ABORTS`` (a real
    solver error).  Otherwise the last ``series.txt`` row (``raw``, may be
    None or empty) is checked as the deck would check it, so that the cause
    is named rather than its symptom: non-finite values give ``nan``, more
    than ``max_lost`` grains gone ``lost_grains``, soil KE above
    ``ke_limit`` ``energy``; failing those, the abort's own kind.
    """
    kind = next((k for pattern, k in _WHEEL_ABORTS if pattern.search(log_text)), None)
    if kind is None:
        return None
    if raw is not None and not raw.empty:
        last = raw.iloc[-1]
        values = last[["x", "z", "fx", "fz", "ty", "ke"]].to_numpy(dtype=float)
        if not np.isfinite(values).all():
            return "nan"
        if n_grains - float(last["n_soil"]) > max_lost:
            return "lost_grains"
        if float(last["ke"]) > ke_limit:
            return "energy"
    return kind
