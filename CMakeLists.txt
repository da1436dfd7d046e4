cmake_minimum_required(VERSION 3.25)
project(mocaptopo VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(MOCAPTOPO_BUILD_TESTS "Build the GoogleTest suite" ON)
option(MOCAPTOPO_BUILD_BENCHMARKS "Build the Google Benchmark binaries" ON)
option(MOCAPTOPO_WERROR "Treat warnings in our own code as errors" OFF)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Ceres REQUIRED)
find_package(Boost 1.74 REQUIRED)
find_package(spdlog REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(assimp 5 REQUIRED)

# The Python module (python/): on by default where pybind11 is found.
find_package(Python COMPONENTS Interpreter Development.Module QUIET)
find_package(pybind11 CONFIG QUIET)
set(MOCAPTOPO_PYTHON_DEFAULT OFF)
if(pybind11_FOUND AND Python_FOUND)
  set(MOCAPTOPO_PYTHON_DEFAULT ON)
endif()
option(MOCAPTOPO_PYTHON "Build the Python module 'mocaptopo' (pybind11)" ${MOCAPTOPO_PYTHON_DEFAULT})
# Everything is built position-independent: the Python module and the CLI's commands module
# (app/) link the libraries into shared objects.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

# Warnings for our own targets only.
add_library(mocaptopo_warnings INTERFACE)
# -Wno-restrict: GCC 12 reports a false overlap inside std::string's operator+ (GCC bug 105651).
target_compile_options(mocaptopo_warnings INTERFACE -Wall -Wextra -Wpedantic
                       $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>
                       $<$<BOOL:${MOCAPTOPO_WERROR}>:-Werror>)

add_subdirectory(libtopo)
add_subdirectory(mocap_io)
add_subdirectory(pipeline)
add_subdirectory(app)
if(MOCAPTOPO_PYTHON)
  add_subdirectory(python)
endif()

if(MOCAPTOPO_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()

if(MOCAPTOPO_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(tests/bench)
endif()

# libFuzzer targets for the readers (clang only): see scripts/fuzz.sh.
option(MOCAPTOPO_BUILD_FUZZERS "Build the libFuzzer targets (needs clang)" OFF)
if(MOCAPTOPO_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)
endif()
