// SPDX-License-Identifier: MIT
// The enum tables of options.hpp: names, value counts and what validate() accepts, all read from one table.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include <cstring>
#include <stdexcept>
#include <cmath>
#include <string>
#include <type_traits>

#include <terrawheel/terrawheel.hpp>

using namespace terrawheel;

namespace {

/// Every value of the table is accepted by validate() and named; the first value past the table is refused
/// with a message naming the option, the value and the range the table gives.
template <class E>
void check_table(E ModelOptions::*member, const std::string& option) {
  const auto& values = EnumTable<E>::values;
  REQUIRE(enum_count<E> == static_cast<int>(values.size()));
  for (int k = 0; k < enum_count<E>; ++k) {
    CHECK(static_cast<int>(values[k].value) == k);
    CHECK(std::strcmp(enum_name(values[k].value), values[k].name) == 0);
    CHECK(std::strlen(values[k].doc) > 0);
    ModelOptions o;
    o.*member = values[k].value;
    CHECK_NOTHROW(validate(o));
  }
  ModelOptions o;
  o.*member = static_cast<E>(enum_count<E>);
  CHECK(std::strcmp(enum_name(o.*member), "invalid") == 0);
  try {
    validate(o);
    FAIL("validate accepted a value past the table of " << EnumTable<E>::name);
  } catch (const std::invalid_argument& e) {
    const std::string expected = "options." + option + " = " + std::to_string(enum_count<E>) +
                                 " is invalid: must be a value of " + EnumTable<E>::name + " (0 to " +
                                 std::to_string(enum_count<E> - 1) + ")";
    CHECK(e.what() == expected);
  }
  o.*member = static_cast<E>(-1);
  CHECK_THROWS_AS(validate(o), std::invalid_argument);
}

}  // namespace

TEST_CASE("each option's table drives its names and its validation") {
  check_table(&ModelOptions::switch_point, "switch_point");
  check_table(&ModelOptions::velocity_effect, "velocity_effect");
  check_table(&ModelOptions::slip_sinkage, "slip_sinkage");
  check_table(&ModelOptions::compaction_speed, "compaction_speed");
  check_table(&ModelOptions::compaction_factor, "compaction_factor");
  check_table(&ModelOptions::rut_plate, "rut_plate");
  check_table(&ModelOptions::eccentricity_moment, "eccentricity_moment");
  check_table(&ModelOptions::resultant_angle, "resultant_angle");
  check_table(&ModelOptions::corrected_entry, "corrected_entry");
  check_table(&ModelOptions::skid_sinkage, "skid_sinkage");
  check_table(&ModelOptions::braking_efficiency, "braking_efficiency");
}

namespace {

/// Every field of a valid record set just outside its range is refused by validate() with the message its table
/// row gives; every enum field of ModelOptions is a reading whose table starts with its tag.
template <class T>
void check_fields(const T& valid) {
  CHECK_NOTHROW(validate(valid));
  int fields = 0;
  for_each_field<T>([&](const auto& fld) {
    using M = typename std::decay_t<decltype(fld)>::type;
    ++fields;
    CHECK(std::strlen(fld.doc) > 0);
    T bad = valid;
    std::string shown;
    if constexpr (std::is_enum_v<M>) {
      bad.*fld.member = static_cast<M>(enum_count<M>);
      shown = std::to_string(enum_count<M>) + " is invalid: must be a value of " + EnumTable<M>::name;
    } else if constexpr (std::is_integral_v<M>) {
      bad.*fld.member = static_cast<M>(fld.range.lo) - 1;
      shown = std::to_string(bad.*fld.member) + " is invalid: must be " + fld.range.text;
    } else {
      bad.*fld.member = fld.optional ? -1.0 : NAN;
      shown = std::string(fld.optional ? "-1" : "nan") + " is invalid: must be " + fld.range.text;
    }
    const std::string expected = std::string(FieldTable<T>::prefix) + "." + fld.name + " = " + shown;
    try {
      validate(bad);
      FAIL("validate accepted " << expected);
    } catch (const std::invalid_argument& e) {
      CHECK(std::string(e.what()).rfind(expected, 0) == 0);
    }
  });
  CHECK(fields == field_count<T>);
}

}  // namespace

