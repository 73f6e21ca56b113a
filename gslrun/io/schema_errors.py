"""Turn pydantic validation errors into one readable ConfigError."""

from __future__ import annotations

from pathlib import Path

import pydantic

from ..errors import ConfigError


def config_error(err: pydantic.ValidationError, source: Path | str, prefix: str = "") -> ConfigError:
    """One message for all of ``err``; ``prefix`` names the section a nested model was checked for."""
    lines = []
    for item in err.errors():
        field = ".".join(str(part) for part in ((prefix,) if prefix else ()) + tuple(item["loc"])) or "(top level)"
        message = item["msg"]
        if item["type"] == "extra_forbidden":
            message = "unknown key"
        elif item["type"] == "missing":
            message = "required field is missing"
        elif item["type"] == "value_error":  # our own validators say what they got
            message = message.removeprefix("Value error, ")
        elif _scalar(item.get("input")):
            message += f", got {_shown(item['input'])}"
        lines.append(f"  {field}: {message}")
    return ConfigError(f"{source}: invalid content\n" + "\n".join(lines))


def _scalar(value) -> bool:
    return value is None or isinstance(value, (bool, int, float, str))


def _shown(value) -> str:
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."
