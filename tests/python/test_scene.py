"""spbpm.load, spbpm.Scene and spbpm.SceneError."""
import ast
import pathlib

import pytest

import spbpm
from conftest import ROOT


def test_load_reads_the_scene_and_its_settings(small_box):
    scene = spbpm.load(str(small_box))
    assert (scene.width, scene.height) == (32, 24)
    assert scene.path == str(small_box)
    assert scene.settings["integrator"] == "spbpm"
    assert scene.settings["time_limit"] == 600
    assert scene.settings["accuracy"] is None
    assert scene.settings["effects"] == ["direct", "indirect", "caustics", "volume"]


def test_overrides_are_a_settings_layer_over_the_scene(small_box):
    scene = spbpm.load(str(small_box), accuracy=0.02, iterations=10, method="sync", effects=["direct", "caustics"],
                       kernel_edges=False, alpha=0.75)
    s = scene.settings
    assert (s["accuracy"], s["iterations"], s["method"], s["kernel_edges"], s["alpha"]) == (0.02, 10, "sync", False, 0.75)
    assert s["effects"] == ["direct", "caustics"]
    assert scene.effects["active"] == ["direct"]  # no specular surface: no caustics
    assert "caustics" not in scene.effects["possible"]
    assert "specular" in scene.effects["reasons"]["caustics"]
    assert scene.effects["summary"].startswith("effects: direct")


def test_a_bad_setting_names_the_function_and_key(small_box):
    with pytest.raises(spbpm.SceneError) as error:
        spbpm.load(str(small_box), accuracy=-1)
    assert (error.value.file, error.value.key) == ("spbpm.load", "accuracy")
    with pytest.raises(spbpm.SceneError) as error:
        spbpm.load(str(small_box), no_such_setting=1)
    assert "no_such_setting" in str(error.value)


def test_a_bad_scene_raises_scene_error_with_file_line_and_key(tmp_path, small_box):
    lines = small_box.read_text().splitlines()
    line = next(i for i, l in enumerate(lines) if l.strip().startswith("white:")) + 1
    lines[line - 1] = "  white: {type: diffuse, reflectance: [2, 0.5, 0.5]}"
    bad = tmp_path / "bad.yaml"
    bad.write_text("\n".join(lines) + "\n")
    with pytest.raises(spbpm.SceneError) as error:
        spbpm.load(str(bad))
    e = error.value
    assert isinstance(e, ValueError)
    assert (e.file, e.line) == (str(bad), line)
    assert e.key == "materials.white.reflectance"
    assert e.reason and e.reason in str(e)


def test_a_missing_file_is_an_error_naming_it(tmp_path):
    with pytest.raises(Exception, match="nowhere.yaml"):
        spbpm.load(str(tmp_path / "nowhere.yaml"))


def test_an_xml_scene_takes_its_defines():
    path = str(ROOT / "tests" / "scenes" / "mitsuba" / "surfaces.xml")
    assert spbpm.load(path).width == 64
    assert spbpm.load(path, defines={"res": "16"}).width == 16


def test_the_stubs_cover_the_extension():
    stub = ast.parse((pathlib.Path(spbpm.__file__).parent / "_spbpm.pyi").read_text())
    stubbed = {n.name for n in stub.body if isinstance(n, (ast.FunctionDef, ast.ClassDef))}
    stubbed |= {n.target.id for n in stub.body if isinstance(n, ast.AnnAssign)}
    public = {name for name in dir(spbpm._spbpm) if not name.startswith("_")}
    assert public == stubbed
    for name in public:
        assert getattr(spbpm._spbpm, name).__doc__ or name == "command", name


def test_numpy_scalars_are_settings_too(small_box):
    import numpy as np
    s = spbpm.load(small_box, accuracy=np.float64(0.05), alpha=np.float32(0.75), iterations=np.int64(10),
                   kernel_edges=np.bool_(False)).settings
    assert (s["accuracy"], s["alpha"], s["iterations"], s["kernel_edges"]) == (0.05, 0.75, 10, False)
