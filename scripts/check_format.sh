#!/usr/bin/env bash
# Checks that the C++ files changed against a base commit are formatted by .clang-format.
#
#   scripts/check_format.sh [--all] [--base COMMIT]
#
# Files: the *.cpp, *.hpp, *.h and *.cc files that differ between the base and the working tree
# (committed, staged or not) plus untracked ones, deleted files left out. Base: --base COMMIT,
# else the merge-base with origin/main when that branch exists, else HEAD~1; --all checks every
# tracked C++ file instead. Fails, exit 1, listing each file clang-format would change and the
# command that fixes it; prints the files it checked when they all pass.
# clang-format 14 (what scripts/install-deps.sh installs; other versions format a little
# differently), or the program in $MOVA_CLANG_FORMAT.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

all=0
base=""
while (($# > 0)); do
  case $1 in
    --all) all=1 ;;
    --base)
      [[ $# -ge 2 ]] || { echo "error: --base needs a commit" >&2; exit 2; }
      base=$2; shift ;;
    -h|--help) sed -n '2,12p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "error: unknown argument '$1'. Fix: use --all or --base COMMIT" >&2; exit 2 ;;
  esac
  shift
done

clang_format=${MOVA_CLANG_FORMAT:-}
if [[ -z $clang_format ]]; then
  if command -v clang-format-14 >/dev/null; then
    clang_format=clang-format-14
  elif command -v clang-format >/dev/null; then
    clang_format=clang-format
    echo "warning: clang-format-14 not found, using $($clang_format --version)" >&2
  else
    echo "error: clang-format not found. Fix: run scripts/install-deps.sh" \
      "(or set MOVA_CLANG_FORMAT)" >&2
    exit 2
  fi
fi

cxx=('*.cpp' '*.hpp' '*.h' '*.cc')
files=()
if ((all)); then
  mapfile -t files < <(git ls-files -- "${cxx[@]}")
  what="every tracked C++ file"
else
  if [[ -z $base ]]; then
    if git rev-parse --verify -q origin/main >/dev/null; then
      base=$(git merge-base HEAD origin/main)
    elif git rev-parse --verify -q HEAD~1 >/dev/null; then
      base=HEAD~1
    else
      echo "note: no origin/main and no parent commit; checking every C++ file" >&2
      exec "$0" --all
    fi
  fi
  git rev-parse --verify -q "$base^{commit}" >/dev/null ||
    { echo "error: base '$base' is not a commit. Fix: give --base an existing commit" >&2; exit 2; }
  mapfile -t files < <({ git diff --name-only --diff-filter=ACMR "$base" -- "${cxx[@]}"
                         git ls-files --others --exclude-standard -- "${cxx[@]}"; } | sort -u)
  what="the C++ files changed since $(git rev-parse --short "$base")"
fi

if ((${#files[@]} == 0)); then
  echo "format: no C++ file to check ($what)"
  exit 0
fi

unformatted=()
for f in "${files[@]}"; do
  if ! "$clang_format" --style=file --dry-run --Werror "$f" >/dev/null 2>&1; then
    unformatted+=("$f")
  fi
done

if ((${#unformatted[@]} > 0)); then
  echo "error: ${#unformatted[@]} of ${#files[@]} C++ files are not formatted by .clang-format:" >&2
  printf '  %s\n' "${unformatted[@]}" >&2
  echo "Fix: $clang_format -i FILE (or, for your changed lines only:" \
    "git clang-format --binary \$(command -v $clang_format) ${base:-HEAD})" >&2
  exit 1
fi
echo "format: ${#files[@]} C++ files formatted ($what)"
