"""The Python package as installed: scripts/test.sh builds the wheel, installs it into a fresh
venv and runs tests/python from outside the source tree with MOVA_TEST_INSTALLED=1, so a file
missing from the wheel (the extension, a .py or .pyi of python/mova, py.typed, the CLI, the
sample data) or a broken console script fails here. cli_path(), sample_data_dir() and
`python -m mova` are checked in either case (installed or PYTHONPATH=build/<dir>/python)."""
import importlib.metadata
import json
import os
import pathlib
import re
import subprocess
import sys
import sysconfig

import pytest

import mova
import mova._cli

ROOT = pathlib.Path(__file__).resolve().parents[2]
SOURCE_PACKAGE = ROOT / "python" / "mova"
PACKAGE = pathlib.Path(mova.__file__).resolve().parent
RECORDING = "phone_rest_tremor_right_hand.csv"

installed = pytest.mark.skipif(
    os.environ.get("MOVA_TEST_INSTALLED") != "1",
    reason="checks the installed package: scripts/test.sh runs them with MOVA_TEST_INSTALLED=1 "
           "against the wheel it installs into build/venv")


def run(*command, cwd=None):
    return subprocess.run([str(part) for part in command], capture_output=True, text=True,
                          timeout=120, cwd=cwd)


# ---- either way: where the CLI and the sample data are ----

def test_cli_path_is_an_executable_mova():
    path = mova.cli_path()
    assert path.name == "mova" and path.is_file() and os.access(path, os.X_OK)


def test_sample_data_dir_holds_the_bundled_recording():
    data = mova.sample_data_dir()
    assert (data / RECORDING).is_file() and (data / "README.md").is_file()
    assert (data / RECORDING).read_bytes() == (ROOT / "data" / RECORDING).read_bytes()


def test_python_m_mova_runs_the_cli_named_mova():
    result = run(sys.executable, "-m", "mova", "--help")
    assert result.returncode == 0, result.stderr
    assert re.search(r"^Usage: mova \[OPTIONS\]", result.stdout, re.MULTILINE), result.stdout


def test_cli_exit_code_and_message_pass_through(tmp_path):
    missing = tmp_path / "missing.csv"
    result = run(sys.executable, "-m", "mova", "info", missing)
    assert result.returncode == 2  # bad input, from the C++ tool itself (not a Python traceback)
    assert result.stderr.startswith(f"mova: error: {missing}: no such file"), result.stderr


def test_console_script_without_its_cli_says_what_to_do(monkeypatch, capsys):
    def missing():
        raise FileNotFoundError("the mova CLI is missing from the installed package (/x/bin/mova)")

    monkeypatch.setattr(mova._cli, "cli_path", missing)
    assert mova._cli.main() == 2
    assert "mova: the mova CLI is missing" in capsys.readouterr().err


# ---- the installed package (MOVA_TEST_INSTALLED=1) ----

@installed
def test_mova_comes_from_the_venv_not_the_source_tree():
    platlib = pathlib.Path(sysconfig.get_paths()["platlib"]).resolve()
    assert PACKAGE == platlib / "mova", f"mova imported from {PACKAGE}, not {platlib}"
    assert pathlib.Path(sys.prefix).resolve() in PACKAGE.parents
    for entry in sys.path:
        folder = pathlib.Path(entry or os.getcwd()).resolve()
        assert folder != ROOT / "python", "the source folder python/ is on sys.path"
        assert folder == platlib or not (folder / "mova" / "__init__.py").exists(), \
            f"another package mova is on sys.path, in {folder}"


@installed
def test_the_package_holds_the_extension_for_this_python():
    extension = PACKAGE / f"_mova{sysconfig.get_config_var('EXT_SUFFIX')}"
    assert extension.is_file(), sorted(path.name for path in PACKAGE.iterdir())
    assert pathlib.Path(mova._mova.__file__).resolve() == extension


@installed
def test_every_file_of_python_mova_is_installed_unchanged():
    sources = sorted(path for pattern in ("*.py", "*.pyi", "py.typed")
                     for path in SOURCE_PACKAGE.glob(pattern))
    assert any(path.name == "__init__.py" for path in sources)
    for source in sources:
        installed_file = PACKAGE / source.name
        assert installed_file.is_file(), f"{source.name} of python/mova is not in the package"
        assert installed_file.read_bytes() == source.read_bytes(), source.name


@installed
def test_the_stubs_are_marked_typed():
    # PEP 561: type checkers read the stubs of an installed package only beside py.typed.
    if not (SOURCE_PACKAGE / "_mova.pyi").exists():
        pytest.skip("python/mova/_mova.pyi does not exist in this source tree")
    assert (PACKAGE / "_mova.pyi").is_file()
    assert (PACKAGE / "py.typed").is_file()


@installed
def test_the_package_holds_the_cli_and_its_sample_data():
    cli = PACKAGE / "bin" / "mova"
    assert cli.is_file() and os.access(cli, os.X_OK)
    assert mova.cli_path() == cli
    data = PACKAGE / "share" / "mova" / "data"
    assert mova.sample_data_dir() == data
    for name in (RECORDING, "README.md"):
        assert (data / name).read_bytes() == (ROOT / "data" / name).read_bytes(), name


@installed
def test_metadata_version_is_the_cmake_project_version():
    cmake = (ROOT / "CMakeLists.txt").read_text(encoding="utf-8")
    project_version = re.search(r"project\(mova VERSION ([0-9.]+)", cmake).group(1)
    assert mova.__version__ == project_version
    assert importlib.metadata.version("mova") == mova.__version__


@installed
def test_console_script_mova_from_the_venv():
    script = pathlib.Path(sys.executable).parent / "mova"
    assert script.is_file(), f"no console script beside {sys.executable}"
    result = run(script, "--help")
    assert result.returncode == 0, result.stderr
    assert re.search(r"^Usage: mova \[OPTIONS\] SUBCOMMAND", result.stdout, re.MULTILINE), \
        result.stdout


@installed
def test_mova_demo_runs_on_the_packaged_sample_data(tmp_path):
    # About 1 s (measured); the timeout is there so a hang fails instead of blocking CI.
    script = pathlib.Path(sys.executable).parent / "mova"
    result = run(script, "demo", "--output-dir", tmp_path / "out", cwd=tmp_path)
    assert result.returncode == 0, result.stderr[-2000:]
    demo = json.loads((tmp_path / "out" / "demo.json").read_text(encoding="utf-8"))
    # The CLI looks for <exe>/../share/mova/data before the source tree it was built from.
    assert pathlib.Path(demo["phone"]["file"]).resolve() == PACKAGE / "share" / "mova" / "data" / RECORDING
    rows = len((ROOT / "data" / RECORDING).read_text(encoding="utf-8").splitlines()) - 1
    assert demo["phone"]["samples"] == rows  # every data row of the CSV (one header line)
