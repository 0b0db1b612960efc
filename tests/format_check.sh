#!/usr/bin/env bash
# The tree is formatted: every C++ file as .clang-format says (Debian's clang-format, which
# ./folio installs). Fails naming the files that are not; `clang-format -i FILE` mends one.
set -u
root=$1
command -v clang-format >/dev/null || { echo "FAIL: clang-format is not installed (./folio installs it)"; exit 1; }
cd "$root" || exit 1
bad=()
while IFS= read -r -d '' f; do
  clang-format --dry-run --Werror "$f" >/dev/null 2>&1 || bad+=("$f")
done < <(find core brdf_table sim renderer viewer tests -path tests/data -prune -o \( -name '*.h' -o -name '*.cpp' \) -print0)
if [[ ${#bad[@]} -gt 0 ]]; then
  echo "FAIL: ${#bad[@]} files are not clang-formatted (clang-format -i FILE):"
  printf '  %s\n' "${bad[@]}"
  exit 1
fi
echo "format: every C++ file is clang-formatted"
