// SPDX-License-Identifier: MIT
#pragma once
/// \file tables.hpp
/// One table per concept: the values of an enum (EnumTable) and the fields of a record (FieldTable), each written
/// once next to its type. validate(), enum_name, the Python bindings and their stubs, the glossary and the fuzzer
/// all read them, so a new value or field is one new row. Tables are constexpr: reading one costs nothing.

#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <tuple>
#include <type_traits>
#include <utility>

#include "terrawheel/errors.hpp"

namespace terrawheel {

/// One value of an enum: the value, its name (the Python enum member) and its meaning.
template <class E>
struct EnumValue {
  E value;
  const char* name;
  const char* doc;
};

/// The one table of an enum, specialised next to it: `name`, `doc` and `values` (EnumValue or a row type with at
/// least those members) in value order 0, 1, ..., or for a set of flags (`flags = true`) in bit order 1, 2, 4, ...
template <class E>
struct EnumTable;

/// Number of values of an enum.
template <class E>
inline constexpr int enum_count = static_cast<int>(EnumTable<E>::values.size());

namespace detail {
template <class E, class = void>
struct is_flags : std::false_type {};
template <class E>
struct is_flags<E, std::void_t<decltype(EnumTable<E>::flags)>> : std::bool_constant<EnumTable<E>::flags> {};

/// The number row k of the table must hold: k, or 2^k for flags.
template <class E>
constexpr bool in_value_order() {
  for (int k = 0; k < enum_count<E>; ++k) {
    const auto v = static_cast<long long>(EnumTable<E>::values[k].value);
    if (v != (is_flags<E>::value ? 1ll << k : k)) return false;
  }
  return true;
}

template <class E, class = void>
struct has_enum_table : std::false_type {};
template <class E>
struct has_enum_table<E, std::void_t<decltype(EnumTable<E>::values)>> : std::true_type {};
}  // namespace detail

/// The name of a value (e.g. "MAX_DEFORMATION"), or "invalid" for a value outside its table (for flags: the name
/// of a single bit).
template <class E>
constexpr const char* enum_name(E e) noexcept {
  static_assert(detail::in_value_order<E>(), "EnumTable values must be listed in value order");
  const auto v = static_cast<long long>(e);
  for (int k = 0; k < enum_count<E>; ++k)
    if (static_cast<long long>(EnumTable<E>::values[k].value) == v) return EnumTable<E>::values[k].name;
  return "invalid";
}

/// The values a number accepts, and how an error message states them: finite, and between lo and hi, each end
/// included unless open.
struct Range {
  double lo, hi;
  bool lo_open, hi_open;
  const char* text;  ///< as the error message says it, e.g. "finite and > 0", "in (0, 2]"
  bool contains(double v) const noexcept {
    return std::isfinite(v) && (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
  }
};

inline constexpr Range positive{0.0, std::numeric_limits<double>::infinity(), true, true, "finite and > 0"};
inline constexpr Range non_negative{0.0, std::numeric_limits<double>::infinity(), false, true, "finite and >= 0"};
/// (lo, hi]
constexpr Range above_up_to(double lo, double hi, const char* text) { return {lo, hi, true, false, text}; }
/// [lo, hi]
constexpr Range closed(double lo, double hi, const char* text) { return {lo, hi, false, false, text}; }
/// The range of an enum field: every value of its EnumTable (the message names the enum).
inline constexpr Range any_enum_value{0.0, 0.0, false, false, ""};

/// One field of a record: its name, member, SI unit ("" for a reading or a count), the unit of the paper's tables
/// (the presets and --paper-units; "" where the same), the values it accepts and what it means.
template <class T, class M>
struct Field {
  using record_type = T;
  using type = M;
  const char* name;
  M T::*member;
  const char* unit;
  const char* paper_unit;
  Range range;
  const char* doc;
  /// May be omitted and NaN (unknown) even where the record's other fields are required; such a field's
  /// consistency with the others is checked by the record's validate().
  bool optional = false;
};

/// The one table of a record, specialised next to it: `name` (the type), `prefix` (how error messages name it:
/// "wheel", "terrain", "options", "numerics"), `doc`, `required` (no field may be omitted when building one from
/// names, as the Python keyword constructor does) and `fields`, a tuple of Field in declaration order.
template <class T>
struct FieldTable;

/// Number of fields of a record.
template <class T>
inline constexpr int field_count = static_cast<int>(std::tuple_size_v<std::decay_t<decltype(FieldTable<T>::fields)>>);

/// f(field) for every Field of T's table, in order.
template <class T, class F>
constexpr void for_each_field(F&& f) {
  std::apply([&](const auto&... fields) { (f(fields), ...); }, FieldTable<T>::fields);
}

/// f(field, value) for every field of a record, value a reference to the record's member.
template <class T, class F>
constexpr void for_each_field(T& record, F&& f) {
  for_each_field<std::remove_const_t<T>>([&](const auto& fld) { f(fld, record.*fld.member); });
}

namespace detail {

/// Throws std::invalid_argument naming "prefix.name", the value and the range; cold, as every error path.
[[noreturn]] [[gnu::cold]] [[gnu::noinline]] inline void throw_field(const char* prefix, const char* name,
                                                                    double value, const char* range) {
  throw_invalid((*prefix ? std::string(prefix) + "." + name : std::string(name)).c_str(), value, range);
}

/// Throws std::invalid_argument unless e is a value of its EnumTable.
[[noreturn]] [[gnu::cold]] [[gnu::noinline]] inline void throw_enum(const char* prefix, const char* name, int k,
                                                                   const char* enum_type, int count) {
  const std::string range =
      std::string("a value of ") + enum_type + " (0 to " + std::to_string(count - 1) + ")";
  throw_field(prefix, name, k, range.c_str());
}

/// Throws std::invalid_argument naming `option` unless e is a value of its EnumTable.
template <class E>
void require_enum(E e, const char* option) {
  static_assert(in_value_order<E>(), "EnumTable values must be listed in value order");
  const int k = static_cast<int>(e);
  if (k < 0 || k >= enum_count<E>) throw_enum("", option, k, EnumTable<E>::name, enum_count<E>);
}

/// Checks every field of a record against its Range (enums: against their EnumTable; optional fields accept NaN),
/// in table order: the first invalid field is the one named.
template <class T>
void validate_fields(const T& record) {
  for_each_field<T>([&](const auto& fld) {
    using M = typename std::decay_t<decltype(fld)>::type;
    const M& v = record.*fld.member;
    if constexpr (std::is_enum_v<M>) {
      static_assert(in_value_order<M>(), "EnumTable values must be listed in value order");
      const int k = static_cast<int>(v);
      if (k < 0 || k >= enum_count<M>) throw_enum(FieldTable<T>::prefix, fld.name, k, EnumTable<M>::name, enum_count<M>);
    } else {
      const double x = static_cast<double>(v);
      if (!fld.range.contains(x) && !(fld.optional && std::isnan(x)))
        throw_field(FieldTable<T>::prefix, fld.name, x, fld.range.text);
    }
  });
}

constexpr bool same_text(const char* a, const char* b) {
  while (*a && *a == *b) ++a, ++b;
  return *a == *b;
}

}  // namespace detail
}  // namespace terrawheel
