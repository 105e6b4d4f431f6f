# SPDX-License-Identifier: MIT
# One-command entry points (README "Quickstart"). Debian/Ubuntu: installs the system packages with apt.
VENV ?= .venv
PY := $(VENV)/bin/python
BUILD ?= build/cpp
JOBS ?= 2
SUDO := $(shell [ "$$(id -u)" = 0 ] || echo sudo)
APT_PACKAGES := build-essential cmake ninja-build pkg-config python3-dev python3-venv \
	libeigen3-dev libsundials-dev doctest-dev libbenchmark-dev

.PHONY: deps venv install sweep validate examples test test-cpp test-python bench clean

deps:  ## system packages: compiler, CMake, Eigen, SUNDIALS, doctest, Google Benchmark
	@if ! dpkg -s $(APT_PACKAGES) >/dev/null 2>&1; then \
	  $(SUDO) apt-get update -qq && \
	  $(SUDO) env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends $(APT_PACKAGES); \
	fi

$(PY):
	python3 -m venv $(VENV)
	$(PY) -m pip install -q --upgrade pip

venv: $(PY)

install: deps venv  ## the Python package (builds the C++ extension) with its test extras
	$(PY) -m pip install -q ".[test,plot]"

sweep: install  ## the paper's case, 0-60 % slip
	$(VENV)/bin/terrawheel sweep

validate: install  ## the paper's figures and tables, into validation-output/
	$(VENV)/bin/terrawheel validate --output validation-output

$(BUILD)/build.ninja: deps
	cmake -S . -B $(BUILD) -G Ninja -DCMAKE_BUILD_TYPE=Release -DTERRAWHEEL_BUILD_TESTS=ON \
	  -DTERRAWHEEL_BUILD_EXAMPLES=ON

examples: $(BUILD)/build.ninja install  ## the rover simulation, C++ and Python
	cmake --build $(BUILD) -j $(JOBS) --target rover_on_sand
	$(BUILD)/examples/cpp/rover_on_sand rover_on_sand.csv
	$(PY) examples/python/rover_on_sand.py

test-cpp: $(BUILD)/build.ninja  ## C++ tests, example smoke runs, and a consumer of the installed package
	cmake --build $(BUILD) -j $(JOBS)
	ctest --test-dir $(BUILD) --output-on-failure -j $(JOBS)
	bash tests/packaging/run.sh

test-python: install
	$(PY) -m pytest -q tests

test: test-cpp test-python  ## all tests, C++ and Python

bench: install  ## the benchmark suite: C++ vs SciPy baseline, results in bench/results/
	$(PY) -m pip install -q scipy
	$(PY) bench/run.py

clean:
	rm -rf build $(VENV)
