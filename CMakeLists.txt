cmake_minimum_required(VERSION 3.22)
project(granshear VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(GRANSHEAR_NATIVE "Compile for this machine's CPU (-march=native)" ON)
option(GRANSHEAR_TESTS "Build the tests" ON)
option(GRANSHEAR_BENCH "Build the benchmarks" ON)
option(GRANSHEAR_FUZZ "Build the libFuzzer targets (clang)" OFF)
option(GRANSHEAR_PYTHON "Build the Python module granshear (pybind11)" ON)

if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

add_compile_options(-Wall -Wextra)
# No FMA contraction (g++ contracts by default even in ISO mode): results then do not depend
# on how the compiler fuses a refactored loop, so optimisations can be checked bit for bit.
add_compile_options(-ffp-contract=off)
if(GRANSHEAR_NATIVE)
  add_compile_options(-march=native)
endif()

find_package(OpenMP REQUIRED)
find_package(fmt REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(Boost REQUIRED)
find_package(SUNDIALS REQUIRED)
# MPI (OpenMPI from Debian): the DEM on several ranks (src/parallel, docs/mpi.md).  Without it
# the build is the same minus `mpirun granshear dem` and the MPI tests.
option(GRANSHEAR_MPI "build the domain decomposition over MPI where MPI is found" ON)
if(GRANSHEAR_MPI)
  find_package(MPI COMPONENTS CXX)
endif()

# The Python module (src/python) links the same static libraries as the CLI, so they are
# position-independent; -fno-semantic-interposition keeps the code of -fPIC as that of -fPIE
# (calls within a library stay direct and inlinable), so the CLI runs as fast as before.
# The interpreter is Debian's /usr/bin/python3 (with numpy), not the first python3 on PATH.
if(GRANSHEAR_PYTHON)
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
  add_compile_options(-fno-semantic-interposition)
  if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "the Python the module is built for")
  endif()
  set(PYBIND11_FINDPYTHON ON)
  find_package(Python COMPONENTS Interpreter Development.Module REQUIRED)
  find_package(pybind11 CONFIG REQUIRED)
endif()

# The directory where the plotting scripts live (used by the CLI to find analysis/*.py).
set(GRANSHEAR_SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR})

add_subdirectory(src)

if(GRANSHEAR_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()

if(GRANSHEAR_FUZZ)
  add_subdirectory(fuzz)
endif()

if(GRANSHEAR_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
