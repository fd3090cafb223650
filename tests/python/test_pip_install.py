"""`pip install renderer/python` makes a package that works on its own: the
command, the image module and the colour configs go with it."""
import os
import pathlib
import subprocess
import sys

from conftest import ROOT

CHECK = r"""
import os, sys
import spbpm
here = os.path.dirname(spbpm.__file__)
assert here.startswith(sys.argv[1]), here
assert spbpm.command() == os.path.join(here, "bin", "spbpm")
assert os.environ["SPBPM_IMAGE_MODULE"].startswith(here)
assert os.environ["SPBPM_CONFIG_DIR"] == os.path.join(here, "configs")
scene = spbpm.load(sys.argv[2], defines={"res": "16"})  # PNG and EXR textures, through the image module
result = spbpm.render(scene, iterations=2, output="textured.exr")
assert result.image.shape == (16, 16, 3) and os.path.getsize("textured.png") > 0
print("ok")
"""


def test_pip_installs_a_package_that_works_on_its_own(tmp_path):
    site = tmp_path / "site"
    build = os.environ.get("SPBPM_TEST_BUILD_DIR", str(ROOT / "build"))
    subprocess.run([sys.executable, "-m", "pip", "install", "--quiet", "--no-build-isolation", "--no-deps",
                    "--no-index", "--target", str(site), str(ROOT / "renderer" / "python")],
                   check=True, env=dict(os.environ, SPBPM_BUILD_DIR=build))
    env = {k: v for k, v in os.environ.items() if not k.startswith("SPBPM_")}
    env["PYTHONPATH"] = str(site)
    done = subprocess.run([sys.executable, "-c", CHECK, str(site), str(ROOT / "tests/scenes/mitsuba/textures.xml")],
                          cwd=tmp_path, env=env, capture_output=True, text=True)
    assert done.returncode == 0 and done.stdout.strip() == "ok", done.stderr
