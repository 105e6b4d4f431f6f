// SPDX-License-Identifier: MIT
#pragma once
/// \file prelude.hpp
/// Shared by every binding file: the pybind11 headers, one register function per concept, the generic binding
/// of a plain record (Wheel, Terrain, ModelOptions, NumericalOptions) from one table of its fields, and of an
/// option's enum from its EnumTable.

#include <pybind11/native_enum.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <optional>
#include <string>
#include <thread>
#include <tuple>

#include <terrawheel/terrawheel.hpp>

namespace py = pybind11;

namespace terrawheel::python {

void register_errors(py::module_& m);
void register_parameters(py::module_& m);
void register_options(py::module_& m);
void register_units(py::module_& m);
void register_result(py::module_& m);
void register_laws(py::module_& m);
void register_presets(py::module_& m);
void register_solver(py::module_& m);
void register_tabulated(py::module_& m);

/// The workers of a `threads` argument: all hardware threads where None; ValueError below 1.
inline int thread_count(std::optional<int> threads) {
  if (!threads) return std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  if (*threads < 1) throw py::value_error("threads = " + std::to_string(*threads) + " is invalid: must be >= 1");
  return *threads;
}

/// (vertical force /W, exit condition /R, Td consistency /W) as a tuple.
inline py::tuple residual_tuple(const std::array<double, 3>& r) { return py::make_tuple(r[0], r[1], r[2]); }

namespace records {

using terrawheel::for_each_field;

/// "Axle load W [N].": the docstring of a field, from its table.
template <class Fld>
std::string field_doc(const Fld& fld) {
  std::string doc = fld.doc;
  if (!doc.empty() && doc[0] >= 'a' && doc[0] <= 'z') doc[0] = static_cast<char>(doc[0] - 'a' + 'A');
  if (*fld.unit) doc += std::string(" [") + fld.unit + "]";
  return doc.back() == '.' ? doc : doc + ".";
}

/// May the field be omitted when building the record from names?
template <class T, class Fld>
constexpr bool may_omit(const Fld& fld) {
  return !FieldTable<T>::required || fld.optional;
}

template <class T>
std::string repr(const T& value) {
  std::string out = std::string(FieldTable<T>::name) + "(";
  bool first = true;
  for_each_field<T>([&](const auto& fld) {
    out += (first ? "" : ", ") + std::string(fld.name) + "=" + std::string(py::str(py::cast(value.*fld.member)));
    first = false;
  });
  return out + ")";
}

template <class T>
py::dict to_dict(const T& value) {
  py::dict out;
  for_each_field<T>([&](const auto& fld) { out[fld.name] = py::cast(value.*fld.member); });
  return out;
}

/// Field equality, with NaN equal to NaN (an unknown optional quantity equals itself).
template <class M>
bool same(const M& a, const M& b) {
  if constexpr (std::is_floating_point_v<M>) return a == b || (std::isnan(a) && std::isnan(b));
  else return a == b;
}

template <class T>
bool has_field(const std::string& name) {
  bool found = false;
  for_each_field<T>([&](const auto& fld) { found = found || name == fld.name; });
  return found;
}

/// "; did you mean 'radius'?" for the field name closest to `name`, or "".
template <class T>
std::string suggestion(const py::handle& name) {
  py::list names;
  for_each_field<T>([&](const auto& fld) { names.append(fld.name); });
  const py::list close = py::module_::import("difflib").attr("get_close_matches")(py::str(name), names, 1);
  return close.empty() ? "" : "; did you mean '" + close[0].cast<std::string>() + "'?";
}

/// The record from a mapping of field names (missing fields take the C++ default unless required); validated.
/// For the keyword constructor (`keywords`), an unknown or missing keyword is a TypeError naming it, as in
/// Python; for `from_dict`, a ValueError. A value of the wrong type is a TypeError either way.
template <class T>
T from_mapping(const py::dict& d, bool keywords) {
  const std::string call = std::string(FieldTable<T>::name) + (keywords ? "()" : ".from_dict");
  const auto signature_error = [&](const std::string& message) {
    if (keywords) throw py::type_error(call + ": " + message);
    throw py::value_error(call + ": " + message);
  };
  std::string expected;
  for_each_field<T>([&](const auto& fld) { expected += (expected.empty() ? "" : ", ") + std::string(fld.name); });
  for (auto item : d)
    if (!py::isinstance<py::str>(item.first) || !has_field<T>(item.first.cast<std::string>()))
      signature_error("unknown " + std::string(keywords ? "keyword " : "field ") + std::string(py::repr(item.first)) +
                      suggestion<T>(item.first) + " (expected " + expected + ")");
  T value{};
  for_each_field<T>([&](const auto& fld) {
    using M = typename std::decay_t<decltype(fld)>::type;
    if (!d.contains(fld.name)) {
      if (!may_omit<T>(fld))
        signature_error("missing " + std::string(keywords ? "keyword" : "field") + " '" + fld.name + "'" +
                        (*fld.unit ? std::string(" [") + fld.unit + "]" : std::string()) + " (expected " + expected +
                        ")");
      return;
    }
    try {
      value.*fld.member = d[fld.name].template cast<M>();
    } catch (const py::cast_error&) {
      const std::string type = py::str(py::type::handle_of(py::cast(M{})).attr("__name__"));
      throw py::type_error(call + ": " + fld.name + " = " + std::string(py::repr(d[fld.name])) + " is not a " + type);
    }
  });
  validate(value);
  return value;
}

/// The class docstring: FieldTable<T>::doc, then a numpydoc Parameters section from the field table (type, C++
/// default, field doc) and the ValueError of validate().
template <class T>
std::string class_doc() {
  std::string doc = std::string(FieldTable<T>::doc) + "\n\nParameters\n----------\n";
  const T defaults{};
  for_each_field<T>([&](const auto& fld) {
    const py::object value = py::cast(defaults.*fld.member);
    doc += std::string(fld.name) + " : " + std::string(py::str(py::type::handle_of(value).attr("__name__")));
    if (may_omit<T>(fld)) doc += ", default " + std::string(py::str(value));
    doc += "\n    " + field_doc(fld) + "\n";
  });
  return doc + "\nRaises\n------\nValueError\n    Naming the first invalid field, its value and its valid range.\n";
}

/// "Wheel(*, load: float, radius: float, ...)": the signature of the keyword constructor, with the default of
/// every keyword that may be omitted.
template <class T>
std::string signature() {
  std::string out = std::string(FieldTable<T>::name) + "(*";
  const T defaults{};
  for_each_field<T>([&](const auto& fld) {
    const py::object value = py::cast(defaults.*fld.member);
    out += ", " + std::string(fld.name) + ": " + std::string(py::str(py::type::handle_of(value).attr("__name__")));
    if (may_omit<T>(fld)) out += " = " + std::string(py::str(value));
  });
  return out + ")";
}

}  // namespace records

/// Binds an enum from its EnumTable: one member per value, with the value's doc as the member's __doc__, and a
/// class docstring listing the values. `kind`: "enum.Enum", "enum.IntEnum" or "enum.IntFlag".
template <class E>
void bind_enum(py::module_& m, const char* kind = "enum.Enum") {
  using Table = EnumTable<E>;
  std::string doc = std::string(Table::doc) + "\n\nValues\n------\n";
  for (const auto& v : Table::values) doc += std::string(v.name) + "\n    " + v.doc + "\n";
  py::native_enum<E> e(m, Table::name, kind, doc.c_str());
  for (const auto& v : Table::values) e.value(v.name, v.value, v.doc);
  e.finalize();
}

/// Binds a record: a keyword constructor that validates, one read/write attribute per field, `__repr__`,
/// `==`, `to_dict`/`from_dict`, pickling, `validate()`, and the class attributes `fields` (names), `units` and
/// `paper_units` (name -> unit, for records of physical quantities).
template <class T>
py::class_<T> bind_record(py::module_& m) {
  py::class_<T> cls(m, FieldTable<T>::name, records::class_doc<T>().c_str());
  // one keyword constructor that names a wrong, missing or mistyped keyword (pybind11's typed overloads would
  // answer with their signature only)
  cls.def(py::init([](const py::args& args, const py::kwargs& kwargs) {
            if (!args.empty())
              throw py::type_error(std::string(FieldTable<T>::name) + "() takes keyword arguments only: " +
                                   records::signature<T>());
            return records::from_mapping<T>(kwargs, true);
          }),
          (records::signature<T>() + "\n\nKeyword arguments only; see the class docstring.").c_str());
  py::tuple names(field_count<T>);
  py::dict units, paper_units;
  std::size_t k = 0;
  records::for_each_field<T>([&](const auto& fld) {
    cls.def_readwrite(fld.name, fld.member, records::field_doc(fld).c_str());
    names[k++] = fld.name;
    if (*fld.unit) {
      units[fld.name] = fld.unit;
      paper_units[fld.name] = fld.paper_unit;
    }
  });
  cls.attr("fields") = names;
  // inspect.signature(cls) and help(): keyword-only parameters, each of its field's type, with the C++ default where
  // it may be omitted
  const py::object parameter = py::module_::import("inspect").attr("Parameter");
  py::list parameters;
  const T defaults{};
  records::for_each_field<T>([&](const auto& fld) {
    const py::object value = py::cast(defaults.*fld.member);
    py::dict options;
    options["annotation"] = py::type::handle_of(value);
    if (records::may_omit<T>(fld)) options["default"] = value;
    parameters.append(parameter(fld.name, parameter.attr("KEYWORD_ONLY"), **options));
  });
  cls.attr("__signature__") = py::module_::import("inspect").attr("Signature")(parameters);
  if (py::len(units)) {
    cls.attr("units") = units;
    cls.attr("paper_units") = paper_units;
  }
  cls.def("__repr__", &records::repr<T>);
  cls.def("__eq__", [](const T& a, const T& b) {
    bool equal = true;
    records::for_each_field<T>([&](const auto& fld) { equal = equal && records::same(a.*fld.member, b.*fld.member); });
    return equal;
  }, py::is_operator());
  cls.def("to_dict", &records::to_dict<T>,
          "The fields as a dict.\n\nReturns\n-------\ndict\n    Field name -> value, in the order of `fields`.");
  // a class method (help() names a static one's pybind11 function record as its class)
  cls.attr("from_dict") = py::module_::import("builtins").attr("classmethod")(py::cpp_function(
      [](const py::object&, const py::dict& d) { return records::from_mapping<T>(d, false); }, py::name("from_dict"),
      py::arg("cls"), py::arg("mapping"),
                 "Build from a mapping of field names to values (the inverse of `to_dict`).\n\n"
                 "Parameters\n----------\nmapping : dict\n    Field name -> value; fields with a default may be "
                 "omitted.\n\nRaises\n------\nValueError\n    For a missing or unknown field or an invalid value.\n"
                 "TypeError\n    For a value of the wrong type."));
  cls.def("validate", [](const T& value) { validate(value); },
          "Check every field.\n\nRaises\n------\nValueError\n    Naming the first invalid field and its valid range.");
  cls.def(py::pickle(&records::to_dict<T>, [](const py::dict& d) { return records::from_mapping<T>(d, false); }));
  return cls;
}

}  // namespace terrawheel::python
