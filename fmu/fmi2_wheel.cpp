// SPDX-License-Identifier: MIT
/// \file fmi2_wheel.cpp
/// The FMI 2.0 co-simulation interface of one wheel (wheel_model.hpp): parameters are set after fmi2Instantiate
/// and checked by fmi2EnterInitializationMode, the solver is built by fmi2ExitInitializationMode, and each
/// fmi2DoStep (and each output read after an input changed) solves the wheel at the current inputs. The wheel has
/// no state of its own, so a step's outputs are those at its inputs. No exception leaves this file.

#include "fmi2Functions.h"

#include <cstdarg>
#include <cstring>
#include <memory>
#include <new>
#include <string>

#include "wheel_model.hpp"

namespace {

using terrawheel::fmu::Causality;
using terrawheel::fmu::integer_reference_offset;
using terrawheel::fmu::integer_variables;
using terrawheel::fmu::real_variables;

enum class Phase { Instantiated, Initialization, Stepping, Terminated, Failed };

struct Instance {
  std::string name;
  fmi2CallbackFunctions callbacks;
  bool logging = true;
  Phase phase = Phase::Instantiated;
  terrawheel::fmu::WheelModel model;
  std::unique_ptr<terrawheel::Solver> solver;
  bool inputs_changed = true;
  double time = 0.0;
};

/// Logs `message` (a plain text, '%' escaped for the logger's format) under the status's category.
void log(const Instance& c, fmi2Status status, const std::string& message) {
  if (!c.callbacks.logger || (status == fmi2OK && !c.logging)) return;
  std::string text;
  for (const char ch : message) text += ch == '%' ? std::string("%%") : std::string(1, ch);
  const char* category = status == fmi2OK ? "logAll" : status == fmi2Warning ? "logStatusWarning" : "logStatusError";
  c.callbacks.logger(c.callbacks.componentEnvironment, c.name.c_str(), status, category, text.c_str());
}

fmi2Status fail(Instance& c, const std::string& message, bool fatal = false) {
  log(c, fmi2Error, message);
  if (fatal) c.phase = Phase::Failed;
  return fmi2Error;
}

/// The outputs at the current inputs, solved when an input changed since the last solve.
fmi2Status update(Instance& c) {
  if (!c.solver || !c.inputs_changed) return c.model.status == 0 ? fmi2OK : fmi2Warning;
  c.inputs_changed = false;
  const char* reason = terrawheel::fmu::evaluate(*c.solver, c.model);
  if (c.model.status == 0) return fmi2OK;
  log(c, fmi2Warning,
      std::string("no equilibrium at travel_speed = ") + std::to_string(c.model.travel_speed) +
          " m/s, angular_velocity = " + std::to_string(c.model.angular_velocity) +
          " rad/s, load = " + std::to_string(c.model.load) + " N (status " + std::to_string(c.model.status) +
          "): " + reason + "; the outputs keep their previous values");
  return fmi2Warning;
}

bool parameters_settable(const Instance& c) {
  return c.phase == Phase::Instantiated || c.phase == Phase::Initialization;
}

Instance* cast(fmi2Component c) { return static_cast<Instance*>(c); }

}  // namespace

extern "C" {

const char* fmi2GetTypesPlatform(void) { return fmi2TypesPlatform; }
const char* fmi2GetVersion(void) { return fmi2Version; }

fmi2Component fmi2Instantiate(fmi2String instanceName, fmi2Type fmuType, fmi2String fmuGUID, fmi2String,
                              const fmi2CallbackFunctions* functions, fmi2Boolean, fmi2Boolean loggingOn) {
  if (!functions || !instanceName || !*instanceName) return nullptr;
  Instance probe;  // for the messages before an instance exists
  probe.name = instanceName;
  probe.callbacks = *functions;
  if (fmuType != fmi2CoSimulation) {
    log(probe, fmi2Error, "this FMU supports co-simulation only");
    return nullptr;
  }
  if (!fmuGUID || terrawheel::fmu::guid() != fmuGUID) {
    log(probe, fmi2Error, std::string("GUID ") + (fmuGUID ? fmuGUID : "(null)") + " does not match this binary's " +
                              terrawheel::fmu::guid());
    return nullptr;
  }
  Instance* c = new (std::nothrow) Instance(std::move(probe));
  if (c) c->logging = loggingOn != fmi2False;
  return c;
}

void fmi2FreeInstance(fmi2Component c) { delete cast(c); }

fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean loggingOn, size_t, const fmi2String[]) {
  if (!c) return fmi2Error;
  cast(c)->logging = loggingOn != fmi2False;
  return fmi2OK;
}

fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean, fmi2Real, fmi2Real startTime, fmi2Boolean, fmi2Real) {
  if (!c) return fmi2Error;
  cast(c)->time = startTime;
  return fmi2OK;
}

