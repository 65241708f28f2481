"""Where the files shipped beside the module are: the `mova` CLI and the sample data.

Installed (pip, scripts/install-python.sh), the package holds them itself: mova/bin/mova and
mova/share/mova/data. Imported from a CMake build tree (PYTHONPATH=build/<dir>/python), they are
that tree's apps/mova/mova and the source tree's data/ folder.
"""
import re
from pathlib import Path
from typing import Optional

_PACKAGE = Path(__file__).resolve().parent
_SAMPLE_RECORDING = "phone_rest_tremor_right_hand.csv"


def _build_tree() -> Optional[Path]:
    """The CMake build directory this package was copied into, or None when installed."""
    build_dir = _PACKAGE.parent.parent  # build/<dir>/python/mova -> build/<dir>
    return build_dir if (build_dir / "CMakeCache.txt").is_file() else None


def cli_path() -> Path:
    """The `mova` command-line tool that goes with this module (the console script `mova` and
    `python -m mova` run it). Raises FileNotFoundError when neither location has it."""
    bundled = _PACKAGE / "bin" / "mova"
    if bundled.is_file():
        return bundled
    build_dir = _build_tree()
    if build_dir is not None:
        built = build_dir / "apps" / "mova" / "mova"
        if built.is_file():
            return built
        raise FileNotFoundError(
            f"the mova CLI is not built in {build_dir}: run "
            f"`cmake --build {build_dir} --target mova_cli`")
    raise FileNotFoundError(
        f"the mova CLI is missing from the installed package ({bundled}); reinstall it "
        "(scripts/install-python.sh)")


def sample_data_dir() -> Path:
    """The folder of the bundled sample recordings (phone_rest_tremor_right_hand.csv and its
    README.md). Raises FileNotFoundError when neither location has them."""
    bundled = _PACKAGE / "share" / "mova" / "data"
    if (bundled / _SAMPLE_RECORDING).is_file():
        return bundled
    build_dir = _build_tree()
    if build_dir is not None:
        cache = (build_dir / "CMakeCache.txt").read_text(encoding="utf-8")
        source = re.search(r"^mova_SOURCE_DIR:STATIC=(.*)$", cache, re.MULTILINE)
        if source is not None:
            data = Path(source.group(1)) / "data"
            if (data / _SAMPLE_RECORDING).is_file():
                return data
    raise FileNotFoundError(
        f"the sample data ({_SAMPLE_RECORDING}) is missing from the installed package "
        f"({bundled}); reinstall it (scripts/install-python.sh)")
