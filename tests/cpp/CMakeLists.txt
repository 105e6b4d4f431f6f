# SPDX-License-Identifier: MIT
# doctest is found by the top-level CMakeLists (the tests are skipped with a message without it)

# One test executable per concept: terrawheel_add_test(kinematics) builds test_kinematics.cpp.
function(terrawheel_add_test name)
  add_executable(test_${name} test_${name}.cpp)
  target_link_libraries(test_${name} PRIVATE terrawheel::terrawheel doctest::doctest)
  target_compile_options(test_${name} PRIVATE -Wall -Wextra -Wpedantic)
  add_test(NAME ${name} COMMAND test_${name})
endfunction()

file(GLOB test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(source ${test_sources})
  get_filename_component(stem ${source} NAME_WE)
  string(REGEX REPLACE "^test_" "" name ${stem})
  terrawheel_add_test(${name})
endforeach()
