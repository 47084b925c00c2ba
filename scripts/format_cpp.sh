#!/usr/bin/env bash
# The C++ sources in the repository's .clang-format style (clang-format 14, Debian's).
#   scripts/format_cpp.sh          reformat every file in place
#   scripts/format_cpp.sh --check  change nothing; name each file that differs from the style, fail if any does
set -euo pipefail
cd "$(dirname "$0")/.."
mapfile -t files < <(find src include test bench plugins -type f \( -name '*.cpp' -o -name '*.hpp' -o -name '*.h' \) | sort)
if [[ "${1:-}" != "--check" ]]; then
  clang-format -i --style=file "${files[@]}"
  exit 0
fi
drift=0
for f in "${files[@]}"; do
  n=$(clang-format --dry-run --style=file "$f" 2>&1 | grep -c ': warning:' || true)
  if [[ $n -gt 0 ]]; then
    echo "  $f ($n places)"
    drift=$((drift + 1))
  fi
done
if [[ $drift -gt 0 ]]; then
  echo "clang-format: $drift of ${#files[@]} files differ from .clang-format (clang-format --dry-run FILE shows where);"
  echo "  scripts/format_cpp.sh reformats them"
  exit 1
fi
echo "clang-format: ${#files[@]} files in style"
