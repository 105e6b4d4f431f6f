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

#include <string>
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

/// (vertical force /W, exit condition /R, Td consistency /W) as a tuple.
inline py::tuple residual_tuple(const std::array<double, 3>& r) { return py::make_tuple(r[0], r[1], r[2]); }

/// One member of a record: its name, pointer, SI and paper units ("" for options) and docstring.
template <class T, class M>
struct Field {
  using type = M;
  const char* name;
  M T::*ptr;
  const char* unit;
  const char* paper_unit;
  const char* doc;
};

template <class T, class M>
constexpr Field<T, M> field(const char* name, M T::*ptr, const char* doc) {
  return {name, ptr, "", "", doc};
}

template <class T, class M>
constexpr Field<T, M> quantity(const char* name, M T::*ptr, const char* unit, const char* paper_unit,
                               const char* doc) {
  return {name, ptr, unit, paper_unit, doc};
}

/// A quantity that may be omitted even in a record whose fields are required (it keeps the C++ default).
template <class T, class M>
struct OptionalField : Field<T, M> {};

template <class T, class M>
constexpr OptionalField<T, M> optional_quantity(const char* name, M T::*ptr, const char* unit,
                                                const char* paper_unit, const char* doc) {
  return {{name, ptr, unit, paper_unit, doc}};
}

template <class T, class M>
constexpr bool is_optional(const Field<T, M>&) { return false; }
template <class T, class M>
constexpr bool is_optional(const OptionalField<T, M>&) { return true; }

/// Specialised per record type: `name`, `doc` (a summary; the Parameters section is generated), `fields` (a
/// tuple of Field) and `required` (true: the keyword constructor has no defaults; false: each keyword defaults to
/// the C++ default).
template <class T>
struct Record;

namespace records {

template <class T, class F>
void for_each_field(F&& f) {
  std::apply([&](const auto&... fields) { (f(fields), ...); }, Record<T>::fields);
}

template <class T>
std::string repr(const T& value) {
  std::string out = std::string(Record<T>::name) + "(";
  bool first = true;
  for_each_field<T>([&](const auto& fld) {
    out += (first ? "" : ", ") + std::string(fld.name) + "=" + std::string(py::str(py::cast(value.*fld.ptr)));
    first = false;
  });
  return out + ")";
}

template <class T>
py::dict to_dict(const T& value) {
  py::dict out;
  for_each_field<T>([&](const auto& fld) { out[fld.name] = py::cast(value.*fld.ptr); });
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
  const std::string call = std::string(Record<T>::name) + (keywords ? "()" : ".from_dict");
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
      if (Record<T>::required && !is_optional(fld))
        signature_error("missing " + std::string(keywords ? "keyword" : "field") + " '" + fld.name + "'" +
                        (*fld.unit ? std::string(" [") + fld.unit + "]" : std::string()) + " (expected " + expected +
                        ")");
      return;
    }
    try {
      value.*fld.ptr = d[fld.name].template cast<M>();
    } catch (const py::cast_error&) {
      const std::string type = py::str(py::type::handle_of(py::cast(M{})).attr("__name__"));
      throw py::type_error(call + ": " + fld.name + " = " + std::string(py::repr(d[fld.name])) + " is not a " + type);
    }
  });
  validate(value);
  return value;
}

/// The class docstring: Record<T>::doc, then a numpydoc Parameters section from the field table (type, C++
/// default, field doc) and the ValueError of validate().
template <class T>
std::string class_doc() {
  std::string doc = std::string(Record<T>::doc) + "\n\nParameters\n----------\n";
  const T defaults{};
  for_each_field<T>([&](const auto& fld) {
    const py::object value = py::cast(defaults.*fld.ptr);
    doc += std::string(fld.name) + " : " + std::string(py::str(py::type::handle_of(value).attr("__name__")));
    if (!Record<T>::required || is_optional(fld)) doc += ", default " + std::string(py::str(value));
    doc += "\n    " + std::string(fld.doc) + "\n";
  });
  return doc + "\nRaises\n------\nValueError\n    Naming the first invalid field, its value and its valid range.\n";
}

