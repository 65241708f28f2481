#!/usr/bin/env bash
# Build everything and pass every test:
#   0. the include graph between the library's areas (scripts/check_includes.py) and the format of
#      every C++ file (scripts/check_format.sh --all: a fresh clone has no changed files to
#      check), before building;
#   1. Release build with warnings as errors: unit tests, benchmarks built (and smoke-run once),
#      the CLI; then the Python package: a wheel made from that build, installed into a fresh
#      venv (build/venv), and the Python tests (SciPy oracle tests, package, examples) run from
#      outside the source tree against that install, mypy over examples/python and stubtest;
#      then the BROAD orientation gate (bench/broad_eval.py --check), the calibration Monte
#      Carlo gate (mova_calibration_mc --check), the tremor gates, the Python streaming filter's
#      overhead gate (bench/python_ekf_overhead.py --check), the memory of the streaming
#      commands on 24 h (bench/long_memory.py), the reading speed and mova-batch's benchmark;
#   2. the unit tests again under AddressSanitizer + UndefinedBehaviorSanitizer;
#   3. the libFuzzer targets of fuzz/ (readers and loaders), 30 s each under ASan + UBSan;
#   4. install, then build and run examples/consumer against the installed package.
# Every option of each build is stated, whatever an earlier run (scripts/demo.sh) left in the
# CMake cache; a stage fails when it finds no test to run.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
"$repo_root/scripts/install-deps.sh"
cd "$repo_root"

echo "== Include graph: every area includes only lower layers, no cycle (docs/architecture.md)"
"$python_exe" scripts/check_includes.py
echo "== Format: every C++ file follows .clang-format"
scripts/check_format.sh --all

echo "== Release build: tests, Python module, benchmarks, CLI"
configure_and_build "$release_dir" "${release_options[@]}"
# The C++ tests here; the Python tests (CTest's python_oracle_tests, for developers) run once, in
# the next stage, against the installed package.
require_tests build/release '\.'
ctest --test-dir build/release --output-on-failure -j "$jobs" --no-tests=error \
  -E '^python_oracle_tests$'
# LAVA's benchmarks run 10^5 samples per iteration (about a minute together): not here.
build/release/bench/mova_bench --benchmark_min_time=0.01 --benchmark_filter=-Lava >/dev/null

echo "== Python package: wheel from build/release, fresh venv, tests from outside the source tree"
stage_start=$SECONDS
rm -rf build/dist build/venv
# MOVA_BUILD_DIR: the build just made, so nothing is compiled again. --no-deps: pip wheel would
# also want a wheel of NumPy, which offline it cannot get; --no-index: never the network.
MOVA_BUILD_DIR="$release_dir" "$python_exe" -m pip wheel --no-build-isolation --no-deps \
  --no-index -w build/dist "$repo_root" >/dev/null
echo "wheel $(cd build/dist && ls mova-*.whl) built in $((SECONDS - stage_start)) s"
"$python_exe" -m venv --system-site-packages build/venv
venv_python=$repo_root/build/venv/bin/python
build/venv/bin/pip install --no-index build/dist/mova-*.whl >/dev/null
# From an empty folder and without PYTHONPATH, `import mova` can only find the installed package
# (tests/python/test_package.py checks that, and that every file made it into the wheel).
outside=$(mktemp -d)
(cd "$outside" && MOVA_TEST_INSTALLED=1 "$venv_python" -m pytest -q -p no:cacheprovider \
  "$repo_root/tests/python")
rm -rf "$outside"
build/venv/bin/mova --help >/dev/null
if [[ -d examples/python ]]; then
  if ! "$venv_python" -c "import mypy" 2>/dev/null; then
    echo "error: mypy is needed to check examples/python (scripts/install-deps.sh installs" \
      "python3-mypy)" >&2
    exit 1
  fi
  "$venv_python" -m mypy --config-file pyproject.toml --cache-dir build/mypy-cache examples/python
