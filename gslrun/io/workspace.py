"""Hash-keyed folders and atomic writes.

A folder's name is the hash of the canonical JSON of everything that
determines its content, so equal inputs find equal folders. Every file a
later step trusts is written through a temporary file and ``os.replace``:
a crash leaves either the old file or the new one, never half of one.

Temporary files and folders are made with the modes a plain ``open`` and
``mkdir`` give (0666 and 0777 less the umask, and a default ACL where the
folder has one), not ``tempfile``'s owner-only 0600 and 0700: results in a
shared project folder or bed cache are readable by whom the umask says.
"""

from __future__ import annotations

import contextlib
import dataclasses
import enum
import errno
import hashlib
import json
import math
import numbers
import os
import secrets
import shutil
from collections.abc import Iterator
from pathlib import Path
from typing import Any

HASH_LENGTH = 16


def canonical(obj: Any) -> Any:
    """Turn ``obj`` into plain JSON data with normalised floats.

    Ints and floats that are equal hash alike (1 and 1.0), floats are
    rounded to 12 significant digits so that 0.1 + 0.2 and 0.3 agree.
    """
    return _walk(obj, _hashable_leaf)


def plain(obj: Any) -> Any:
    """Turn ``obj`` into plain JSON data, its values kept as they are.

    For records such as a run's ``meta.json``: numpy scalars become Python
    numbers, NaN and infinities ``null``, dataclasses dicts; ints stay ints
    and floats keep every digit (unlike :func:`canonical`, which is for keys).
    """
    return _walk(obj, _plain_leaf)


def _walk(obj: Any, leaf) -> Any:
    """Containers (dataclasses, dicts by sorted key, lists, tuples) walked; ``leaf`` for the rest."""
    if dataclasses.is_dataclass(obj) and not isinstance(obj, type):
        return _walk(dataclasses.asdict(obj), leaf)
    if isinstance(obj, dict):
        return {str(k): _walk(v, leaf) for k, v in sorted(obj.items(), key=lambda kv: str(kv[0]))}
    if isinstance(obj, (list, tuple)):
        return [_walk(v, leaf) for v in obj]
    return leaf(obj)


def _hashable_leaf(obj: Any) -> Any:
    if isinstance(obj, enum.Enum):
        return canonical(obj.value)
    if isinstance(obj, Path):
        return str(obj)
    if isinstance(obj, bool) or obj is None or isinstance(obj, str):
        return obj
    if isinstance(obj, (int, float)):
        value = float(obj)
        if not math.isfinite(value):
            raise ValueError(f"cannot hash a non-finite number: {obj!r}")
        return float(f"{value:.12g}")
    if hasattr(obj, "item"):  # numpy scalars
        return canonical(obj.item())
    raise TypeError(f"cannot hash a {type(obj).__name__}: {obj!r}")


def _plain_leaf(obj: Any) -> Any:
    if isinstance(obj, numbers.Number) and type(obj) not in (int, float, bool) and hasattr(obj, "item"):
        obj = obj.item()  # numpy numbers
    if isinstance(obj, float) and not math.isfinite(obj):
        return None
    return obj


def canonical_json(obj: Any) -> str:
    return json.dumps(canonical(obj), sort_keys=True, separators=(",", ":"))


def stable_hash(obj: Any, length: int = HASH_LENGTH) -> str:
    """Hex digest of the canonical JSON of ``obj``."""
    return hashlib.sha256(canonical_json(obj).encode()).hexdigest()[:length]


def code_only(source: str) -> str:
    """A module's code without comments, docstrings or layout: what it does."""
    import ast

    tree = ast.parse(source)
    for node in ast.walk(tree):
        body = getattr(node, "body", None)
        if not (isinstance(body, list) and body and isinstance(body[0], ast.Expr)):
            continue
        first = body[0].value
        if isinstance(first, ast.Constant) and isinstance(first.value, str):
            setattr(node, "body", body[1:] or [ast.Pass()])  # noqa: B010 (any node with a body)
    return ast.dump(tree, annotate_fields=False)


_TEMP_TRIES = 100


def temp_file(folder: Path, prefix: str, suffix: str = ".tmp") -> tuple[int, Path]:
    """A new file of a unique name in ``folder``, open for writing: (descriptor, path).

    Like :func:`tempfile.mkstemp`, but its mode is 0666 less the umask (the
    kernel applies it), as for any file the user writes.
    """
    for _ in range(_TEMP_TRIES):
        path = Path(folder) / f"{prefix}{secrets.token_hex(6)}{suffix}"
        try:
            return os.open(path, os.O_WRONLY | os.O_CREAT | os.O_EXCL | getattr(os, "O_CLOEXEC", 0), 0o666), path
        except FileExistsError:
            continue
    raise FileExistsError(f"no free temporary name {prefix}*{suffix} in {folder}")


