#!/usr/bin/env bash
# Build the mova CLI and the Python module (Release, in build/release) and run the demo on
# simulated and bundled data. build/release is configured exactly as scripts/test.sh configures
# it (common.sh), so the two commands run in either order and share what they built.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
"$repo_root/scripts/install-deps.sh"
configure "$release_dir" "${release_options[@]}"
cmake --build "$release_dir" -j "$jobs" --target mova_cli mova_python
"$release_dir/apps/mova/mova" demo "$@"
