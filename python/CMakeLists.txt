# SPDX-License-Identifier: MIT
# The extension module terrawheel._core, installed into the wheel (component "python").
find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 3.0 CONFIG REQUIRED)  # 3.0: py::native_enum

pybind11_add_module(_core
  src/module.cpp
  src/errors.cpp
  src/parameters.cpp
  src/options.cpp
  src/units.cpp
  src/result.cpp
  src/laws.cpp
  src/presets.cpp
  src/solver.cpp
  src/tabulated.cpp
  src/wong_reece.cpp)
target_link_libraries(_core PRIVATE terrawheel::terrawheel)
target_compile_options(_core PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra>)

install(TARGETS _core DESTINATION terrawheel COMPONENT python)