fi
if [[ -f python/stubtest-allowlist.txt ]]; then
  "$venv_python" -m mypy.stubtest mova --mypy-config-file pyproject.toml \
    --allowlist python/stubtest-allowlist.txt
fi
echo "Python package stage: $((SECONDS - stage_start)) s"
echo "== Python: the README's line works with the installed package"
"$venv_python" -c "import mova; print(mova.simulate('rotations').keys())"
echo "== BROAD orientation benchmark: mova orient on its 11 trials against VQF's figures"
"$python_exe" bench/broad_eval.py --mova build/release/apps/mova/mova \
  --variants online,smoothed,6d --check | tail -6
echo "== Calibration: Paper I's Monte Carlo and Cramér-Rao study against the thesis' targets"
build/release/bench/mova_calibration_mc --runs 200 --crlb-runs 100 --check |
  grep -E "^(roll|pitch|Gauss|largest|all targets|TARGET)"
echo "== Joint centre: Paper II's Table 6.1 against the thesis"
build/release/bench/mova_joint_mc --runs 100 --sta-runs 4 --check | grep -E "^(ls|ss|sa|irls|all targets|TARGET)"
echo "== Tremor: severity recovered on the simulated task; CloudUPDRS spectra vs UPDRS scores"
"$venv_python" bench/tremor_sim_eval.py --seeds 5 --check | tail -2
"$venv_python" bench/cloudupdrs_eval.py | grep -E "^tremor items|within one task"
echo "== Python streaming filter: update_batch within 10 % of the C++ loop on a BROAD trial"
"$venv_python" bench/python_ekf_overhead.py --check | tail -5
echo "== Long recordings: peak memory of the streaming commands on 1 h and 24 h at 100 Hz"
# ~2.5 GB of disk in build/long while it runs (the 24 h CSV, the smoother's temporaries).
"$python_exe" bench/long_memory.py --mova build/release/apps/mova/mova --hours 1,24 \
  --dir build/long --check \
  --only "info,stats,orient,orient --smooth,resample,tremor --spectra-only,tremor" | tail -4
echo "== Reading speed: mova info on a BROAD .csv.gz against zcat, plain CSV in MB/s"
# The issue's 1.3 x zcat is not met yet on BROAD's 10 MB files (docs/long-recordings.md); the
# gates here are regression gates (3.0 x and 213-262 MB/s were measured when they landed).
"$python_exe" bench/read_speed.py --build "$release_dir" --rounds 5 --check --limit 4 --min-mb-s 150 |
  tail -2
echo "== mova-batch: 20 simulated recordings through tremor, directly, serially, 1 and 2 workers"
"$venv_python" bench/batch_bench.py --recordings 20 --check | tail -4

echo "== ASan + UBSan build: unit tests"
# -O1 -g1 (ASan's advice): the same checks, line numbers in reports, and templates that
# compile 2.7 times faster than at -O2 -g (src/calibration/likelihood.cpp: 93 s against 253 s).
configure_and_build build/sanitize -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" -DMOVA_WERROR=ON \
  -DMOVA_SANITIZE=ON -DMOVA_BUILD_TESTS=ON -DMOVA_BUILD_CLI=ON -DMOVA_BUILD_BENCH=OFF \
  -DMOVA_BUILD_PYTHON=OFF
require_tests build/sanitize '\.'
ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
  ctest --test-dir build/sanitize --output-on-failure -j "$jobs" --no-tests=error

echo "== Fuzzing: CSV/gzip and phone-export readers, model and calibration JSON, 30 s each"
scripts/fuzz.sh 30

echo "== Installed package: examples/consumer via find_package(mova)"
rm -rf build/install build/consumer
cmake --install build/release --prefix build/install >/dev/null
cmake -S examples/consumer -B build/consumer -DCMAKE_PREFIX_PATH="$repo_root/build/install" \
  >/dev/null
cmake --build build/consumer -j "$jobs"
build/consumer/mova_consumer
echo "All tests passed."
