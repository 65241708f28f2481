# Shared settings for the build scripts (sourced, not run).
repo_root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
jobs=$(nproc)
# Debian's interpreter has SciPy and pybind11; a user's own python3 on PATH may not.
python_exe=/usr/bin/python3
export CCACHE_DIR="${CCACHE_DIR:-$HOME/.cache/mova-ccache}"
# Relative paths in the cache keys: a fresh clone elsewhere reuses the cached objects.
export CCACHE_BASEDIR="${CCACHE_BASEDIR:-$repo_root}"

configure_and_build() {  # configure_and_build BUILD_DIR [cmake options...]
  local dir=$1; shift
  cmake -S "$repo_root" -B "$dir" -DPython3_EXECUTABLE="$python_exe" "$@" >/dev/null
  cmake --build "$dir" -j "$jobs"
}
