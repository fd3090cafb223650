"""The worked example of docs/python.md, run as it is written there."""
import json
import os
import pathlib
import re
import subprocess
import sys

from conftest import ROOT


def example_code():
    text = (ROOT / "docs" / "python.md").read_text()
    match = re.search(r"<!-- the worked example -->\n```python\n(.*?)```", text, re.S)
    assert match, "docs/python.md has no worked example"
    return match.group(1)


def test_the_worked_example_runs_and_says_what_it_claims(tmp_path):
    # Run from a folder holding the source tree's scenes and references.
    for folder in ("scenes", "tests"):
        (tmp_path / folder).symlink_to(ROOT / folder)
    done = subprocess.run([sys.executable, "-c", example_code()], cwd=tmp_path, capture_output=True, text=True,
                          env=dict(os.environ, PYTHONPATH=os.pathsep.join(sys.path)), timeout=600)
    assert done.returncode == 0, done.stderr
    print(done.stdout)
    for name in ("cornell-box.exr", "cornell-box.png", "cornell-box.json", "convergence.png"):
        assert (tmp_path / name).stat().st_size > 0, name
    record = json.loads((tmp_path / "cornell-box.json").read_text())
    assert record["stop_reason"] == "accuracy" and record["estimated_error"] <= 0.05
    estimated, true, ratio = map(float, re.search(
        r"estimated error ([0-9.]+)%, error against the reference ([0-9.]+)%, mean luminance ratio ([0-9.]+)",
        done.stdout).groups())
    # The estimate's calibration (docs/method.md): the true error, the
    # reference's own noise taken out in quadrature, within [0.7, 1.4] of it.
    reference_error = json.loads((ROOT / "tests" / "references" / "cornell-box.json").read_text())["estimated_error"]
    own = (max(true**2 - (100 * reference_error) ** 2, 0)) ** 0.5
    assert 0.7 <= own / estimated <= 1.4, (own, estimated)
    assert abs(ratio - 1) < 0.02
