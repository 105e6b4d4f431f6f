# SPDX-License-Identifier: MIT
"""The FMI 2.0 co-simulation FMU of one wheel (fmu/), driven by FMPy as a simulator would.

The FMU is the one `make fmu` packs into dist/ (TERRAWHEEL_FMU names another file); the Makefile builds it before
the Python tests.
"""

import math
import os

import fmpy
from fmpy.validation import validate_fmu
import numpy as np
import pytest
from fmpy import calloc, extract, free, read_model_description
from fmpy.fmi2 import (
    FMU2Slave,
    fmi2CallbackAllocateMemoryTYPE,
    fmi2CallbackFreeMemoryTYPE,
    fmi2CallbackFunctions,
    fmi2CallbackLoggerTYPE,
)

import terrawheel as tw

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
FMU = os.environ.get("TERRAWHEEL_FMU", os.path.join(ROOT, "dist", "terrawheel_wheel.fmu"))


@pytest.fixture(scope="module")
def fmu_path():
    assert os.path.exists(FMU), f"{FMU} is missing: build it with `make fmu`"
    return FMU


@pytest.fixture(scope="module")
def description(fmu_path):
    return read_model_description(fmu_path)


def variables(description):
    return {v.name: v for v in description.modelVariables}


def test_validate_reports_nothing(fmu_path):
    assert validate_fmu(fmu_path) == []


def test_variables_come_from_the_engine_tables(description):
    v = variables(description)
    assert [n for n, x in v.items() if x.causality == "input"] == ["travel_speed", "angular_velocity", "load"]
    assert {"fx", "torque", "wheel_sinkage", "status"} <= {n for n, x in v.items() if x.causality == "output"}
    # every terrain constant, at the paper's value, and every reading of the paper at its default
    _, terrain = tw.presets.muro1993()
    for name, value in terrain.to_dict().items():
        if name.startswith("rate_speed"):
            continue
        assert float(v[name].start) == value, name
    options = tw.ModelOptions()
    for name in ("switch_point", "velocity_effect", "slip_sinkage", "compaction_speed", "compaction_factor",
                 "rut_plate", "eccentricity_moment", "resultant_angle", "corrected_entry"):
        assert int(v[name].start) == getattr(options, name).value, name


def reference(wheel, terrain, travel_speed, angular_velocity, load):
    r = tw.Solver(wheel, terrain).try_solve_motion(travel_speed, angular_velocity, load)
    assert r.converged
    return {"fx": r.td, "torque": r.qd, "wheel_sinkage": r.s0 + r.ss, "rut_depth": r.s}


@pytest.mark.parametrize("travel_speed, angular_velocity", [
    (0.057, 0.375),  # driving, slip 0.05
    (0.042, 0.375),  # driving, slip 0.3
    (0.0, 0.0),  # at rest: the static state
])
def test_constant_inputs_give_the_python_solve(fmu_path, travel_speed, angular_velocity):
    wheel, terrain = tw.presets.muro1993()
    inputs = {"travel_speed": travel_speed, "angular_velocity": angular_velocity, "load": 1200.0}
    result = fmpy.simulate_fmu(fmu_path, stop_time=0.2, step_size=0.1, start_values=inputs,
                               output=["fx", "torque", "wheel_sinkage", "rut_depth", "status"])
    expected = reference(wheel, terrain, **inputs)
    assert np.all(result["status"] == 0)
    for name, value in expected.items():
        assert np.all(np.abs(result[name] - value) <= 1e-9 * abs(value) + 1e-300), (name, result[name], value)


def test_parameters_set_after_instantiate_are_used(fmu_path):
    wheel, terrain = tw.presets.muro1993()
    terrain.tan_phi = 0.5
    wheel.radius = 0.2
    inputs = {"travel_speed": 0.045, "angular_velocity": 0.25, "load": 1500.0}
    result = fmpy.simulate_fmu(fmu_path, stop_time=0.1, step_size=0.1,
                               start_values={**inputs, "tan_phi": 0.5, "radius": 0.2}, output=["fx", "torque"])
    expected = reference(wheel, terrain, **inputs)
    assert result["fx"][-1] == pytest.approx(expected["fx"], rel=1e-9)
    assert result["torque"][-1] == pytest.approx(expected["torque"], rel=1e-9)


class Instance:
    """An FMU2Slave whose log messages are kept: (status, category, message)."""

    def __init__(self, fmu_path, description):
        self.messages = []
        self.slave = FMU2Slave(guid=description.guid, unzipDirectory=extract(fmu_path),
                               modelIdentifier=description.coSimulation.modelIdentifier, instanceName="wheel")
        self.callbacks = fmi2CallbackFunctions()
        self.callbacks.logger = fmi2CallbackLoggerTYPE(self.log)
        self.callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
        self.callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
        self.slave.instantiate(callbacks=self.callbacks, loggingOn=True)
        self.refs = {v.name: v.valueReference for v in description.modelVariables}

    def log(self, env, name, status, category, message):
        self.messages.append((status, category.decode(), message.decode()))

    def text(self):
        return " | ".join(m for _, _, m in self.messages)


@pytest.mark.parametrize("name, value, words", [
    ("n1", -0.5, "terrain.n1"),
    ("radius", 0.0, "wheel.radius"),
    ("tan_phi", math.nan, "terrain.tan_phi"),
    ("switch_point", 7, "options.switch_point"),
    ("quadrature_nodes", 1, "numerics.quadrature_nodes"),
    ("low_speed", -1.0, "low_speed"),
])
def test_bad_parameters_fail_initialization_with_a_message(fmu_path, description, name, value, words):
    fmu = Instance(fmu_path, description)
    try:
        if isinstance(value, int):
            fmu.slave.setInteger([fmu.refs[name]], [value])
        else:
            fmu.slave.setReal([fmu.refs[name]], [value])
        fmu.slave.setupExperiment(startTime=0.0)
        with pytest.raises(Exception):
            fmu.slave.enterInitializationMode()
        assert any(status == 3 for status, _, _ in fmu.messages)  # fmi2Error, logged
        assert words in fmu.text()
        # the instance is still usable: it fails again, cleanly, and can be freed
        with pytest.raises(Exception):
            fmu.slave.exitInitializationMode()
    finally:
        fmu.slave.freeInstance()


def test_an_operating_point_without_equilibrium_is_a_warning_not_a_crash(fmu_path, description):
    fmu = Instance(fmu_path, description)
    try:
        fmu.slave.setupExperiment(startTime=0.0)
        fmu.slave.enterInitializationMode()
        fmu.slave.exitInitializationMode()
        refs = fmu.refs
        before = fmu.slave.getReal([refs["fx"]])[0]
        fmu.slave.setReal([refs["load"]], [-5.0])  # no load: invalid input at this step
        fmu.slave.doStep(0.0, 0.1)  # fmi2Warning is not raised by FMPy
        assert fmu.slave.getInteger([refs["status"]])[0] == int(tw.Status.INVALID_INPUT)
        assert fmu.slave.getReal([refs["fx"]])[0] == before  # the previous outputs are kept
        assert "load" in fmu.text()
        with pytest.raises(Exception):
            fmu.slave.setReal([refs["radius"]], [0.3])  # a fixed parameter after initialization
        fmu.slave.terminate()
    finally:
        fmu.slave.freeInstance()
