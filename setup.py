"""Builds the inshape Python package (python/inshape plus the native _inshape and _identify
extensions) for `pip install --no-build-isolation .`.

The extensions and the shared libraries they link come from a CMake build of this repository:
  - INSHAPE_BUILD_DIR set: that build, as it is (configured with this Python and built; `make build`),
    so installing does not compile the library a second time;
  - otherwise: a Release build into build-pip/ (CMake and the Debian packages of scripts/install-deps).
Either way `cmake --install` stages it (CMake rewrites the run paths to the installed ones) and the
package takes the staged Python package and every libinshape*.so beside its extensions, which find
them through their $ORIGIN run path: the installed package needs neither PYTHONPATH nor the build.
"""
import glob
import os
import re
import shutil
import subprocess
import sys
import sysconfig
import tempfile

from setuptools import Distribution, setup
from setuptools.command.build_py import build_py

ROOT = os.path.dirname(os.path.abspath(__file__))
BUILD = os.path.abspath(os.environ.get("INSHAPE_BUILD_DIR") or os.path.join(ROOT, "build-pip"))
# setuptools' own scratch (build/, *.egg-info) goes under the CMake build, not into the source tree.
SCRATCH = os.path.join(BUILD, "python-wheel")


def project_version():
    with open(os.path.join(ROOT, "CMakeLists.txt"), encoding="utf-8") as f:
        m = re.search(r"project\(inshape VERSION ([0-9.]+)", f.read())
    if not m:
        sys.exit("setup.py: no project(inshape VERSION ...) in CMakeLists.txt")
    return m.group(1)


def cmake_build():
    """The CMake build to take the native part from (configured and built here when none is given)."""
    build = BUILD
    if os.environ.get("INSHAPE_BUILD_DIR"):
        if not os.path.isfile(os.path.join(build, "CMakeCache.txt")):
            sys.exit(f"setup.py: INSHAPE_BUILD_DIR={build} is not a CMake build of inshape (no CMakeCache.txt)")
        return build
    subprocess.check_call(["cmake", "-S", ROOT, "-B", build, "-DCMAKE_BUILD_TYPE=Release",
                           f"-DPython_EXECUTABLE={sys.executable}", "-DINSHAPE_BUILD_TESTS=OFF",
                           "-DINSHAPE_BUILD_BENCH=OFF", "-DINSHAPE_BUILD_EXAMPLES=OFF", "-DINSHAPE_BUILD_CLI=OFF"])
    subprocess.check_call(["cmake", "--build", build, "--target", "_inshape", "_identify",
                           "-j", os.environ.get("JOBS", str(os.cpu_count() or 1))])
    return build


class BuildPyWithNative(build_py):
    def run(self):
        super().run()
        build = cmake_build()
        suffix = sysconfig.get_config_var("EXT_SUFFIX")
        with tempfile.TemporaryDirectory() as prefix:
            subprocess.check_call(["cmake", "--install", build, "--prefix", prefix], stdout=subprocess.DEVNULL)
            staged = glob.glob(os.path.join(prefix, "lib*", "python3*", "*-packages", "inshape"))
            if not staged:
                sys.exit(f"setup.py: {build} installs no Python package (configured with -DINSHAPE_BUILD_PYTHON=OFF?)")
            target = os.path.join(self.build_lib, "inshape")
            os.makedirs(target, exist_ok=True)
            for ext in ("_inshape", "_identify"):
                found = glob.glob(os.path.join(staged[0], ext + ".*.so"))
                if not found:
                    sys.exit(f"setup.py: {build} has no {ext} extension: build it first (make build)")
                if not found[0].endswith(suffix):
                    sys.exit(f"setup.py: {os.path.basename(found[0])} was built for another Python than "
                             f"{sys.executable} (wants *{suffix}): configure with -DPython_EXECUTABLE={sys.executable}")
            for f in os.listdir(staged[0]):
                shutil.copy2(os.path.join(staged[0], f), target)
            # The libraries by their SONAME (libinshape.so.0, ...), the names the extensions ask for.
            for lib in glob.glob(os.path.join(prefix, "lib*", "libinshape*.so.*")):
                name = os.path.basename(lib)
                if re.fullmatch(r"libinshape[a-z_]*\.so\.[0-9]+", name):
                    shutil.copyfile(os.path.realpath(lib), os.path.join(target, name))


class BinaryDistribution(Distribution):
    """A platform wheel: the package carries native code."""

    def has_ext_modules(self):
        return True


os.makedirs(SCRATCH, exist_ok=True)
setup(
    version=project_version(),
    options={"build": {"build_base": SCRATCH}, "egg_info": {"egg_base": SCRATCH}},
    packages=["inshape"],
    package_dir={"inshape": "python/inshape"},
    package_data={"inshape": ["py.typed", "*.pyi"]},
    cmdclass={"build_py": BuildPyWithNative},
    distclass=BinaryDistribution,
    zip_safe=False,
)