/// "Wheel(*, load: float, radius: float, ...)": the signature of the keyword constructor, with the default of
/// every keyword that may be omitted.
template <class T>
std::string signature() {
  std::string out = std::string(Record<T>::name) + "(*";
  const T defaults{};
  for_each_field<T>([&](const auto& fld) {
    const py::object value = py::cast(defaults.*fld.ptr);
    out += ", " + std::string(fld.name) + ": " + std::string(py::str(py::type::handle_of(value).attr("__name__")));
    if (!Record<T>::required || is_optional(fld)) out += " = " + std::string(py::str(value));
  });
  return out + ")";
}

}  // namespace records

/// Binds an option's enum from its EnumTable (options.hpp): one member per value, with the value's doc as the
/// member's __doc__, and a class docstring listing the values.
template <class E>
void bind_enum(py::module_& m) {
  using Table = EnumTable<E>;
  std::string doc = std::string(Table::doc) + "\n\nValues\n------\n";
  for (const auto& v : Table::values) doc += std::string(v.name) + "\n    " + v.doc + "\n";
  py::native_enum<E> e(m, Table::name, "enum.Enum", doc.c_str());
  for (const auto& v : Table::values) e.value(v.name, v.value, v.doc);
  e.finalize();
}

/// Binds a record: a keyword constructor that validates, one read/write attribute per field, `__repr__`,
/// `==`, `to_dict`/`from_dict`, pickling, `validate()`, and the class attributes `fields` (names), `units` and
/// `paper_units` (name -> unit, for records of physical quantities).
template <class T>
py::class_<T> bind_record(py::module_& m) {
  py::class_<T> cls(m, Record<T>::name, records::class_doc<T>().c_str());
  // one keyword constructor that names a wrong, missing or mistyped keyword (pybind11's typed overloads would
  // answer with their signature only)
  cls.def(py::init([](const py::args& args, const py::kwargs& kwargs) {
            if (!args.empty())
              throw py::type_error(std::string(Record<T>::name) + "() takes keyword arguments only: " +
                                   records::signature<T>());
            return records::from_mapping<T>(kwargs, true);
          }),
          (records::signature<T>() + "\n\nKeyword arguments only; see the class docstring.").c_str());
  py::tuple names(std::tuple_size_v<decltype(Record<T>::fields)>);
  py::dict units, paper_units;
  std::size_t k = 0;
  records::for_each_field<T>([&](const auto& fld) {
    cls.def_readwrite(fld.name, fld.ptr, fld.doc);
    names[k++] = fld.name;
    if (*fld.unit) {
      units[fld.name] = fld.unit;
      paper_units[fld.name] = fld.paper_unit;
    }
  });
  cls.attr("fields") = names;
  if (py::len(units)) {
    cls.attr("units") = units;
    cls.attr("paper_units") = paper_units;
  }
  cls.def("__repr__", &records::repr<T>);
  cls.def("__eq__", [](const T& a, const T& b) {
    bool equal = true;
    records::for_each_field<T>([&](const auto& fld) { equal = equal && records::same(a.*fld.ptr, b.*fld.ptr); });
    return equal;
  }, py::is_operator());
  cls.def("to_dict", &records::to_dict<T>,
          "The fields as a dict.\n\nReturns\n-------\ndict\n    Field name -> value, in the order of `fields`.");
  cls.def_static("from_dict", [](const py::dict& d) { return records::from_mapping<T>(d, false); }, py::arg("mapping"),
                 "Build from a mapping of field names to values (the inverse of `to_dict`).\n\n"
                 "Parameters\n----------\nmapping : dict\n    Field name -> value; fields with a default may be "
                 "omitted.\n\nRaises\n------\nValueError\n    For a missing or unknown field or an invalid value.\n"
                 "TypeError\n    For a value of the wrong type.");
  cls.def("validate", [](const T& value) { validate(value); },
          "Check every field.\n\nRaises\n------\nValueError\n    Naming the first invalid field and its valid range.");
  cls.def(py::pickle(&records::to_dict<T>, [](const py::dict& d) { return records::from_mapping<T>(d, false); }));
  return cls;
}

}  // namespace terrawheel::python
