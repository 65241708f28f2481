# Shared settings for the build scripts (sourced, not run).
repo_root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
jobs=$(nproc)
# Debian's interpreter has SciPy and pybind11; a user's own python3 on PATH may not.
python_exe=/usr/bin/python3
export CCACHE_DIR="${CCACHE_DIR:-$HOME/.cache/mova-ccache}"
# Relative paths in the cache keys: a fresh clone elsewhere reuses the cached objects.
export CCACHE_BASEDIR="${CCACHE_BASEDIR:-$repo_root}"

# build/release, shared by scripts/demo.sh and scripts/test.sh in either order: both configure it
# with every option stated, the same ones (different flags would rebuild everything each time),
# whatever an earlier run left in its cache. demo.sh then builds only the targets it needs.
release_dir="$repo_root/build/release"
release_options=(-DCMAKE_BUILD_TYPE=Release -DMOVA_WERROR=ON -DMOVA_SANITIZE=OFF
  -DMOVA_BUILD_CLI=ON -DMOVA_BUILD_PYTHON=ON -DMOVA_BUILD_TESTS=ON -DMOVA_BUILD_BENCH=ON)

configure() {  # configure BUILD_DIR [cmake options...]
  local dir=$1; shift
  cmake -S "$repo_root" -B "$dir" -DPython3_EXECUTABLE="$python_exe" "$@" >/dev/null
}

configure_and_build() {  # configure_and_build BUILD_DIR [cmake options...]
  local dir=$1; shift
  configure "$dir" "$@"
  cmake --build "$dir" -j "$jobs"
}

# Fails unless CTest in BUILD_DIR has a test matching each REGEX: a stage whose tests were not
# configured (an option off, a dependency not found) must not pass by running nothing.
require_tests() {  # require_tests BUILD_DIR REGEX...
  local dir=$1; shift
  local regex count
  for regex in "$@"; do
    count=$(ctest --test-dir "$dir" -N -R "$regex" | sed -n 's/^Total Tests: //p')
    if [[ -z $count || $count -eq 0 ]]; then
      echo "error: no test matching '$regex' is registered in $dir" >&2
      return 1
    fi
  done
}
