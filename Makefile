# SPDX-License-Identifier: MIT
# Entry points (README "Quickstart"; on a machine without make, ./make.sh installs it first). Debian/Ubuntu: the
# system packages come from apt. File targets are stamps, so a second `make test` neither reconfigures CMake nor
# reinstalls the Python package unless a source changed; no file target depends on a phony one.
VENV ?= .venv
PY := $(VENV)/bin/python
BUILD ?= build/cpp
JOBS ?= 2
SUDO := $(shell [ "$$(id -u)" = 0 ] || echo sudo)
APT_PACKAGES := build-essential cmake ninja-build pkg-config python3-dev python3-venv \
	libeigen3-dev libsundials-dev doctest-dev libbenchmark-dev
DEPS_STAMP := build/apt-packages.stamp
INSTALL_STAMP := $(VENV)/terrawheel-installed.stamp
# everything the installed package is built from
PACKAGE_SOURCES := pyproject.toml CMakeLists.txt $(shell find cmake cpp/include python -type f \
	-not -name '*.pyc' 2>/dev/null)

FMU_BUILD ?= build/fmu
# the documentation site: its Python packages (the docs extra) beside the installed package; Chromium for its check
DOCS_STAMP := $(VENV)/terrawheel-docs.stamp
DOCS_APT_PACKAGES := chromium

.PHONY: deps venv install sweep validate examples test test-cpp test-python bench fmu check-headers docs dist clean

$(DEPS_STAMP): Makefile  ## system packages: compiler, CMake, Eigen, SUNDIALS, doctest, Google Benchmark
	@if ! dpkg -s $(APT_PACKAGES) >/dev/null 2>&1; then \
	  $(SUDO) apt-get update -qq && \
	  $(SUDO) env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends $(APT_PACKAGES); \
	fi
	@mkdir -p $(@D) && touch $@

$(PY): | $(DEPS_STAMP)
	python3 -m venv $(VENV)
	$(PY) -m pip install -q --upgrade pip

# the package (builds the C++ extension) with its test and plot extras; again only when a source changed
$(INSTALL_STAMP): $(PACKAGE_SOURCES) | $(PY)
	$(PY) -m pip install -q ".[test,plot]"
	@touch $@

$(BUILD)/build.ninja: | $(DEPS_STAMP)
	cmake -S . -B $(BUILD) -G Ninja -DCMAKE_BUILD_TYPE=Release -DTERRAWHEEL_BUILD_TESTS=ON \
	  -DTERRAWHEEL_BUILD_EXAMPLES=ON

# the FMU of one wheel (fmu/), its FMI headers from the FMPy wheel of the test extra
$(FMU_BUILD)/build.ninja: | $(INSTALL_STAMP)
	cmake -S . -B $(FMU_BUILD) -G Ninja -DCMAKE_BUILD_TYPE=Release -DTERRAWHEEL_BUILD_TESTS=OFF \
	  -DTERRAWHEEL_BUILD_FMU=ON -DPython3_EXECUTABLE=$(abspath $(PY))

deps: $(DEPS_STAMP)
venv: $(PY)
install: $(INSTALL_STAMP)

sweep: $(INSTALL_STAMP)  ## the paper's case, 0-60 % slip
	$(VENV)/bin/terrawheel sweep

validate: $(INSTALL_STAMP)  ## the paper's figures and tables, into validation-output/
	$(VENV)/bin/terrawheel validate --output validation-output

examples: $(BUILD)/build.ninja $(INSTALL_STAMP)  ## the rover simulation, C++ and Python, solved and tabulated
	cmake --build $(BUILD) -j $(JOBS) --target rover_on_sand
	$(BUILD)/examples/cpp/rover_on_sand rover_on_sand.csv
	$(BUILD)/examples/cpp/rover_on_sand --tabulated rover_on_sand_tabulated.csv
	$(PY) examples/python/rover_on_sand.py
	$(PY) examples/python/rover_on_sand.py --tabulated --csv rover_on_sand_py_tabulated.csv

test-cpp: $(BUILD)/build.ninja  ## C++ tests, example smoke runs, and a consumer of the installed package
	cmake --build $(BUILD) -j $(JOBS)
	ctest --test-dir $(BUILD) --output-on-failure -j $(JOBS)
	bash tests/packaging/run.sh

fmu: $(FMU_BUILD)/build.ninja  ## the FMI 2.0 co-simulation FMU of one wheel, into dist/
	cmake --build $(FMU_BUILD) -j $(JOBS) --target fmu
	@mkdir -p dist && cp $(FMU_BUILD)/terrawheel_wheel.fmu dist/ && echo "dist/terrawheel_wheel.fmu"

check-headers: | $(DEPS_STAMP)  ## the public headers under -Wall -Wextra -Wpedantic -Wshadow, g++ and clang++-14
	bash tools/check_headers.sh

test-python: $(INSTALL_STAMP) fmu  ## pytest; the FMU and MuJoCo tests included (headless)
	$(PY) -m pytest -q tests/python

test: test-cpp test-python  ## all tests, C++ and Python

# the docs extra's packages, beside the installed package (its own metadata names them: no rebuild)
$(DOCS_STAMP): $(INSTALL_STAMP)
	$(PY) -m pip install -q "terrawheel[docs]"
	@touch $@

docs: $(DOCS_STAMP)  ## the documentation site into build/docs/html: warnings as errors, links checked, pages rendered
	@if ! dpkg -s $(DOCS_APT_PACKAGES) >/dev/null 2>&1; then \
	  $(SUDO) apt-get update -qq && \
	  $(SUDO) env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends $(DOCS_APT_PACKAGES); \
	fi
	$(PY) -m sphinx -W --keep-going -q -b html -d build/docs/doctrees docs build/docs/html
	$(PY) -m pytest -q tests/docs

dist: $(INSTALL_STAMP)  ## the sdist and the wheel into dist/: twine check, contents, a smoke test of the installed wheel
	$(PY) -m pip install -q "terrawheel[dist]"
	PY=$(PY) JOBS=$(JOBS) bash tools/check_dist.sh

bench: $(INSTALL_STAMP)  ## the benchmark suite against bench/targets.toml, results in bench/results/
	$(PY) -m pip install -q scipy
	$(PY) bench/run.py

clean:
	rm -rf build $(VENV)