fmi2Status fmi2EnterInitializationMode(fmi2Component component) {
  if (!component) return fmi2Error;
  Instance& c = *cast(component);
  if (c.phase != Phase::Instantiated) return fail(c, "fmi2EnterInitializationMode: not after fmi2Instantiate");
  try {
    terrawheel::validate(c.model.problem);
    terrawheel::detail::require_positive("low_speed", c.model.low_speed);
  } catch (const std::exception& e) {
    return fail(c, std::string("invalid parameter: ") + e.what(), true);
  }
  c.phase = Phase::Initialization;
  return fmi2OK;
}

fmi2Status fmi2ExitInitializationMode(fmi2Component component) {
  if (!component) return fmi2Error;
  Instance& c = *cast(component);
  if (c.phase != Phase::Initialization) return fail(c, "fmi2ExitInitializationMode: not in initialization mode");
  try {
    terrawheel::Problem problem = c.model.problem;
    problem.wheel.load = c.model.load > 0.0 ? c.model.load : problem.wheel.load;
    c.solver = std::make_unique<terrawheel::Solver>(problem);
  } catch (const std::bad_alloc&) {
    return fail(c, "out of memory building the solver", true);
  } catch (const std::exception& e) {
    return fail(c, std::string("cannot build the solver: ") + e.what(), true);
  }
  c.phase = Phase::Stepping;
  c.inputs_changed = true;
  return update(c);
}

fmi2Status fmi2Terminate(fmi2Component c) {
  if (!c) return fmi2Error;
  cast(c)->phase = Phase::Terminated;
  return fmi2OK;
}

fmi2Status fmi2Reset(fmi2Component component) {
  if (!component) return fmi2Error;
  Instance& c = *cast(component);
  c.solver.reset();
  c.model = terrawheel::fmu::WheelModel{};
  c.phase = Phase::Instantiated;
  c.inputs_changed = true;
  return fmi2OK;
}

fmi2Status fmi2GetReal(fmi2Component component, const fmi2ValueReference vr[], size_t nvr, fmi2Real value[]) {
  if (!component) return fmi2Error;
  Instance& c = *cast(component);
  if (nvr && (!vr || !value)) return fail(c, "fmi2GetReal: null array");
  fmi2Status status = fmi2OK;
  for (size_t k = 0; k < nvr; ++k) {
    if (vr[k] >= real_variables.size()) return fail(c, "fmi2GetReal: unknown value reference " + std::to_string(vr[k]));
    const auto& v = real_variables[vr[k]];
    if (v.causality == Causality::Output && c.phase == Phase::Stepping) status = update(c);
    value[k] = v.field(c.model);
  }
  return status;
}

fmi2Status fmi2SetReal(fmi2Component component, const fmi2ValueReference vr[], size_t nvr, const fmi2Real value[]) {
  if (!component) return fmi2Error;
  Instance& c = *cast(component);
  if (nvr && (!vr || !value)) return fail(c, "fmi2SetReal: null array");
  for (size_t k = 0; k < nvr; ++k) {
    if (vr[k] >= real_variables.size()) return fail(c, "fmi2SetReal: unknown value reference " + std::to_string(vr[k]));
    const auto& v = real_variables[vr[k]];
    if (v.causality == Causality::Output) return fail(c, std::string("fmi2SetReal: ") + v.name + " is an output");
    if (v.causality == Causality::Parameter && !parameters_settable(c))
      return fail(c, std::string("fmi2SetReal: the parameter ") + v.name + " is fixed after initialization");
    v.field(c.model) = value[k];
    if (v.causality == Causality::Input) c.inputs_changed = true;
  }
  return fmi2OK;
}

fmi2Status fmi2GetInteger(fmi2Component component, const fmi2ValueReference vr[], size_t nvr, fmi2Integer value[]) {
  if (!component) return fmi2Error;
  Instance& c = *cast(component);
  if (nvr && (!vr || !value)) return fail(c, "fmi2GetInteger: null array");
  fmi2Status status = fmi2OK;
  for (size_t k = 0; k < nvr; ++k) {
    const size_t i = vr[k] - integer_reference_offset;
    if (vr[k] < integer_reference_offset || i >= integer_variables.size())
      return fail(c, "fmi2GetInteger: unknown value reference " + std::to_string(vr[k]));
    const auto& v = integer_variables[i];
    if (v.causality == Causality::Output && c.phase == Phase::Stepping) status = update(c);
    value[k] = v.get(c.model);
  }
  return status;
}

