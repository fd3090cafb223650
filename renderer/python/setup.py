"""pip's way in: `pip install renderer/python` builds the module with the
project's CMake (into build-python/, or $SPBPM_BUILD_DIR: a folder that CMake
has configured already is built as it is configured) and installs the package with what it needs at run
time beside it: the spbpm command (for spbpm.batch), the image module and the
colour configs. docs/python.md has the commands."""
import os
import re
import shutil
import subprocess
import sys

from setuptools import Command, setup
from setuptools.command.build import build
from setuptools.dist import Distribution

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))


def version():
    with open(os.path.join(ROOT, "CMakeLists.txt"), encoding="utf-8") as f:
        return re.search(r"project\(spbpm VERSION ([0-9.]+)", f.read()).group(1)


def cmake_folder():
    return os.path.abspath(os.environ.get("SPBPM_BUILD_DIR") or os.path.join(ROOT, "build-python"))


class BinaryDistribution(Distribution):
    def has_ext_modules(self):  # a wheel for this platform and Python
        return True


class BuildWithCMake(Command):
    """Builds the module with CMake and lays the package out in the build's lib folder."""

    user_options = []

    def initialize_options(self):
        pass

    def finalize_options(self):
        pass

    def run(self):
        cmake = cmake_folder()
        if not os.path.exists(os.path.join(cmake, "CMakeCache.txt")):  # a configured folder is used as it is
            subprocess.check_call(["cmake", "-S", ROOT, "-B", cmake, "-G", "Ninja", "-DCMAKE_BUILD_TYPE=Release",
                                   f"-DPython_EXECUTABLE={sys.executable}"])
        subprocess.check_call(["cmake", "--build", cmake, "--target", "spbpm_python"])
        package = os.path.join(self.get_finalized_command("build").build_lib, "spbpm")
        shutil.copytree(os.path.join(cmake, "python", "spbpm"), package, dirs_exist_ok=True)
        os.makedirs(os.path.join(package, "bin"), exist_ok=True)
        shutil.copy2(os.path.join(cmake, "renderer", "spbpm"), os.path.join(package, "bin", "spbpm"))
        shutil.copy2(os.path.join(cmake, "renderer", "libspbpm_image_module.so"), package)
        shutil.copytree(os.path.join(ROOT, "configs"), os.path.join(package, "configs"), dirs_exist_ok=True)


class BuildFirstWithCMake(build):
    sub_commands = [("build_cmake", None)] + build.sub_commands


setup(
    name="spbpm",
    version=version(),
    description="Stochastic progressive backward photon mapping: a physically based light-simulation renderer",
    python_requires=">=3.9",
    install_requires=["numpy"],
    packages=[],
    cmdclass={"build": BuildFirstWithCMake, "build_cmake": BuildWithCMake},
    distclass=BinaryDistribution,
    zip_safe=False,
    # setuptools' own build files in the CMake folder too, not in the source tree.
    options={"build": {"build_base": os.path.join(cmake_folder(), "setuptools")},
             "egg_info": {"egg_base": cmake_folder()}},
)
