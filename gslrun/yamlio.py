"""Read YAML files with errors that name the file."""
from __future__ import annotations

import re
from pathlib import Path
from typing import Any, Iterable

import yaml

from .errors import ConfigError


class _Loader(yaml.SafeLoader):
    """PyYAML's safe loader, reading ``2e7`` and ``1E-3`` as numbers.

    PyYAML follows YAML 1.1, where a float needs a dot (``2.0e+7``), so a
    modulus written ``2e7`` would arrive as the string "2e7".
    """


_Loader.add_implicit_resolver(
    "tag:yaml.org,2002:float",
    re.compile(r"""^(?:[-+]?(?:[0-9][0-9_]*)\.[0-9_]*(?:[eE][-+]?[0-9]+)?
                    |[-+]?(?:[0-9][0-9_]*)(?:[eE][-+]?[0-9]+)
                    |\.[0-9_]+(?:[eE][-+]?[0-9]+)?
                    |[-+]?\.(?:inf|Inf|INF)
                    |\.(?:nan|NaN|NAN))$""", re.X),
    list("-+0123456789."),
)


def parse_scalar(text: str) -> Any:
    """One value as a YAML file would read it (``2e7``, ``true``, ``null``, ``fast``)."""
    try:
        return yaml.load(text, Loader=_Loader)
    except yaml.YAMLError as err:
        raise ConfigError(f"{text!r}: not a value ({err})") from err


def parse_assignments(items: Iterable[str], where: str) -> dict[str, Any]:
    """``["field=value", ...]`` from a command line as ``{field: value}``, values as in a file."""
    changes = {}
    for item in items:
        key, eq, value = item.partition("=")
        if not eq or not key.strip():
            raise ConfigError(f"{where}: {item.strip()!r} is not field=value")
        changes[key.strip()] = parse_scalar(value.strip())
    return changes


def load_yaml(path: Path) -> Any:
    path = Path(path)
    try:
        text = path.read_text()
    except FileNotFoundError:
        raise ConfigError(f"{path}: file not found") from None
    except OSError as err:
        raise ConfigError(f"{path}: cannot read ({err.strerror})") from err
    try:
        data = yaml.load(text, Loader=_Loader)
    except yaml.YAMLError as err:
        raise ConfigError(f"{path}: not valid YAML: {err}") from err
    if not isinstance(data, dict):
        raise ConfigError(f"{path}: expected a mapping of keys at the top level")
    return data
