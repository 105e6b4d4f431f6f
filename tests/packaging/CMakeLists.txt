# SPDX-License-Identifier: MIT
# A separate project that uses an installed terrawheel the way a vehicle simulator would (see run.sh).
cmake_minimum_required(VERSION 3.18)
project(terrawheel_consumer LANGUAGES CXX)

find_package(terrawheel CONFIG REQUIRED)
message(STATUS "terrawheel ${terrawheel_VERSION} from ${terrawheel_DIR}")

add_executable(app main.cpp)
target_link_libraries(app PRIVATE terrawheel::terrawheel)
target_compile_options(app PRIVATE -Wall -Wextra -Wpedantic)
