#!/usr/bin/env bash
# Build mova (Release) and run the demo on simulated and bundled data.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
"$repo_root/scripts/install-deps.sh"
configure_and_build "$repo_root/build/release" -DCMAKE_BUILD_TYPE=Release \
  -DMOVA_BUILD_TESTS=OFF -DMOVA_BUILD_BENCH=OFF -DMOVA_BUILD_PYTHON=OFF
"$repo_root/build/release/apps/mova/mova" demo "$@"
