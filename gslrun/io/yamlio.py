"""Read YAML files with errors that name the file."""

from __future__ import annotations

import os
import re
import stat
from collections.abc import Iterable
from pathlib import Path
from typing import Any

import yaml

from ..errors import ConfigError
from . import numbers


class _Loader(yaml.SafeLoader):
    """PyYAML's safe loader, with numbers read by gslrun's rules (:mod:`gslrun.io.numbers`).

    PyYAML follows YAML 1.1: ``2e7`` is text (a float needs a point), ``017``
    is octal 15, ``1_000`` is 1000, ``1:30`` is 90 and ``1e400`` is infinity.
    Here every plain value YAML 1.1 would read as a number (and ``2e7``,
    ``-.5``) goes through :func:`gslrun.io.numbers.yaml_number`: a number when
    the rules read it one way, else the text as written, marked with the
    reason (:class:`gslrun.io.numbers.RefusedNumber`), which a number field
    refuses and a text field keeps. Likewise ``yes``, ``no``, ``on`` and
    ``off`` (booleans to YAML 1.1, text to 1.2) are
    :class:`gslrun.io.numbers.RefusedFlag`: a flag refuses them, a text field
    keeps them; only ``true`` and ``false`` are booleans.
    """


_INT, _FLOAT, _BOOL = "tag:yaml.org,2002:int", "tag:yaml.org,2002:float", "tag:yaml.org,2002:bool"
_FLAG_WORD_TAG = "tag:gslrun,2026:flag-word"
_NUMBER_TAG = "tag:gslrun,2026:number"
# what YAML 1.1 reads as a number (PyYAML's patterns), and the rules' own forms (1e3, -.5, 1.5e3)
_NUMBER_LIKE = re.compile(
    r"""^(?:[-+]?0b[0-1_]+
          |[-+]?0[0-7_]+
          |[-+]?(?:0|[1-9][0-9_]*)
          |[-+]?0x[0-9a-fA-F_]+
          |[-+]?[1-9][0-9_]*(?::[0-5]?[0-9])+
          |[-+]?[0-9][0-9_]*(?::[0-5]?[0-9])+\.[0-9_]*
          |[-+]?(?:[0-9][0-9_]*\.[0-9_]*|\.[0-9][0-9_]*)(?:[eE][-+]?[0-9]+)?
          |[-+]?[0-9][0-9_]*[eE][-+]?[0-9]+
          |[-+]?\.(?:inf|Inf|INF)
          |\.(?:nan|NaN|NAN))$""",
    re.X,
)
_Loader.yaml_implicit_resolvers = {
    first: [(tag, regexp) for tag, regexp in resolvers if tag not in (_INT, _FLOAT, _BOOL)]
    for first, resolvers in yaml.SafeLoader.yaml_implicit_resolvers.items()
}
_Loader.add_implicit_resolver(_NUMBER_TAG, _NUMBER_LIKE, list("-+0123456789."))
# true and false are booleans to every YAML; yes, no, on and off only to YAML 1.1 (text to 1.2)
_Loader.add_implicit_resolver(_BOOL, re.compile(r"^(?:true|True|TRUE|false|False|FALSE)$"), list("tTfF"))
_Loader.add_implicit_resolver(
    _FLAG_WORD_TAG, re.compile(r"^(?:yes|Yes|YES|no|No|NO|on|On|ON|off|Off|OFF)$"), list("yYnNoO")
)


def _number(kind: str | None):
    def construct(loader: _Loader, node: yaml.ScalarNode):
        return numbers.yaml_number(loader.construct_scalar(node), kind)

    return construct


# a refused number is the text written, and is written back as that text (quoted: '017'),
# by every safe dumper (the output folder's study.yaml, a tuned material's provenance)
yaml.SafeDumper.add_representer(numbers.RefusedNumber, lambda dumper, text: dumper.represent_str(str(text)))
yaml.SafeDumper.add_representer(numbers.RefusedFlag, lambda dumper, text: dumper.represent_str(str(text)))
_Loader.add_constructor(_FLAG_WORD_TAG, lambda loader, node: numbers.RefusedFlag(loader.construct_scalar(node)))


def _explicit_bool(loader: _Loader, node: yaml.ScalarNode):
    """``!!bool x``: true and false as every YAML reads them; YAML 1.1's words stay refused."""
    text = loader.construct_scalar(node)
    if text in ("true", "True", "TRUE"):
        return True
    if text in ("false", "False", "FALSE"):
        return False
    return numbers.RefusedFlag(text)


