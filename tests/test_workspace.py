"""Hashing and atomic writes."""

import os

import pytest

from gslrun.io.workspace import atomic_dir, atomic_write_text, canonical_json, stable_hash


def test_hash_is_pinned_and_ignores_key_order_and_int_float():
    a = {"g": 9.81, "n": 1, "name": "x", "list": [1, 2.5]}
    b = {"list": [1.0, 2.5], "name": "x", "n": 1.0, "g": 9.81}
    assert stable_hash(a) == stable_hash(b)
    # Pinned: a change here re-keys every existing run folder. Do it knowingly.
    assert canonical_json(a) == '{"g":9.81,"list":[1.0,2.5],"n":1.0,"name":"x"}'
    assert stable_hash(a) == "5e21b9218b26d74f"


def test_hash_normalises_float_noise_but_not_real_changes():
    assert stable_hash({"x": 0.1 + 0.2}) == stable_hash({"x": 0.3})
    assert stable_hash({"x": 0.3}) != stable_hash({"x": 0.3001})


def test_non_finite_values_cannot_be_hashed():
    with pytest.raises(ValueError):
        stable_hash({"x": float("nan")})


def test_atomic_write_leaves_no_temporary_files(tmp_path):
    path = tmp_path / "a" / "f.txt"
    atomic_write_text(path, "one")
    atomic_write_text(path, "two")
    assert path.read_text() == "two"
    assert os.listdir(path.parent) == ["f.txt"]


def test_atomic_dir_is_all_or_nothing(tmp_path):
    final = tmp_path / "bed"
    with pytest.raises(RuntimeError):
        with atomic_dir(final) as tmp:
            (tmp / "half").write_text("x")
            raise RuntimeError("crash")
    assert not final.exists() and os.listdir(tmp_path) == []
    with atomic_dir(final) as tmp:
        (tmp / "whole").write_text("x")
    assert (final / "whole").read_text() == "x"


def test_plain_keeps_values_and_writes_non_finite_numbers_as_null():
    import numpy as np

    from gslrun.io.workspace import plain

    data = {"n": np.int64(3), "x": np.float64(0.1), "bad": [float("nan"), np.float64("inf")], 2: 1}
    assert plain(data) == {"n": 3, "x": 0.1, "bad": [None, None], "2": 1}
    assert type(plain(data)["n"]) is int and type(plain(data)["x"]) is float
