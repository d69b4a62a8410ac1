#!/usr/bin/env bash
# Checks that every C++ file of the project is laid out as .clang-format
# says (the unit test project.format runs it):
#   tools/check_format.sh [--fix]
# Lists each file clang-format would change and exits 1; --fix rewrites
# them in place. Exit 77 (the test's "skipped") without clang-format 14:
# another version lays the same code out differently, so it is no judge.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"

fix=0
case "${1:-}" in
  "") ;;
  --fix) fix=1 ;;
  -h|--help) sed -n '2,7p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
  *) echo "check_format: unknown option '$1' (try --help)" >&2; exit 2 ;;
esac

formatter=$(command -v clang-format-14 || true)
if [ -z "$formatter" ]; then
  echo "check_format: clang-format-14 not found (tools/setup.sh installs it); not checked"
  exit 77
fi

mapfile -t files < <(find core planner tracker cosim vil_bridge tests tools \
  \( -name '*.cpp' -o -name '*.h' \) -not -path 'tests/fuzz/corpus/*' -not -path 'tests/fuzz/regressions/*' | sort)
if [ "$fix" = 1 ]; then
  "$formatter" -i --style=file "${files[@]}"
  echo "check_format: formatted ${#files[@]} files"
  exit 0
fi
# One run over all files; --dry-run names each change as file:line:col.
mapfile -t bad < <("$formatter" --style=file --dry-run "${files[@]}" 2>&1 |
  sed -nE 's/^([^:]+):[0-9]+:[0-9]+: (warning|error):.*/\1/p' | sort -u)
if [ ${#bad[@]} -gt 0 ]; then
  echo "check_format: ${#bad[@]} of ${#files[@]} files differ from .clang-format (tools/check_format.sh --fix rewrites them):"
  printf '  %s\n' "${bad[@]}"
  exit 1
fi
echo "check_format: ${#files[@]} files as .clang-format says"