TEST_CASE("each record's field table drives validate(): the field, the value and the range of its row") {
  check_fields(presets::muro1993_wheel());
  Terrain t = presets::muro1993_terrain();
  t.rate_speed_min = 0.001;
  t.rate_speed_max = 0.2;
  check_fields(t);
  check_fields(ModelOptions{});
  check_fields(NumericalOptions{});
  CHECK(field_count<NumericalOptions> == 4);  // max_evaluations included
}

TEST_CASE("the field table of Terrain starts with its 15 constants, in the order of terrain_constants") {
  int k = 0;
  for_each_field<Terrain>([&](const auto& fld) {
    if (k < terrain_constant_count) CHECK(std::string(fld.name) == terrain_constant_names[k]);
    ++k;
  });
  CHECK(k == terrain_constant_count + 2);  // and the rate-law speed range
}

TEST_CASE("Status, Warning, Sensitivities and Domain are each one table") {
  CHECK(status_count == 9);
  for (int k = 0; k < status_count; ++k) {
    const auto& row = EnumTable<Status>::values[k];
    CHECK(std::string(to_string(row.value)) == row.text);
    CHECK(no_equilibrium(row.value) == row.no_equilibrium);
    CHECK(std::string(enum_name(row.value)) == row.name);
  }
  CHECK(std::string(to_string(Status::TractionLimit)) == "traction limit");
  CHECK(no_equilibrium(Status::Fold));
  CHECK_FALSE(no_equilibrium(Status::WorkLimit));
  CHECK(std::string(to_string(static_cast<Status>(status_count))) == "unknown");
  CHECK(std::string(enum_name(NoCompaction)) == "NO_COMPACTION");  // flags: by bit
  CHECK(enum_count<Warning> == 6);
  CHECK(std::string(enum_name(SinkageFallsWithSlip)) == "SINKAGE_FALLS_WITH_SLIP");
  CHECK(std::string(enum_name(Sensitivities::OperatingParameters)) == "OPERATING_POINT");
  CHECK(std::string(enum_name(Domain::SinksPastRadius)) == "SINKS_PAST_RADIUS");
}

TEST_CASE("the defaults are values of the tables") {
  const ModelOptions o;
  CHECK(std::string(enum_name(o.switch_point)) == "MAX_DEFORMATION");
  CHECK(std::string(enum_name(o.rut_plate)) == "WHEEL_ADVANCE");
  CHECK(std::string(enum_name(o.compaction_factor)) == "DIRECT");
}

TEST_CASE("messages give a number in the fewest digits that read back exactly") {
  try {
    detail::throw_invalid("slip", 8.09, "in [0, 1)");
  } catch (const std::invalid_argument& e) {
    CHECK(std::string(e.what()) == "slip = 8.09 is invalid: must be in [0, 1)");
  }
  try {
    detail::throw_invalid("x", 0.1 + 0.2, "small");
  } catch (const std::invalid_argument& e) {
    CHECK(std::string(e.what()) == "x = 0.30000000000000004 is invalid: must be small");  // not rounded away
  }
}

TEST_CASE("result_fields give every output a symbol and a description") {
  for (const ResultField& f : result_fields) {
    CHECK(std::strlen(f.symbol) > 0);
    CHECK(std::strlen(f.description) > 0);
  }
}

TEST_CASE("the outputs with sensitivities are one table: each Output's member, named by its row of result_fields") {
  CHECK(std::string(output_name(Output::Td)) == "td");
  CHECK(std::string(output_name(Output::DrivingForce)) == "driving_force");
  CHECK(std::string(output_name(Output::Efficiency)) == "efficiency");
  for (int i = 0; i < output_count; ++i) {
    const Output y = static_cast<Output>(i);
    CAPTURE(i);
    CHECK(std::string(output_name(y)) != "invalid");
    for (int j = 0; j < i; ++j) CHECK(output_members[j].member != output_members[i].member);
  }
  CHECK(std::string(output_name(static_cast<Output>(output_count))) == "invalid");
}
