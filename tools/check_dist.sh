#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The distributions: `python -m build` makes the sdist, then the wheel from the unpacked sdist (so the sdist is
# shown to hold everything a build needs), offline (no build isolation, no network when unshare can cut it off);
# `twine check` on both; CITATION.cff validated by cffconvert; the sdist's and the wheel's contents checked; the
# wheel installed into a fresh venv and tests/packaging/smoke_wheel.py run against it from outside the source tree.
#   bash tools/check_dist.sh    (PY: a Python with the dist extra, build, twine, scikit-build-core and pybind11,
#                                default .venv/bin/python; OUT: where the distributions go, default dist/)
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
PY=${PY:-.venv/bin/python}
OUT=${OUT:-dist}
JOBS=${JOBS:-2}
work=$(mktemp -d "${TMPDIR:-/tmp}/terrawheel-dist.XXXXXX")
trap 'rm -rf "$work"' EXIT
version=$(sed -n 's/^version = "\(.*\)"/\1/p' pyproject.toml)
mkdir -p "$OUT"
rm -f "$OUT/terrawheel-$version"*.tar.gz "$OUT/terrawheel-$version"-*.whl

# offline: a network namespace of its own when this user may make one (root in CI)
offline=()
if unshare --net true 2>/dev/null; then offline=(unshare --net); fi

start=$(date +%s)
echo "== python -m build (sdist, then the wheel from it; no build isolation${offline:+, no network})"
# build's own sdist-then-wheel, in one call; the wheel is compiled once, in the unpacked sdist
CMAKE_BUILD_PARALLEL_LEVEL=$JOBS "${offline[@]}" "$PY" -m build --no-isolation --outdir "$OUT" . >"$work/build.log" 2>&1 \
  || { tail -n 40 "$work/build.log"; exit 1; }
sdist="$OUT/terrawheel-$version.tar.gz"
wheel=$(ls "$OUT"/terrawheel-"$version"-*.whl)
echo "built $sdist ($(du -k "$sdist" | cut -f1) kB) and $wheel ($(du -k "$wheel" | cut -f1) kB) in $(( $(date +%s) - start )) s"

echo "== twine check"
"$PY" -m twine check --strict "$sdist" "$wheel"

echo "== cffconvert --validate (its own venv: it pins jsonschema < 4)"
python3 -m venv "$work/cff"
"$work/cff/bin/pip" install -q cffconvert
"$work/cff/bin/cffconvert" --validate -i CITATION.cff

echo "== contents"
tar -tzf "$sdist" | sed "s|^terrawheel-$version/||" >"$work/sdist.txt"
for needed in pyproject.toml CMakeLists.txt LICENSE CITATION.cff CHANGELOG.md README.md cmake/version.hpp.in \
  cmake/terrawheelConfig.cmake.in cpp/include/terrawheel/terrawheel.hpp cpp/include/terrawheel/solver.hpp \
  cpp/include/terrawheel/detail/dual.hpp cpp/src/solver.cpp cpp/src/kinsol.hpp python/CMakeLists.txt \
  python/src/module.cpp python/terrawheel/__init__.py python/terrawheel/_core.pyi \
  python/terrawheel/data/muro1993.toml python/terrawheel/data/soils.toml; do
  grep -qx "$needed" "$work/sdist.txt" || { echo "the sdist lacks $needed" >&2; exit 1; }
done
if grep -E '^(\.venv|build|dist|\.git)/' "$work/sdist.txt" | head -n 3 | grep .; then
  echo "the sdist holds files of a local build (above)" >&2
  exit 1
fi
"$PY" - "$wheel" <<'EOF'
import sys, zipfile
names = zipfile.ZipFile(sys.argv[1]).namelist()
needed = ["terrawheel/__init__.py", "terrawheel/_core.pyi", "terrawheel/py.typed", "terrawheel/data/muro1993.toml",
          "terrawheel/data/soils.toml"]
missing = [n for n in needed if n not in names]
missing += [] if any(n.startswith("terrawheel/_core.") and n.endswith(".so") for n in names) else ["_core*.so"]
missing += [] if any(n.endswith(".dist-info/licenses/LICENSE") or n.endswith(".dist-info/LICENSE")
                     for n in names) else ["LICENSE"]
foreign = [n for n in names if not n.startswith("terrawheel/") and ".dist-info/" not in n]
if missing or foreign:
    sys.exit(f"the wheel lacks {missing} or holds files outside the package: {foreign[:5]}")
top = sorted({n.split("/")[0] + ("/" + n.split("/")[1] if n.count("/") > 1 and n.startswith("terrawheel/") else "")
              for n in names})
print(f"{len(names)} files:", " ".join(top))
EOF

echo "== the wheel in a fresh venv, outside the source tree"
python3 -m venv "$work/venv"
"$work/venv/bin/pip" install -q "$wheel[identify]"
(cd "$work" && "$work/venv/bin/python" "$root/tests/packaging/smoke_wheel.py" "$root")
"$work/venv/bin/terrawheel" --version | grep -qx "terrawheel $version"
echo "check_dist passed in $(( $(date +%s) - start )) s"
