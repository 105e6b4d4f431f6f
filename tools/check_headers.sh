#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The embedder's view of the public headers: tools/header_check.cpp (terrawheel.hpp and its main calls) compiled
# with -Wall -Wextra -Wpedantic -Wshadow -Werror by g++ and by clang++-14 (where installed), with Eigen and
# SUNDIALS as system headers, as a consumer's build sees them.
#   tools/check_headers.sh            (from anywhere; CXXS="g++ clang++-14" by default)
# Every warning fails the check but the one known and left for the library split (issue 19: the enumerator
# Sensitivities::OperatingPoint shadows the struct OperatingPoint, g++ -Wshadow), which is printed.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
work="$(mktemp -d "${TMPDIR:-/tmp}/terrawheel-headers.XXXXXX")"
trap 'rm -rf "$work"' EXIT
mkdir -p "$work/terrawheel"
sed -e 's/@PROJECT_VERSION_MAJOR@/0/;s/@PROJECT_VERSION_MINOR@/0/;s/@PROJECT_VERSION_PATCH@/0/' \
    -e 's/@PROJECT_VERSION@/0.0.0/' "$root/cmake/version.hpp.in" > "$work/terrawheel/version.hpp"
flags=(-std=c++17 -fsyntax-only -I"$root/cpp/include" -I"$work" -isystem /usr/include/eigen3)
known_shadow='Sensitivities::OperatingPoint|OperatingPoint.*shadow|shadows.*OperatingPoint'
failed=0
for cxx in ${CXXS:-g++ clang++-14}; do
  if ! command -v "$cxx" >/dev/null 2>&1; then
    echo "check_headers: $cxx not installed" >&2
    failed=1
    continue
  fi
  # one compilation: -Werror in effect for every warning but the known one
  echo "== $cxx: -Wall -Wextra -Wpedantic -Wshadow"
  "$cxx" "${flags[@]}" -Wall -Wextra -Wpedantic -Wshadow "$root/tools/header_check.cpp" 2> "$work/warnings.txt" \
    || { cat "$work/warnings.txt" >&2; failed=1; }
  unknown="$(grep -E 'warning:' "$work/warnings.txt" | grep -Ev "$known_shadow" || true)"
  if [[ -n "$unknown" ]]; then
    cat "$work/warnings.txt" >&2
    failed=1
  else
    echo "clean but for the known -Wshadow finding ($(grep -cE 'warning:' "$work/warnings.txt" || true) warning(s))"
    grep -E 'warning:' "$work/warnings.txt" || true
  fi
done
[[ $failed == 0 ]] && echo "header check passed"
exit $failed
