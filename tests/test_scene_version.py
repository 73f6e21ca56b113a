"""The key policy's guard: scene code that changes must say whether results may change.

Keys hash inputs, templates and a version (gslrun/store/keys.py), not code. This
test keeps the protection hashing code gave: the code of each group is
compared with the hash recorded for its version in tests/data/scene_code.json.
"""

import json
from pathlib import Path

from gslrun.store import keys

RECORD = Path(__file__).parent / "data" / "scene_code.json"
HOW = (
    "If results may change, bump {var} in gslrun/store/keys.py (every stored {what} then reruns); "
    "if it is a refactor only, keep the version. Then re-record the hash: `make scene-code`."
)
WHAT = {"scene": "wheel run and bed", "calibration": "calibration case"}


def test_every_code_group_is_recorded():
    assert set(json.loads(RECORD.read_text())) == set(keys.CODE_GROUPS) == set(keys.VERSIONS)


def test_scene_code_matches_the_hash_recorded_for_its_version():
    recorded = json.loads(RECORD.read_text())
    for group, now in keys.code_hashes().items():
        then = recorded[group]
        how = HOW.format(var=keys.VERSIONS[group], what=WHAT[group])
        assert now["version"] == then["version"], (
            f"{keys.VERSIONS[group]} is {now['version']}, the recorded hash is of version {then['version']}: "
            f"re-record it (`make scene-code`)"
        )
        assert now["code"] == then["code"], (
            f"the {group} code ({', '.join(keys.CODE_GROUPS[group])}) differs from the code recorded for "
            f"version {then['version']}. {how}"
        )


def test_comments_docstrings_and_layout_do_not_count():
    a = 'def f(x):\n    """Doc."""\n    return x + 1  # why\n'
    b = "def f(x):\n\n    return (x +\n            1)\n"
    c = "def f(x):\n    return x + 2\n"
    assert keys.code_only(a) == keys.code_only(b) != keys.code_only(c)


def test_a_key_holds_no_code_only_templates_and_the_version(monkeypatch):
    before = keys.wheel_scene()
    monkeypatch.setattr(keys, "SCENE_VERSION", keys.SCENE_VERSION + 1)
    assert keys.wheel_scene() != before
    monkeypatch.undo()
    assert keys.wheel_scene() == before


def test_an_edited_template_changes_the_wheel_and_bed_keys(tmp_path, monkeypatch):
    import shutil

    from gslrun.scene.decks import templates_dir

    copy = tmp_path / "templates"
    shutil.copytree(templates_dir(), copy)
    scene, beds, calib = keys.wheel_scene(), keys.bed_templates(), keys.calibration_templates()
    monkeypatch.setenv("GSLRUN_TEMPLATES", str(copy))
    assert (keys.wheel_scene(), keys.bed_templates(), keys.calibration_templates()) == (scene, beds, calib)
    settle = copy / "bed_settle.j2"
    settle.write_text(settle.read_text() + "\n# edited\n")
    assert keys.wheel_scene() != scene and keys.bed_templates() != beds
    assert keys.calibration_templates() == calib
