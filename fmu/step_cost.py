# SPDX-License-Identifier: MIT
"""CPU time of one step of the wheel FMU driven by FMPy: fmi2SetReal of the three inputs, fmi2DoStep and
fmi2GetReal of three outputs (ctypes included), the inputs changing every step as a simulator's do.

    python fmu/step_cost.py [dist/terrawheel_wheel.fmu] [--steps 2000]
"""

import argparse
import time

from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("fmu", nargs="?", default="dist/terrawheel_wheel.fmu")
    parser.add_argument("--steps", type=int, default=2000)
    args = parser.parse_args(argv)
    md = read_model_description(args.fmu)
    refs = {v.name: v.valueReference for v in md.modelVariables}
    fmu = FMU2Slave(guid=md.guid, unzipDirectory=extract(args.fmu),
                    modelIdentifier=md.coSimulation.modelIdentifier, instanceName="wheel")
    fmu.instantiate()
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()
    inputs = [refs["travel_speed"], refs["angular_velocity"], refs["load"]]
    outputs = [refs["fx"], refs["torque"], refs["wheel_sinkage"]]
    omega = 0.0707 / 0.16  # the paper's wheel at 10 % slip, the travel speed varied by up to 1 %
    start = time.process_time()
    for k in range(args.steps):
        fmu.setReal(inputs, [0.9 * 0.0707 * (1.0 + 1e-3 * (k % 10)), omega, 1520.0])
        fmu.doStep(k * 1e-3, 1e-3)
        fmu.getReal(outputs)
    cost = (time.process_time() - start) / args.steps
    fmu.terminate()
    fmu.freeInstance()
    print(f"FMU step: {1e6 * cost:.1f} us CPU (set 3 inputs, do step, get 3 outputs; {args.steps} steps)")


if __name__ == "__main__":
    main()
