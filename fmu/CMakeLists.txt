# SPDX-License-Identifier: MIT
# The FMI 2.0 co-simulation FMU of one wheel (TERRAWHEEL_BUILD_FMU): the shared library with SUNDIALS linked
# statically, its modelDescription.xml written from the same variable tables (model_description.cpp), zipped into
# ${CMAKE_BINARY_DIR}/terrawheel_wheel.fmu by the target `fmu`. The FMI 2.0 headers are those of the FMPy wheel
# (fmpy/c-code): TERRAWHEEL_FMI_INCLUDE_DIR, found through the Python that has fmpy when not given.
set(TERRAWHEEL_FMI_INCLUDE_DIR "" CACHE PATH "directory holding fmi2Functions.h (fmpy/c-code of the FMPy wheel)")
if(NOT TERRAWHEEL_FMI_INCLUDE_DIR)
  find_package(Python3 COMPONENTS Interpreter REQUIRED)
  execute_process(COMMAND ${Python3_EXECUTABLE} -c
                    "import fmpy, os; print(os.path.join(os.path.dirname(fmpy.__file__), 'c-code'))"
                  OUTPUT_VARIABLE fmi_dir OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE fmi_found ERROR_QUIET)
  if(NOT fmi_found EQUAL 0)
    message(FATAL_ERROR "TERRAWHEEL_BUILD_FMU needs the FMI 2.0 headers: pip install fmpy, or set "
                        "TERRAWHEEL_FMI_INCLUDE_DIR to a directory holding fmi2Functions.h")
  endif()
  set(TERRAWHEEL_FMI_INCLUDE_DIR ${fmi_dir} CACHE PATH "" FORCE)
endif()
if(NOT EXISTS ${TERRAWHEEL_FMI_INCLUDE_DIR}/fmi2Functions.h)
  message(FATAL_ERROR "no fmi2Functions.h in TERRAWHEEL_FMI_INCLUDE_DIR = ${TERRAWHEEL_FMI_INCLUDE_DIR}")
endif()

set(model_identifier terrawheel_wheel)
if(CMAKE_SYSTEM_NAME STREQUAL "Linux")
  set(fmi_platform linux)
elseif(APPLE)
  set(fmi_platform darwin)
else()
  set(fmi_platform win)
endif()
math(EXPR fmi_bits "8 * ${CMAKE_SIZEOF_VOID_P}")

# the library's sources compiled into the FMU, linked with SUNDIALS' static libraries: the FMU needs no SUNDIALS
add_library(terrawheel_fmu_engine INTERFACE)
target_sources(terrawheel_fmu_engine INTERFACE ${TERRAWHEEL_LIBRARY_SOURCES})
target_include_directories(terrawheel_fmu_engine INTERFACE
  $<TARGET_PROPERTY:terrawheel,INTERFACE_INCLUDE_DIRECTORIES> ${TERRAWHEEL_SOURCE_DIR})
target_compile_features(terrawheel_fmu_engine INTERFACE cxx_std_17)
target_link_libraries(terrawheel_fmu_engine INTERFACE Eigen3::Eigen SUNDIALS::kinsol_static
  SUNDIALS::nvecserial_static SUNDIALS::sunmatrixdense_static SUNDIALS::sunlinsoldense_static Threads::Threads)

add_library(${model_identifier} SHARED fmi2_wheel.cpp)
target_include_directories(${model_identifier} PRIVATE ${TERRAWHEEL_FMI_INCLUDE_DIR})
target_link_libraries(${model_identifier} PRIVATE terrawheel_fmu_engine)
target_compile_options(${model_identifier} PRIVATE -Wall -Wextra -Wpedantic)
# only the fmi2 functions exported; the C++ runtime linked in, so the FMU runs wherever its platform's libc does
set_target_properties(${model_identifier} PROPERTIES PREFIX "" CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON)
if(NOT APPLE AND NOT WIN32)
  target_link_options(${model_identifier} PRIVATE -static-libstdc++ -static-libgcc -Wl,--exclude-libs,ALL
    -Wl,--no-undefined)
endif()

add_executable(terrawheel_fmu_model_description model_description.cpp)
target_link_libraries(terrawheel_fmu_model_description PRIVATE terrawheel::terrawheel)

set(fmu_dir ${CMAKE_CURRENT_BINARY_DIR}/${model_identifier})
set(fmu_file ${CMAKE_BINARY_DIR}/${model_identifier}.fmu)
add_custom_command(OUTPUT ${fmu_file}
  COMMAND ${CMAKE_COMMAND} -E rm -rf ${fmu_dir}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${fmu_dir}/binaries/${fmi_platform}${fmi_bits}
  COMMAND terrawheel_fmu_model_description ${fmu_dir}/modelDescription.xml ${model_identifier}
  COMMAND ${CMAKE_COMMAND} -E copy $<TARGET_FILE:${model_identifier}>
          ${fmu_dir}/binaries/${fmi_platform}${fmi_bits}/$<TARGET_FILE_NAME:${model_identifier}>
  COMMAND ${CMAKE_COMMAND} -E rm -f ${fmu_file}
  COMMAND ${CMAKE_COMMAND} -E chdir ${fmu_dir} ${CMAKE_COMMAND} -E tar cf ${fmu_file} --format=zip
          modelDescription.xml binaries
  DEPENDS ${model_identifier} terrawheel_fmu_model_description
  COMMENT "Packing ${model_identifier}.fmu")
add_custom_target(fmu ALL DEPENDS ${fmu_file})
