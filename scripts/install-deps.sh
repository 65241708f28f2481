#!/usr/bin/env bash
# Install mova's build and test dependencies from Debian's packages. Idempotent: installs only
# what is missing, so a second run costs a few seconds and needs no network.
set -euo pipefail

packages=(
  build-essential cmake ccache pkg-config
  libeigen3-dev nlohmann-json3-dev libcli11-dev zlib1g-dev libceres-dev
  googletest libgtest-dev libbenchmark-dev
  python3 python3-dev python3-numpy python3-scipy python3-pytest pybind11-dev python3-pybind11
  # the Python package (pyproject.toml, scripts/install-python.sh) and its checks in
  # scripts/test.sh: mypy over examples/python, pandas for to_pandas()
  python3-setuptools python3-wheel python3-pip python3-venv python3-mypy python3-pandas
  # mova-batch (python/mova/batch.py): Dask distributed for cohorts, tqdm for its progress bar
  python3-dask python3-distributed python3-tqdm
  # the CSV reader's number parser
  libfast-float-dev
  # scripts/fuzz.sh: clang 14 and its runtime libraries, which hold libFuzzer
  # (libclang_rt.fuzzer, the one -fsanitize=fuzzer links; libfuzzer-14-dev's libFuzzer.a is a
  # standalone copy that clang does not use) and ASan/UBSan; clang only recommends them.
  clang libclang-rt-14-dev
  # scripts/check_format.sh: clang-format at the version the tree is formatted with
  clang-format-14
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]} == 0)); then
  exit 0
fi
echo "installing: ${missing[*]}"
sudo_cmd=()
if [[ $(id -u) -ne 0 ]]; then sudo_cmd=(sudo); fi
"${sudo_cmd[@]}" apt-get update -qq
DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends \
  "${missing[@]}"