fmi2Status fmi2SetInteger(fmi2Component component, const fmi2ValueReference vr[], size_t nvr,
                          const fmi2Integer value[]) {
  if (!component) return fmi2Error;
  Instance& c = *cast(component);
  if (nvr && (!vr || !value)) return fail(c, "fmi2SetInteger: null array");
  for (size_t k = 0; k < nvr; ++k) {
    const size_t i = vr[k] - integer_reference_offset;
    if (vr[k] < integer_reference_offset || i >= integer_variables.size())
      return fail(c, "fmi2SetInteger: unknown value reference " + std::to_string(vr[k]));
    const auto& v = integer_variables[i];
    if (v.causality != Causality::Parameter) return fail(c, std::string("fmi2SetInteger: ") + v.name + " is an output");
    if (!parameters_settable(c))
      return fail(c, std::string("fmi2SetInteger: the parameter ") + v.name + " is fixed after initialization");
    v.set(c.model, value[k]);
  }
  return fmi2OK;
}

fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference[], size_t nvr, fmi2Boolean[]) {
  return !c ? fmi2Error : nvr == 0 ? fmi2OK : fail(*cast(c), "fmi2GetBoolean: the FMU has no Boolean variable");
}
fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference[], size_t nvr, const fmi2Boolean[]) {
  return !c ? fmi2Error : nvr == 0 ? fmi2OK : fail(*cast(c), "fmi2SetBoolean: the FMU has no Boolean variable");
}
fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference[], size_t nvr, fmi2String[]) {
  return !c ? fmi2Error : nvr == 0 ? fmi2OK : fail(*cast(c), "fmi2GetString: the FMU has no String variable");
}
fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference[], size_t nvr, const fmi2String[]) {
  return !c ? fmi2Error : nvr == 0 ? fmi2OK : fail(*cast(c), "fmi2SetString: the FMU has no String variable");
}

fmi2Status fmi2DoStep(fmi2Component component, fmi2Real currentCommunicationPoint, fmi2Real communicationStepSize,
                      fmi2Boolean) {
  if (!component) return fmi2Error;
  Instance& c = *cast(component);
  if (c.phase != Phase::Stepping) return fail(c, "fmi2DoStep: not after fmi2ExitInitializationMode");
  c.time = currentCommunicationPoint + communicationStepSize;
  return update(c);
}

fmi2Status fmi2CancelStep(fmi2Component c) {
  return c ? fail(*cast(c), "fmi2CancelStep: steps are never asynchronous") : fmi2Error;
}

// Capabilities the FMU does not declare (modelDescription.xml): each call fails with a message.
fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate*) {
  return c ? fail(*cast(c), "fmi2GetFMUstate: not supported") : fmi2Error;
}
fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate) {
  return c ? fail(*cast(c), "fmi2SetFMUstate: not supported") : fmi2Error;
}
fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate*) {
  return c ? fail(*cast(c), "fmi2FreeFMUstate: not supported") : fmi2Error;
}
fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate, size_t*) {
  return c ? fail(*cast(c), "fmi2SerializedFMUstateSize: not supported") : fmi2Error;
}
fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate, fmi2Byte[], size_t) {
  return c ? fail(*cast(c), "fmi2SerializeFMUstate: not supported") : fmi2Error;
}
fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte[], size_t, fmi2FMUstate*) {
  return c ? fail(*cast(c), "fmi2DeSerializeFMUstate: not supported") : fmi2Error;
}
fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference[], size_t,
                                        const fmi2ValueReference[], size_t, const fmi2Real[], fmi2Real[]) {
  return c ? fail(*cast(c), "fmi2GetDirectionalDerivative: not supported") : fmi2Error;
}
fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference[], size_t, const fmi2Integer[],
                                       const fmi2Real[]) {
  return c ? fail(*cast(c), "fmi2SetRealInputDerivatives: not supported") : fmi2Error;
}
fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference[], size_t, const fmi2Integer[],
                                        fmi2Real[]) {
  return c ? fail(*cast(c), "fmi2GetRealOutputDerivatives: not supported") : fmi2Error;
}

fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind, fmi2Status*) {
  return c ? fail(*cast(c), "fmi2GetStatus: steps are never asynchronous") : fmi2Error;
}
fmi2Status fmi2GetRealStatus(fmi2Component component, const fmi2StatusKind s, fmi2Real* value) {
  if (!component || !value) return fmi2Error;
  if (s != fmi2LastSuccessfulTime) return fail(*cast(component), "fmi2GetRealStatus: only fmi2LastSuccessfulTime");
  *value = cast(component)->time;
  return fmi2OK;
}
fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind, fmi2Integer*) {
  return c ? fail(*cast(c), "fmi2GetIntegerStatus: not supported") : fmi2Error;
}
fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind, fmi2Boolean*) {
  return c ? fail(*cast(c), "fmi2GetBooleanStatus: not supported") : fmi2Error;
}
fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind, fmi2String*) {
  return c ? fail(*cast(c), "fmi2GetStringStatus: not supported") : fmi2Error;
}

}  // extern "C"
