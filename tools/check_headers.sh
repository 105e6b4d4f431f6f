#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The embedder's view of the public headers: tools/header_check.cpp (terrawheel.hpp and its main calls) compiled
# with -Wall -Wextra -Wpedantic -Wshadow -Werror by g++ and by clang++-14 (where installed), with Eigen and
# SUNDIALS as system headers, as a consumer's build sees them.
#   tools/check_headers.sh            (from anywhere; CXXS="g++ clang++-14" by default)
# Every warning fails the check (-Werror).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
work="$(mktemp -d "${TMPDIR:-/tmp}/terrawheel-headers.XXXXXX")"
trap 'rm -rf "$work"' EXIT
mkdir -p "$work/terrawheel"
sed -e 's/@PROJECT_VERSION_MAJOR@/0/;s/@PROJECT_VERSION_MINOR@/0/;s/@PROJECT_VERSION_PATCH@/0/' \
    -e 's/@PROJECT_VERSION@/0.0.0/' "$root/cmake/version.hpp.in" > "$work/terrawheel/version.hpp"
flags=(-std=c++17 -fsyntax-only -I"$root/cpp/include" -I"$work" -isystem /usr/include/eigen3)
failed=0
for cxx in ${CXXS:-g++ clang++-14}; do
  if ! command -v "$cxx" >/dev/null 2>&1; then
    echo "check_headers: $cxx not installed" >&2
    failed=1
    continue
  fi
  echo "== $cxx: -Wall -Wextra -Wpedantic -Wshadow -Werror"
  if "$cxx" "${flags[@]}" -Wall -Wextra -Wpedantic -Wshadow -Werror "$root/tools/header_check.cpp"; then
    echo "clean"
  else
    failed=1
  fi
done
[[ $failed == 0 ]] && echo "header check passed"
exit $failed