def temp_dir(folder: Path, prefix: str, suffix: str = ".tmp") -> Path:
    """A new folder of a unique name in ``folder``: :func:`tempfile.mkdtemp` with the mode 0777 less the umask."""
    for _ in range(_TEMP_TRIES):
        path = Path(folder) / f"{prefix}{secrets.token_hex(6)}{suffix}"
        try:
            path.mkdir(mode=0o777)
            return path
        except FileExistsError:
            continue
    raise FileExistsError(f"no free temporary name {prefix}*{suffix} in {folder}")


def atomic_write_bytes(path: Path, data: bytes) -> None:
    """Write ``data`` to ``path`` whole or not at all, and verified.

    The bytes go to a temporary sibling, are flushed to the disk (fsync: a
    full or failing disk reports here what a plain write may not), read
    back and compared with ``data`` (size and SHA-256), and only then
    renamed over ``path``; the folder is synced so the rename lasts. Any
    failure removes the temporary file and raises an OSError that names
    ``path`` (ENOSPC, EIO, or EIO for bytes that read back differently).
    """
    path = Path(path)
    tmp: Path | None = None
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = temp_file(path.parent, prefix=f".{path.name}.")
        with os.fdopen(fd, "wb") as handle:
            handle.write(data)
            handle.flush()
            os.fsync(handle.fileno())
        _verify_written(tmp, data)
        os.replace(tmp, path)
        _sync_folder(path.parent)
    except BaseException as exc:
        if tmp is not None:
            with contextlib.suppress(OSError):
                os.unlink(tmp)
        if isinstance(exc, OSError) and not isinstance(exc, (BlockingIOError, InterruptedError)):
            raise OSError(exc.errno, exc.strerror or str(exc), str(path)) from exc
        raise


def _verify_written(tmp: Path, data: bytes) -> None:
    """The bytes of ``tmp`` as the disk returns them must be ``data``: else EIO."""
    with open(tmp, "rb") as handle:
        back = handle.read(len(data) + 1)
    if len(back) != len(data) or hashlib.sha256(back).digest() != hashlib.sha256(data).digest():
        raise OSError(errno.EIO, f"{len(back)} bytes read back of {len(data)} written, or other bytes (not kept)")


def _sync_folder(folder: Path) -> None:
    """fsync a folder, so that a rename in it survives a crash (where the file system allows)."""
    try:
        fd = os.open(folder, os.O_RDONLY | getattr(os, "O_DIRECTORY", 0))
    except OSError:
        return
    try:
        os.fsync(fd)
    except OSError as err:
        if err.errno not in (errno.EINVAL, errno.EBADF, errno.ENOTSUP):  # folders some file systems cannot sync
            raise
    finally:
        os.close(fd)


def atomic_write_text(path: Path, text: str) -> None:
    atomic_write_bytes(path, text.encode())


def atomic_savefig(fig: Any, path: Path, **options: Any) -> None:
    """A matplotlib figure written whole or not at all: rendered in memory, then :func:`atomic_write_bytes`
    (an interrupted report leaves the figure before it, or none, never a torn one)."""
    import io

    buffer = io.BytesIO()
    fig.savefig(buffer, format=Path(path).suffix.lstrip(".") or "png", **options)
    atomic_write_bytes(path, buffer.getvalue())


def atomic_write_json(path: Path, obj: Any) -> None:
    atomic_write_text(path, json.dumps(obj, indent=2, sort_keys=True, default=str) + "\n")


def read_json(path: Path) -> Any:
    return json.loads(Path(path).read_text())


@contextlib.contextmanager
def atomic_dir(final: Path) -> Iterator[Path]:
    """Build a folder in a temporary sibling, then move it to ``final``.

    If another process finished ``final`` first, ours is dropped and theirs
    kept: both were built from the same inputs.
    """
    final = Path(final)
    final.parent.mkdir(parents=True, exist_ok=True)
    tmp = temp_dir(final.parent, prefix=f".{final.name}.")
    try:
        yield tmp
        try:
            os.replace(tmp, final)
        except OSError:
            if final.is_dir():  # someone else won the race
                shutil.rmtree(tmp, ignore_errors=True)
            else:
                raise
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
