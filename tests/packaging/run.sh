#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Packaging test: configure terrawheel into a temporary build directory, install it to a temporary prefix, build
# the consumer project next to this script against that prefix only, and run it. Exits non-zero on any failure.
#   tests/packaging/run.sh            (from anywhere; JOBS=2 by default, KEEP=1 keeps the temporary directory)
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
source_dir="$(cd "$here/../.." && pwd)"
jobs="${JOBS:-2}"
work="$(mktemp -d "${TMPDIR:-/tmp}/terrawheel-packaging.XXXXXX")"
cleanup() { if [[ "${KEEP:-0}" == 1 ]]; then echo "kept $work"; else rm -rf "$work"; fi; }
trap cleanup EXIT

generator=()
if command -v ninja >/dev/null 2>&1; then generator=(-G Ninja); fi
prefix="$work/prefix"

echo "== configure and install terrawheel to $prefix"
cmake -S "$source_dir" -B "$work/build" "${generator[@]}" -DCMAKE_BUILD_TYPE=Release \
  -DTERRAWHEEL_BUILD_TESTS=OFF -DTERRAWHEEL_BUILD_EXAMPLES=OFF -DTERRAWHEEL_BUILD_PYTHON=OFF \
  -DTERRAWHEEL_BUILD_BENCHMARKS=OFF -DTERRAWHEEL_BUILD_FUZZERS=OFF
cmake --build "$work/build" -j "$jobs"
cmake --install "$work/build" --prefix "$prefix"

for header in terrawheel.hpp solver.hpp wheel_slip.hpp version.hpp; do
  [[ -f "$prefix/include/terrawheel/$header" ]] || { echo "not installed: include/terrawheel/$header" >&2; exit 1; }
done

# the compiled library: SUNDIALS is linked by it, never included by an installed header
if grep -rlE '#include *[<"](sundials|kinsol|nvector|sunmatrix|sunlinsol)' "$prefix/include/terrawheel"; then
  echo "an installed header includes SUNDIALS (above)" >&2
  exit 1
fi
# the version of pyproject.toml, generated into the installed terrawheel/version.hpp
version="$(sed -n 's/^version = "\(.*\)"/\1/p' "$source_dir/pyproject.toml")"
grep -qx "#define TERRAWHEEL_VERSION \"$version\"" "$prefix/include/terrawheel/version.hpp" \
  || { echo "installed version.hpp is not version $version" >&2; exit 1; }
ls "$prefix"/lib*/libterrawheel.* >/dev/null || { echo "not installed: lib/libterrawheel" >&2; exit 1; }

echo "== build the consumer against $prefix"
# only the prefix: no package registry, so a terrawheel exported elsewhere cannot be picked up instead
cmake -S "$here" -B "$work/consumer" "${generator[@]}" -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$prefix" \
  -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF -DCMAKE_FIND_USE_SYSTEM_PACKAGE_REGISTRY=OFF
found="$(sed -n 's/^terrawheel_DIR:PATH=//p' "$work/consumer/CMakeCache.txt")"
case "$found" in
  "$prefix"/*) ;;
  *) echo "terrawheel was found at '$found', not in $prefix" >&2; exit 1 ;;
esac
cmake --build "$work/consumer" -j "$jobs"

echo "== run"
"$work/consumer/app" | tee "$work/app.out"
grep -q "^terrawheel $version: " "$work/app.out" || { echo "the consumer does not report version $version" >&2; exit 1; }
echo "packaging test passed"
