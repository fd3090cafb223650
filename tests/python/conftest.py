"""Fixtures of the Python module's tests (run by ctest: tests/CMakeLists.txt;
by hand: PYTHONPATH=build/python python3 -m pytest tests/python)."""
import os
import pathlib
import sys

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
if not os.environ.get("PYTHONPATH"):
    sys.path.insert(0, str(ROOT / "build" / "python"))


@pytest.fixture
def small_box(tmp_path):
    """The Cornell box at 32 x 24: a render of a few iterations takes a fraction of a second."""
    text = (ROOT / "scenes" / "cornell-box" / "scene.yaml").read_text()
    text = text.replace("width: 256\n  height: 256", "width: 32\n  height: 24")
    assert "width: 32" in text
    path = tmp_path / "box.yaml"
    path.write_text(text)
    return path
