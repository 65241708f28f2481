#!/usr/bin/env bash
# Build mova's libFuzzer targets (fuzz/) with clang under ASan + UBSan and run each for SECONDS
# (default 60):  scripts/fuzz.sh [SECONDS] [TARGET...]
# Targets: csv_reader phone_export model_json calibration_json (default: all). Each starts from
# its seeds in fuzz/corpus/<target>/; the inputs it finds are kept in build/fuzz/corpus/<target>/
# (the next run starts from them too). An input that crashes a target, trips a sanitizer or throws
# anything but mova::Error is written to build/fuzz/findings/<target>/ and the script fails.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
seconds=${1:-60}
shift || true
targets=("$@")
if ((${#targets[@]} == 0)); then targets=(csv_reader phone_export model_json calibration_json); fi
if ! [[ $seconds =~ ^[0-9]+$ ]] || ((seconds == 0)); then
  echo "usage: scripts/fuzz.sh [SECONDS] [TARGET...]  (SECONDS: a whole number > 0)" >&2
  exit 2
fi

build="$repo_root/build/fuzz"
# The targets are built with -g1, and ccache puts the build folder into the key of objects with
# debug information unless told not to: a clone in another folder would miss every cached object.
# (Their debug information may then name the folder of the clone that compiled them first.)
export CCACHE_NOHASHDIR="${CCACHE_NOHASHDIR:-true}"
cmake -S "$repo_root/fuzz" -B "$build" -DCMAKE_CXX_COMPILER=clang++ >/dev/null
cmake --build "$build" -j "$jobs" --target "${targets[@]/#/fuzz_}"

# The targets write their input to files in $TMPDIR; on a RAM disk the writer's fsync costs
# nothing (twice the inputs per second for csv_reader).
if [[ -z ${TMPDIR:-} && -d /dev/shm && -w /dev/shm ]]; then export TMPDIR=/dev/shm; fi
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
failed=()
for t in "${targets[@]}"; do
  mkdir -p "$build/corpus/$t" "$build/findings/$t"
  echo "== fuzz_$t for ${seconds} s"
  # -timeout: an input taking 10 s is a finding (a hang); -rss_limit_mb: so is 2 GB of memory.
  if ! "$build/fuzz_$t" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=8192 \
      -print_final_stats=1 -artifact_prefix="$build/findings/$t/" \
      "$build/corpus/$t" "$repo_root/fuzz/corpus/$t" >"$build/$t.log" 2>&1; then
    failed+=("$t")
    tail -40 "$build/$t.log"
  fi
  grep -E "^stat::number_of_executed_units|^stat::new_units_added" "$build/$t.log" | tr '\n' ' '
  echo
done
if ((${#failed[@]} > 0)); then
  echo "fuzzing found inputs that break: ${failed[*]} (see build/fuzz/findings/)" >&2
  exit 1
fi
