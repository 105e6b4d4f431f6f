// SPDX-License-Identifier: MIT
/// \file model_description.cpp
/// Writes the FMU's modelDescription.xml from the variable tables of wheel_model.hpp (the tables the FMU's getters
/// and setters use), with start values from a default WheelModel: model_description OUTPUT MODEL_IDENTIFIER

#include <cmath>
#include <cstdio>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include "wheel_model.hpp"

namespace {

using namespace terrawheel::fmu;

std::string escaped(const std::string& text) {
  std::string out;
  for (const char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string number(double x) {
  char text[32];
  std::snprintf(text, sizeof text, "%.17g", x);
  return text;
}

/// causality, variability and initial of a variable (FMI 2.0, table of section 2.2.7)
std::string attributes(Causality c, bool real) {
  switch (c) {
    case Causality::Parameter: return R"(causality="parameter" variability="fixed" initial="exact")";
    case Causality::Input: return R"(causality="input" variability="continuous")";
    case Causality::Output:
      return std::string(R"(causality="output" variability=")") + (real ? "continuous" : "discrete") +
             R"(" initial="calculated")";
  }
  return "";
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: model_description OUTPUT MODEL_IDENTIFIER\n");
    return 2;
  }
  const std::string id = argv[2];
  WheelModel defaults;
  std::ostringstream xml;
  xml << R"(<?xml version="1.0" encoding="UTF-8"?>)" << "\n"
      << R"(<fmiModelDescription fmiVersion="2.0" modelName="terrawheel_wheel" guid=")" << guid() << R"(")" << "\n"
      << R"(  description="A rigid wheel on soft ground (Muro 1993): longitudinal force, torque and sinkage from the )"
      << R"(travel speed, angular velocity and load" version=")" << TERRAWHEEL_VERSION
      << R"(" generationTool="terrawheel" variableNamingConvention="flat" numberOfEventIndicators="0">)" << "\n"
      << R"(  <CoSimulation modelIdentifier=")" << id
      << R"(" canHandleVariableCommunicationStepSize="true" canBeInstantiatedOnlyOncePerProcess="false" )"
      << R"(canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="false" canSerializeFMUstate="false" )"
      << R"(providesDirectionalDerivative="false"/>)" << "\n";

  std::set<std::string> units;
  for (const auto& v : real_variables)
    if (*v.unit) units.insert(v.unit);
  xml << "  <UnitDefinitions>\n";
  for (const auto& u : units) xml << R"(    <Unit name=")" << escaped(u) << R"("/>)" << "\n";
  xml << "  </UnitDefinitions>\n";
  xml << "  <LogCategories>\n"
      << R"(    <Category name="logStatusWarning" description="a solve without equilibrium"/>)" << "\n"
      << R"(    <Category name="logStatusError" description="invalid parameters and calls"/>)" << "\n"
      << R"(    <Category name="logAll" description="everything else"/>)" << "\n"
      << "  </LogCategories>\n"
      << R"(  <DefaultExperiment startTime="0" stopTime="1" stepSize="0.01"/>)" << "\n"
      << "  <ModelVariables>\n";

  // indices (1-based, ModelVariables order) of the inputs and of the outputs, for ModelStructure
  std::string inputs;
  std::vector<int> outputs;
  int index = 0;
  for (std::size_t k = 0; k < real_variables.size(); ++k) {
    const auto& v = real_variables[k];
    ++index;
    xml << R"(    <ScalarVariable name=")" << v.name << R"(" valueReference=")" << k << R"(" description=")"
        << escaped(v.description) << R"(" )" << attributes(v.causality, true) << ">\n      <Real";
    if (*v.unit) xml << R"( unit=")" << escaped(v.unit) << R"(")";
    if (v.causality != Causality::Output) xml << R"( start=")" << number(v.field(defaults)) << R"(")";
    xml << "/>\n    </ScalarVariable>\n";
    if (v.causality == Causality::Input) inputs += (inputs.empty() ? "" : " ") + std::to_string(index);
    if (v.causality == Causality::Output) outputs.push_back(index);
  }
  for (std::size_t k = 0; k < integer_variables.size(); ++k) {
    const auto& v = integer_variables[k];
    ++index;
    std::string description = v.description;
    if (v.value_name) {
      description += " Values:";
      for (int value = 0; std::string(v.value_name(value)) != "invalid"; ++value)
        description += std::string(value ? "," : "") + " " + std::to_string(value) + " " + v.value_name(value);
    }
    xml << R"(    <ScalarVariable name=")" << v.name << R"(" valueReference=")" << integer_reference_offset + k
        << R"(" description=")" << escaped(description) << R"(" )" << attributes(v.causality, false)
        << ">\n      <Integer";
    if (v.causality != Causality::Output) xml << R"( start=")" << v.get(defaults) << R"(")";
    xml << "/>\n    </ScalarVariable>\n";
    if (v.causality == Causality::Output) outputs.push_back(index);
  }
  xml << "  </ModelVariables>\n  <ModelStructure>\n    <Outputs>\n";
  for (const int o : outputs)
    xml << R"(      <Unknown index=")" << o << R"(" dependencies=")" << inputs << R"("/>)" << "\n";
  xml << "    </Outputs>\n    <InitialUnknowns>\n";
  for (const int o : outputs) xml << R"(      <Unknown index=")" << o << R"("/>)" << "\n";
  xml << "    </InitialUnknowns>\n  </ModelStructure>\n</fmiModelDescription>\n";

  std::ofstream out(argv[1]);
  out << xml.str();
  return out ? 0 : 1;
}
