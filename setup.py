"""Builds the Python package `mova` with CMake (the metadata is in pyproject.toml).

setuptools does not compile anything itself: build_ext runs CMake on the project, builds only
the targets mova_python (the extension) and mova_cli (the `mova` tool, shipped in the package),
then installs CMake's `python_package` component into the package directory (the extension,
python/mova's .py/.pyi files and py.typed, bin/mova and share/mova/data).

The build directory, so that an install reuses what scripts/test.sh or scripts/demo.sh built:
  1. $MOVA_BUILD_DIR, if set;
  2. else build/release, if it is configured (it holds a CMakeCache.txt);
  3. else build/python, configured here with the library flags of build/release (Release,
     warnings as errors, no sanitizer), so ccache serves the objects build/release compiled.
An existing build directory is never reconfigured with other options: changing its flags would
recompile everything (15-20 minutes on two cores).
"""
import os
import re
import shutil
import subprocess
import sys
import sysconfig
from pathlib import Path

from setuptools import Extension, setup
from setuptools.command.build import build
from setuptools.command.build_ext import build_ext

ROOT = Path(__file__).resolve().parent


def project_version():
    text = (ROOT / "CMakeLists.txt").read_text(encoding="utf-8")
    match = re.search(r"project\(\s*mova\s+VERSION\s+([0-9.]+)", text)
    if match is None:
        raise RuntimeError(f"{ROOT / 'CMakeLists.txt'}: no 'project(mova VERSION x.y.z' found")
    return match.group(1)


def say(message):
    # pip shows a build's output with -v (scripts/install-python.sh passes it).
    print(f"mova setup.py: {message}", file=sys.stderr, flush=True)


def run(command, env):
    say(" ".join(str(part) for part in command))
    subprocess.run([str(part) for part in command], check=True, env=env)


def read_cache(build_dir):
    """The entries NAME:TYPE=VALUE of BUILD_DIR/CMakeCache.txt, as {NAME: VALUE}."""
    entries = {}
    for line in (build_dir / "CMakeCache.txt").read_text(encoding="utf-8").splitlines():
        match = re.match(r"([^#/][^:=]*):[A-Z]+=(.*)", line)
        if match:
            entries[match.group(1)] = match.group(2)
    return entries


def choose_build_dir():
    given = os.environ.get("MOVA_BUILD_DIR")
    if given:
        return Path(given).resolve()
    release = ROOT / "build" / "release"
    if (release / "CMakeCache.txt").exists():
        return release
    return ROOT / "build" / "python"


def check_configured(build_dir, ext_suffix):
    """Stops with what to do when BUILD_DIR cannot give this interpreter's package."""
    cache = read_cache(build_dir)
    fix = f"set MOVA_BUILD_DIR to another directory, or remove {build_dir}"
    for option in ("MOVA_BUILD_PYTHON", "MOVA_BUILD_CLI"):
        if cache.get(option, "ON").upper() in ("OFF", "0", "FALSE", "NO"):
            raise SystemExit(f"error: {build_dir} is configured with {option}=OFF; {fix}")
    if cache.get("MOVA_SANITIZE", "OFF").upper() in ("ON", "1", "TRUE", "YES"):
        raise SystemExit(f"error: {build_dir} is a sanitizer build (MOVA_SANITIZE=ON), whose "
                         f"extension loads only under the sanitizer runtime; {fix}")
    built_for = cache.get("PYTHON_MODULE_EXTENSION")
    if built_for and built_for != ext_suffix:
        raise SystemExit(
            f"error: {build_dir} was configured for another Python "
            f"({cache.get('Python3_EXECUTABLE', '?')}, extension suffix {built_for}) than the "
            f"one building the package ({sys.executable}, {ext_suffix}); {fix}")


class CMakeExtension(Extension):
    """The extension mova._mova, which CMake builds (setuptools compiles no source)."""

    def __init__(self, name):
        super().__init__(name, sources=[])


class CMakeBuild(build_ext):
    def build_extension(self, ext):
        if self.inplace:
            raise SystemExit(
                "error: mova does not support editable (in-place) installs, which would put the "
                "extension and the CLI into python/mova; for development use "
                "PYTHONPATH=build/release/python, or install with scripts/install-python.sh")
        package_dir = Path(self.get_ext_fullpath(ext.name)).resolve().parent
        ext_suffix = sysconfig.get_config_var("EXT_SUFFIX")
        if shutil.which("cmake") is None:
            raise SystemExit("error: cmake is not on PATH; scripts/install-deps.sh installs it and "
                             "the other build dependencies (Debian packages)")
        build_dir = choose_build_dir()
        env = dict(os.environ)
        # As scripts/common.sh: relative paths in ccache's keys, so other checkouts' objects hit.
        env.setdefault("CCACHE_DIR", str(Path.home() / ".cache" / "mova-ccache"))
        env.setdefault("CCACHE_BASEDIR", str(ROOT))

        if (build_dir / "CMakeCache.txt").exists():
            say(f"reusing the configured build directory {build_dir}")
            check_configured(build_dir, ext_suffix)
        else:
            say(f"configuring {build_dir} (a first build compiles the library: several minutes)")
            # The interpreter itself, not a venv's link to it, which may be deleted later.
            python = os.path.realpath(sys.executable)
            run(["cmake", "-S", ROOT, "-B", build_dir, "-DCMAKE_BUILD_TYPE=Release",
                 "-DMOVA_WERROR=ON", "-DMOVA_SANITIZE=OFF", "-DMOVA_BUILD_CLI=ON",
                 "-DMOVA_BUILD_PYTHON=ON", "-DMOVA_BUILD_TESTS=OFF", "-DMOVA_BUILD_BENCH=OFF",
                 f"-DPython3_EXECUTABLE={python}"], env)
        jobs = env.get("CMAKE_BUILD_PARALLEL_LEVEL") or str(os.cpu_count() or 1)
        run(["cmake", "--build", build_dir, "-j", jobs, "--target", "mova_python", "mova_cli"],
            env)
        run(["cmake", "--install", build_dir, "--component", "python_package", "--prefix",
             package_dir], env)

        extension = package_dir / f"_mova{ext_suffix}"
        if not extension.exists():
            found = sorted(path.name for path in package_dir.glob("_mova*"))
            raise SystemExit(
                f"error: {build_dir} built {found or 'no extension'}, not {extension.name} for "
                f"{sys.executable}; set MOVA_BUILD_DIR to another directory, or remove "
                f"{build_dir}")


class CleanBuild(build):
    """Starts the package directory afresh, so a file deleted from python/mova is not shipped."""

    def run(self):
        stale = Path(self.build_lib) / "mova"
        if stale.exists():
            shutil.rmtree(stale)
        super().run()


setup(
    version=project_version(),
    ext_modules=[CMakeExtension("mova._mova")],
    cmdclass={"build": CleanBuild, "build_ext": CMakeBuild},
    # setuptools' own build and metadata directories, under build/ (ignored by git), not in
    # the source folders.
    options={"build": {"build_base": str(ROOT / "build" / "setuptools")},
             "egg_info": {"egg_base": str(ROOT / "build" / "setuptools")}},
    zip_safe=False,
)