_Loader.add_constructor(_BOOL, _explicit_bool)
_Loader.add_constructor(_NUMBER_TAG, _number(None))
_Loader.add_constructor(_INT, _number("int"))  # an explicit !!int or !!float: the same rules
_Loader.add_constructor(_FLOAT, _number("float"))


def _mapping_without_duplicates(loader: _Loader, node: yaml.MappingNode, deep: bool = False) -> dict:
    """A mapping whose keys are unique: YAML says so, and PyYAML would keep the last."""
    seen: dict[Any, int] = {}
    for key_node, _ in node.value:
        if key_node.tag == "tag:yaml.org,2002:merge":  # `<<: *base` may be overridden
            continue
        key = loader.construct_object(key_node, deep=True)
        try:
            first = seen.get(key)
        except TypeError:  # a list or a mapping as a key
            raise yaml.constructor.ConstructorError(
                None, None, "a key must be a plain value, not a list or a mapping", key_node.start_mark
            ) from None
        if first is not None:
            raise yaml.constructor.ConstructorError(
                None, None, f"duplicate key {key!r} (first given on line {first})", key_node.start_mark
            )
        seen[key] = key_node.start_mark.line + 1
    return loader.construct_mapping(node, deep=deep)


_Loader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, _mapping_without_duplicates)


class _TooManyValues(Exception):
    """Raised while composing: the file holds more than MAX_NODES values, aliases not yet counted."""

    def __init__(self, line: int) -> None:
        self.line = line


def _compose_counted(loader: _Loader, parent, index):
    """PyYAML's compose_node, counting the values composed: a file of a million small
    values is refused when its MAX_NODES-th is read, not after all of them."""
    loader.composed = getattr(loader, "composed", 0) + 1
    if loader.composed > MAX_NODES:
        raise _TooManyValues(loader.peek_event().start_mark.line + 1)
    return yaml.composer.Composer.compose_node(loader, parent, index)


_Loader.compose_node = _compose_counted


#: An input file is a few kB (the largest shipped one, a material, is 21 kB and 1,108
#: values); these bounds keep a hostile one (a huge file, an alias "billion laughs",
#: deep nesting) from hanging or exhausting gslrun: PyYAML is pure Python, about
#: 10,000 values a second on a busy core. The size of a file counts its aliases
#: expanded, as every reader after the parser sees it.
MAX_BYTES = 1024 * 1024
MAX_NODES = 50_000
MAX_CHARS = 16 * 1024 * 1024  # of all scalars, aliases expanded: a long string repeated is a bomb too
MAX_DEPTH = 64


def read_input_bytes(path: Path, what: str = "file", limit: int = MAX_BYTES) -> bytes:
    """The bytes of an input file, refusing what is not a regular file of at most ``limit`` bytes.

    Checked before it is opened: opening a FIFO would wait for a writer, and a
    device such as /dev/zero never ends.
    """
    path = Path(path)
    try:
        info = os.stat(path)
    except FileNotFoundError:
        raise ConfigError(f"{path}: cannot read the {what}: file not found") from None
    except OSError as err:
        raise ConfigError(f"{path}: cannot read the {what} ({err.strerror})") from None
    if stat.S_ISDIR(info.st_mode):
        raise ConfigError(f"{path}: cannot read the {what}: it is a folder, not a file")
    if not stat.S_ISREG(info.st_mode):
        raise ConfigError(f"{path}: cannot read the {what}: it is not a regular file (a pipe, socket or device)")
    if info.st_size > limit:
        raise ConfigError(f"{path}: {info.st_size:,} bytes is too large for a {what} (at most {limit:,})")
    try:
        with open(path, "rb") as handle:
            data = handle.read(limit + 1)  # it may have grown since the stat
    except OSError as err:
        raise ConfigError(f"{path}: cannot read the {what} ({err.strerror})") from None
    if len(data) > limit:
        raise ConfigError(f"{path}: too large for a {what} (at most {limit:,} bytes)")
    return data


def read_input_text(path: Path, what: str = "file", limit: int = MAX_BYTES, encoding: str = "utf-8") -> str:
    """:func:`read_input_bytes` decoded; text that is not UTF-8 is refused with its line."""
    data = read_input_bytes(path, what, limit)
    try:
        return data.decode(encoding)
    except UnicodeDecodeError as err:
        line = data[: err.start].count(b"\n") + 1
        raise ConfigError(
            f"{path}: not UTF-8 text (byte 0x{data[err.start]:02x} on line {line}); save the file as UTF-8"
        ) from None


