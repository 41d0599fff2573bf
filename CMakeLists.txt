cmake_minimum_required(VERSION 3.20)
project(clogsim VERSION 0.1.0 LANGUAGES CXX)

# clogsim: event-driven and Box2D simulations of vibrated disks clogging a 2D hopper.
# One library (geometry/, events/, core/), one Box2D library (validation/box2d/), thin executables
# in tools/, tests in tests/. Dependencies come from Debian packages (tools/install-deps.sh).

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(CLOGSIM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(CLOGSIM_TESTS "Build the GoogleTest suite" ON)
option(CLOGSIM_BENCHMARKS "Build the benchmark programs" ON)
option(CLOGSIM_MPI "clogsim sweep under mpirun (needs an MPI, e.g. libopenmpi-dev)" OFF)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED COMPONENTS program_options)
find_package(GSL REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(box2d 2.4 REQUIRED)
# GLPK (Debian: libglpk-dev) has no CMake package: the sleep groups' equilibrium test solves its
# linear feasibility problems with it (events/group_statics.cpp).
find_path(GLPK_INCLUDE_DIR glpk.h REQUIRED)
find_library(GLPK_LIBRARY glpk REQUIRED)

# Warnings and bit-for-bit reproducibility (no fused multiply-add contraction) on every target.
add_library(clogsim_flags INTERFACE)
target_compile_options(clogsim_flags INTERFACE -Wall -Wextra -ffp-contract=off)
if(CLOGSIM_SANITIZE)
  target_compile_options(clogsim_flags INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer
                                                 -fno-sanitize-recover=undefined)
  target_link_options(clogsim_flags INTERFACE -fsanitize=address,undefined)
  target_compile_definitions(clogsim_flags INTERFACE CLOGSIM_SANITIZE_BUILD=1)
endif()

configure_file(core/version.hpp.in ${CMAKE_BINARY_DIR}/generated/core/version.hpp @ONLY)

add_library(clogsim_lib STATIC)
target_include_directories(clogsim_lib PUBLIC ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(clogsim_lib PUBLIC clogsim_flags Eigen3::Eigen nlohmann_json::nlohmann_json
                                         GSL::gsl ${GLPK_LIBRARY})
target_include_directories(clogsim_lib PRIVATE ${GLPK_INCLUDE_DIR})
# The commit the binary is built from (core/build_id.hpp), looked up at every build.
set(CLOGSIM_BUILD_ID_SOURCE ${CMAKE_BINARY_DIR}/generated/core/build_id.cpp)
add_custom_target(clogsim_build_id
                  COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_SOURCE_DIR} -DOUT=${CLOGSIM_BUILD_ID_SOURCE}
                          -P ${CMAKE_SOURCE_DIR}/cmake/build_id.cmake
                  BYPRODUCTS ${CLOGSIM_BUILD_ID_SOURCE}
                  COMMENT "clogsim build id" VERBATIM)
target_sources(clogsim_lib PRIVATE ${CLOGSIM_BUILD_ID_SOURCE})
add_dependencies(clogsim_lib clogsim_build_id)
if(CLOGSIM_TESTS)
  enable_testing()  # before validation/, whose programs register tests too
endif()
add_subdirectory(geometry)
add_subdirectory(events)
add_subdirectory(core)
add_subdirectory(validation)
add_subdirectory(tools)

if(CLOGSIM_TESTS)
  add_subdirectory(tests)
endif()
