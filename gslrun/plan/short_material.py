"""The material file `gslrun init` writes: a shipped material's values, short.

A shipped material carries, beside its values, where each came from and the
whole record of the calibration that tuned it (several hundred lines). A
user's copy keeps every value, unit, lab state and search bound, so that it
simulates exactly as the shipped file does, and points to the shipped file
for the rest: each ``source`` says so (an assumed value stays marked
assumed), the calibration records (``provenance``) are left out, and the
header names the shipped file and the pages that explain it.

The sources of ``cohesion.measured_at`` entries are kept as they are:
``Material.physics`` keeps the entry of the scene's grain whole, sources
included, and a calibration case's key (and the bed of a soil whose
cohesion acts while it is poured) hashes that, so a copy with other words
there would be calibrated or settled anew.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import yaml

from .. import __version__
from ..io.yamlio import load_yaml


def short_material(source: Path) -> str:
    """The text of a short copy of the material file ``source``."""
    raw = load_yaml(source)
    name = raw.get("name", source.stem)
    label = f"shipped {name}"
    raw.pop("provenance", None)
    for entry in raw.get("grains") or []:
        if isinstance(entry, dict):
            entry.pop("provenance", None)
    _point_sources(raw, label, keep=("measured_at",))
    header = [
        f"# {name}: the values of the {name} shipped with gslrun {__version__}, for the study next to this",
        "# file (written by `gslrun init`). Edit them for a soil of your own: a value you change needs a",
        '# source of its own (a measurement, a calibration, or "assumed: why").',
        f'# "source: {label}" means: where the value came from (the lab targets, the calibration that tuned',
        "# the contact values, and its record) is in the shipped file this copy was made from:",
        f"#   {source.resolve()}",
        "# Its fields: `gslrun docs reference/material-file`; its calibration: `gslrun docs results/soil-calibration`.",
    ]
    body = yaml.dump(raw, Dumper=_ShortDumper, sort_keys=False, allow_unicode=True, width=150)
    return "\n".join(header) + "\n" + body


def _point_sources(node: Any, label: str, keep: tuple[str, ...]) -> None:
    """Replace every ``source:`` under ``node`` by a pointer to ``label``, keeping 'assumed' first,
    except under the keys ``keep``."""
    if isinstance(node, dict):
        for key, value in node.items():
            if key == "source" and isinstance(value, str):
                assumed = value.strip().lower().startswith("assumed")
                node[key] = f"assumed ({label} says why)" if assumed else label
            elif key not in keep:
                _point_sources(value, label, keep)
    elif isinstance(node, list):
        for item in node:
            _point_sources(item, label, keep)


class _ShortDumper(yaml.SafeDumper):
    """One line per value: a ``{value, unit, source}`` mapping and a list of numbers in flow style."""


def _mapping(dumper: yaml.SafeDumper, data: dict) -> yaml.Node:
    flow = "value" in data and not any(isinstance(v, dict | list) for v in data.values())
    return dumper.represent_mapping("tag:yaml.org,2002:map", data, flow_style=flow)


def _sequence(dumper: yaml.SafeDumper, data: list) -> yaml.Node:
    flow = all(isinstance(v, int | float) and not isinstance(v, bool) for v in data)
    return dumper.represent_sequence("tag:yaml.org,2002:seq", data, flow_style=flow)


_ShortDumper.add_representer(dict, _mapping)
_ShortDumper.add_representer(list, _sequence)