def _check_shape(root: yaml.Node, path: Path) -> None:
    """Refuse a node graph that, aliases expanded, holds more than MAX_NODES nodes or
    MAX_CHARS characters, or nests deeper than MAX_DEPTH, or an alias that holds itself. Iterative: a deep file
    must not exhaust Python's stack here."""
    size: dict[int, int] = {}  # id(node) -> nodes below it, itself included, aliases expanded
    chars: dict[int, int] = {}  # id(node) -> characters of the scalars below it, aliases expanded
    depth: dict[int, int] = {}
    on_path: set[int] = set()
    stack: list[tuple[yaml.Node, bool, str]] = [(root, False, "")]
    while stack:
        node, children_done, field = stack.pop()
        key = id(node)
        at = f" at {field if len(field) <= 60 else field[:57] + '...'}" if field else ""
        if children_done:
            on_path.discard(key)
            kids = _children(node)
            size[key] = 1 + sum(size[id(k)] for k in kids)
            chars[key] = len(node.value) if isinstance(node, yaml.ScalarNode) else sum(chars[id(k)] for k in kids)
            depth[key] = 1 + max((depth[id(k)] for k in kids), default=0)
            if size[key] > MAX_NODES or chars[key] > MAX_CHARS:
                raise ConfigError(
                    f"{path}: more than {MAX_NODES:,} values or {MAX_CHARS:,} characters with "
                    f"its aliases (*name) expanded{at} (near line {node.start_mark.line + 1}); "
                    "an input file is not that large"
                )
            if depth[key] > MAX_DEPTH:
                raise ConfigError(
                    f"{path}: nested more than {MAX_DEPTH} levels deep{at} (near line {node.start_mark.line + 1})"
                )
            continue
        if key in size:
            continue  # an alias met again: its size is known
        if key in on_path:
            raise ConfigError(f"{path}: an alias holds itself{at} (near line {node.start_mark.line + 1})")
        on_path.add(key)
        stack.append((node, True, field))
        if len(on_path) > MAX_DEPTH + 1:
            raise ConfigError(
                f"{path}: nested more than {MAX_DEPTH} levels deep{at} (near line {node.start_mark.line + 1})"
            )
        stack.extend((k, False, name) for k, name in _named_children(node, field) if id(k) not in size)


def _children(node: yaml.Node) -> list[yaml.Node]:
    if isinstance(node, yaml.SequenceNode):
        return list(node.value)
    if isinstance(node, yaml.MappingNode):
        return [part for pair in node.value for part in pair]
    return []


def _named_children(node: yaml.Node, field: str) -> list[tuple[yaml.Node, str]]:
    """:func:`_children` with the field each one is at (``conditions.grid.omega.0``), for messages."""
    dot = f"{field}." if field else ""
    if isinstance(node, yaml.SequenceNode):
        return [(item, f"{dot}{i}") for i, item in enumerate(node.value)]
    if isinstance(node, yaml.MappingNode):
        named = []
        for k, v in node.value:
            label = k.value if isinstance(k, yaml.ScalarNode) else "?"
            named += [(k, field), (v, f"{dot}{label}")]
        return named
    return []


def _load_checked(text: str, path: Path) -> Any:
    """yaml.load with :func:`_check_shape` between composing the nodes and building values."""
    loader = _Loader(text)
    try:
        try:
            node = loader.get_single_node()
        except _TooManyValues as err:
            raise ConfigError(
                f"{path}: more than {MAX_NODES:,} values (near line {err.line}); an input file is not that large"
            ) from None
        if node is None:
            return None
        _check_shape(node, path)
        return loader.construct_document(node)
    finally:
        loader.dispose()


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
    text = read_input_text(path, "YAML file")
    try:
        data = _load_checked(text, path)
    except yaml.YAMLError as err:
        raise ConfigError(f"{path}: not valid YAML: {err}") from err
    except RecursionError:  # PyYAML's composer recurses once per level
        raise ConfigError(f"{path}: nested more than {MAX_DEPTH} levels deep") from None
    except (ValueError, OverflowError) as err:  # e.g. a date like 2001-02-30
        raise ConfigError(f"{path}: not valid YAML: {type(err).__name__}: {err}") from err
    if not isinstance(data, dict):
        raise ConfigError(f"{path}: expected a mapping of keys at the top level")
    return data
