#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Builds and runs C++ tests against SUNDIALS 7 (cpp/src/kinsol.hpp's SUNDIALS_VERSION_MAJOR >= 7 path). Debian 12
# ships SUNDIALS 6.4.1 only; the sundials4py wheel on PyPI carries SUNDIALS 7's headers, static libraries and CMake
# package, so pip fetches it (an abi3 wheel for CPython >= 3.12: downloaded, not installed) and the tests link its
# libraries. Its core library calls four destructor hooks of its Python bindings (for tables of Python callbacks,
# which a C++ program never registers); no-op definitions stand in for them.
#   tools/check_sundials7.sh [TEST...]     (default: solver lifecycle adversarial; PIP=.venv/bin/pip, JOBS=2)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
pip="${PIP:-$root/.venv/bin/pip}"
work="${SUNDIALS7_WORK:-$root/build/sundials7}"
tests=("${@:-solver lifecycle adversarial}")
read -r -a tests <<< "${tests[*]}"
mkdir -p "$work"
if [[ ! -f "$work/wheel/include/sundials/sundials_config.h" ]]; then
  "$pip" download -q --no-deps --only-binary=:all: --python-version 3.12 --dest "$work" 'sundials4py>=7,<8'
  python3 -m zipfile -e "$work"/sundials4py-*.whl "$work/wheel"
fi
grep -m1 'define SUNDIALS_VERSION ' "$work/wheel/include/sundials/sundials_config.h"
cat > "$work/hooks.c" <<'C'
void SUNContextFunctionTable_Destroy(void* table) { (void)table; }
void SUNLinearSolverFunctionTable_Destroy(void* table) { (void)table; }
void SUNLoggerFunctionTable_Destroy(void* table) { (void)table; }
void kinsol_user_supplied_fn_table_destroy(void* table) { (void)table; }
C
cc -O2 -c "$work/hooks.c" -o "$work/hooks.o"
generator=()
if command -v ninja >/dev/null 2>&1; then generator=(-G Ninja); fi
cmake -S "$root" -B "$work/build" "${generator[@]}" -DCMAKE_BUILD_TYPE=Release -DTERRAWHEEL_BUILD_TESTS=ON \
  -DSUNDIALS_DIR="$work/wheel/lib64/cmake/sundials" -DCMAKE_EXE_LINKER_FLAGS="$work/hooks.o" \
  ${CMAKE_CXX_COMPILER_LAUNCHER:+-DCMAKE_CXX_COMPILER_LAUNCHER=$CMAKE_CXX_COMPILER_LAUNCHER} | grep SUNDIALS
for t in "${tests[@]}"; do
  cmake --build "$work/build" -j "${JOBS:-2}" --target "test_$t"
  "$work/build/tests/cpp/test_$t"
done
echo "SUNDIALS 7 check passed: ${tests[*]}"
