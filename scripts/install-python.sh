#!/usr/bin/env bash
# Install the Python package mova (the module, its stubs and the `mova` command-line tool) into a
# virtual environment, offline: scripts/install-python.sh [VENV]   (default: .venv at the root).
# The venv is made from Debian's Python with --system-site-packages, so it sees Debian's NumPy,
# SciPy, setuptools and wheel, and pip needs no index. The package is built in build/release,
# configured exactly as scripts/demo.sh and scripts/test.sh configure it, so whichever ran
# before, what it compiled is reused.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
"$repo_root/scripts/install-deps.sh"

venv=${1:-$repo_root/.venv}
mkdir -p "$venv"
venv=$(cd "$venv" && pwd)

echo "== configuring $release_dir"
configure "$release_dir" "${release_options[@]}"
echo "== creating the virtual environment $venv (from $python_exe, with its system site-packages)"
"$python_exe" -m venv --system-site-packages "$venv"
echo "== building (CMake targets mova_python and mova_cli in $release_dir) and installing"
# --no-build-isolation: use the setuptools and wheel seen through the system site-packages (an
# isolated build would download them); --no-index: never contact a package index.
MOVA_BUILD_DIR="$release_dir" "$venv/bin/pip" install -v --no-build-isolation --no-index \
  "$repo_root"

echo "== checking the installation"
package=$("$venv/bin/python" -I -c "import mova, pathlib; print(pathlib.Path(mova.__file__).parent)")
version=$("$venv/bin/python" -I -c "import mova; print(mova.__version__)")
"$venv/bin/mova" --help >/dev/null
cat <<EOF

mova $version is installed in the virtual environment $venv:
  Python package  $package   (import mova)
  command line    $venv/bin/mova   (runs $package/bin/mova)
  sample data     $package/share/mova/data
Use it after 'source $venv/bin/activate' (then python, mova --help), or without activating:
  $venv/bin/python -c "import mova; print(mova.__version__)"
  $venv/bin/mova --help
EOF
