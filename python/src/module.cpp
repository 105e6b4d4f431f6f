// SPDX-License-Identifier: MIT
// The compiled core of the terrawheel Python package.
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <set>
#include <string>
#include <vector>

#include "prelude.hpp"

namespace terrawheel::python {
void register_wong_reece(py::module_& m);  // wong_reece.cpp

namespace {

/// The parameters of "name(a: T, b: U = 2) -> R" split at the commas outside brackets and quotes.
std::vector<std::string> split_parameters(const std::string& list) {
  std::vector<std::string> out(1);
  int depth = 0;
  char quote = 0;
  for (const char c : list) {
    if (quote) {
      if (c == quote) quote = 0;
    } else if (c == '\'' || c == '"') {
      quote = c;
    } else if (c == '(' || c == '[' || c == '{' || c == '<') {
      ++depth;
    } else if (c == ')' || c == ']' || c == '}' || c == '>') {
      --depth;
    } else if (c == ',' && depth == 0) {
      out.emplace_back();
      continue;
    }
    out.back() += c;
  }
  return out;
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(' '), e = s.find_last_not_of(' ');
  return b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
}

/// A default CPython's text signatures accept (a number, a string, None, True, False), or "..." for any other
/// (an enum value, NaN): the docstring's Parameters section names it.
std::string literal_or_ellipsis(const std::string& value) {
  if (value == "None" || value == "True" || value == "False") return value;
  if (!value.empty() && (value.front() == '\'' || value.front() == '"')) return value;
  char* end = nullptr;
  const double x = std::strtod(value.c_str(), &end);
  return end && *end == '\0' && !value.empty() && std::isfinite(x) ? value : "...";
}

/// "name(a: T, b: U = 2) -> R\n\nDoc" (pybind11's docstring) as "name(a, b=2)\n--\n\nDoc": CPython reads the first
/// part as the function's __text_signature__ (inspect.signature, help()) and shows the rest as __doc__. The types
/// are in the docstrings' Parameters sections, in Python's words rather than pybind11's typing.SupportsFloat.
std::string text_signature(const std::string& doc) {
  const auto open = doc.find('(');
  const auto line_end = doc.find('\n');
  if (open == std::string::npos || (line_end != std::string::npos && open > line_end)) return "";
  int depth = 0;
  std::size_t close = open;
  for (; close < doc.size(); ++close) {
    if (doc[close] == '(') ++depth;
    if (doc[close] == ')' && --depth == 0) break;
  }
  if (close >= doc.size()) return "";
  std::string out = doc.substr(0, open) + "(";
  bool first = true;
  for (const std::string& raw : split_parameters(doc.substr(open + 1, close - open - 1))) {
    const std::string p = trim(raw);
    if (p.empty()) continue;
    const auto eq = p.find(" = ");
    const std::string name = trim(p.substr(0, std::min(p.find(':'), eq)));
    out += (first ? "" : ", ") + name;
    if (eq != std::string::npos) out += "=" + literal_or_ellipsis(trim(p.substr(eq + 3)));
    first = false;
  }
  out += ")\n--\n\n";
  const auto body = doc.find_first_not_of('\n', doc.find('\n', close));
  return out + (body == std::string::npos ? std::string() : doc.substr(body));
}

/// Gives a function of pybind11 a text signature, once.
void sign(PyObject* f, std::set<PyObject*>& done) {
  if (!PyCFunction_Check(f) || !py::detail::function_record_ptr_from_PyObject(PyCFunction_GET_SELF(f)) ||
      !done.insert(f).second)
    return;
  PyMethodDef* def = reinterpret_cast<PyCFunctionObject*>(f)->m_ml;
  if (!def->ml_doc || std::strstr(def->ml_doc, "\n--\n\n")) return;
  const std::string signed_doc = text_signature(def->ml_doc);
  if (signed_doc.empty()) return;
  // pybind11 allocated the docstring with strdup and frees it with free: the same here
  char* previous = const_cast<char*>(def->ml_doc);
  def->ml_doc = strdup(signed_doc.c_str());
  std::free(previous);
}

/// Signs every function of a namespace (a module's or a class's __dict__): plain, methods, class and static
/// methods, and recurses into the classes and submodules of the core.
void sign_all(const py::handle& ns, std::set<PyObject*>& done) {
  if (!done.insert(ns.ptr()).second) return;
  const py::list members = py::getattr(ns, "__dict__").attr("values")();  // a class's is a mappingproxy
  for (const py::handle value : members) {
    PyObject* v = value.ptr();
    if (PyCFunction_Check(v)) {
      sign(v, done);
    } else if (PyInstanceMethod_Check(v)) {
      sign(PyInstanceMethod_GET_FUNCTION(v), done);
    } else if (PyObject_TypeCheck(v, &PyStaticMethod_Type) || PyObject_TypeCheck(v, &PyClassMethod_Type)) {
      sign(py::getattr(value, "__func__").ptr(), done);
    } else if (PyType_Check(v) || PyModule_Check(v)) {  // the classes and submodules of the core
      const std::string where = py::str(py::getattr(value, PyType_Check(v) ? "__module__" : "__name__"));
      if (where.rfind("terrawheel._core", 0) == 0) sign_all(value, done);
    }
  }
}

}  // namespace
}  // namespace terrawheel::python

PYBIND11_MODULE(_core, m) {
  m.doc() = "terrawheel's compiled core: the Muro (1993) driven rigid wheel on soft ground.";
  m.attr("__version__") = TERRAWHEEL_VERSION;
  using namespace terrawheel::python;
  register_errors(m);
  register_parameters(m);
  register_options(m);
  register_units(m);
  register_result(m);
  register_laws(m);
  register_presets(m);
  register_solver(m);
  register_tabulated(m);
  register_wong_reece(m);
  std::set<PyObject*> done;
  sign_all(m, done);  // last: every function is defined
}
