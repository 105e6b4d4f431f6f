// SPDX-License-Identifier: MIT
// The enum tables of options.hpp: names, value counts and what validate() accepts, all read from one table.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include <cstring>
#include <stdexcept>
#include <string>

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
