#!/usr/bin/env bash
# Fails when a C++ line changed since BASE is not as clang-format (.clang-format) would write it.
# Only changed lines are checked: much of the older code predates .clang-format, and a change
# should not have to reformat the file it touches. Moves and renames are not changes (git -M).
# BASE: $SIGHTLINE_FORMAT_BASE, default HEAD~1 (the commit under test); the working tree's edits
# count as changed. Without git, or without BASE (a shallow clone), the check says so and passes.
# Fix a failure: apply the printed diff (clang-format-diff -p1 -i on the same git diff).
set -euo pipefail
cd "$(dirname "$0")/.."
base=${SIGHTLINE_FORMAT_BASE:-HEAD~1}
if ! git rev-parse --is-inside-work-tree >/dev/null 2>&1; then
  echo "check-format: not a git work tree, skipped" >&2
  exit 0
fi
if ! git rev-parse --verify --quiet "${base}^{commit}" >/dev/null; then
  echo "check-format: base '$base' not in this clone (shallow?), skipped" >&2
  exit 0
fi
formatter=$(command -v clang-format-diff || command -v clang-format-diff-14 || true)
if [[ -z "$formatter" ]]; then
  echo "check-format: clang-format-diff not found (Debian package clang-format)" >&2
  exit 1
fi
changes=$(git diff -U0 -M --no-color "$base" -- '*.cpp' '*.hpp' '*.h' '*.cc')
[[ -z "$changes" ]] && exit 0
fixes=$(printf '%s\n' "$changes" | "$formatter" -p1 -style=file)
if [[ -n "$fixes" ]]; then
  printf '%s\n' "$fixes"
  echo "check-format: lines changed since $base are not clang-formatted (diff above)" >&2
  exit 1
fi
