"""Numbers in study and material files read as a scientist writes them."""

import yaml

from gslrun.io.yamlio import load_yaml, parse_scalar


def test_exponent_without_a_dot_is_a_number(tmp_path):
    f = tmp_path / "m.yaml"
    f.write_text("youngs_modulus: 2e7\nk_c: 6E+3\nmu: 0.7\nname: fjs1\nflag: true\nnothing: null\n")
    data = load_yaml(f)
    assert data == {"youngs_modulus": 2e7, "k_c": 6e3, "mu": 0.7, "name": "fjs1", "flag": True, "nothing": None}
    assert isinstance(data["youngs_modulus"], float)
    assert yaml.safe_load("a: 2e7") == {"a": "2e7"}  # the stock loader is left as it was


def test_scalars_from_the_command_line():
    assert parse_scalar("1e-3") == 1e-3 and parse_scalar("-2.5E2") == -250.0
    assert parse_scalar("4") == 4 and parse_scalar("null") is None
    assert parse_scalar("e7") == "e7" and parse_scalar("3e") == "3e"  # not numbers
