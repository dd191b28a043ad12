# Each physics/library module is a directory with its own CMakeLists.txt defining a
# static library granshear_<module>. The order matters only for dependencies: core first.
set(GRANSHEAR_MODULES core dem kinetic steady hydro fields collide driver setup runner reproduce stability audit rheology parallel)
# Developers may leave modules out of a build directory (work in progress elsewhere).
set(GRANSHEAR_SKIP_MODULES "" CACHE STRING "modules (and their tests, cli/cmd_<m>.cpp) to leave out")
foreach(m ${GRANSHEAR_MODULES})
  if(m IN_LIST GRANSHEAR_SKIP_MODULES)
    continue()
  endif()
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${m}/CMakeLists.txt)
    add_subdirectory(${m})
  endif()
endforeach()

# The one binary: every cli/*.cpp is compiled into it. A subcommand registers itself
# (cli/registry.hpp), so adding a command means adding one file.  The commands are an object
# library (every object linked, so that every registration is kept) shared with the tests of the
# in-process configuration check (tests/sweep).
file(GLOB GRANSHEAR_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
list(FILTER GRANSHEAR_CLI_SOURCES EXCLUDE REGEX "/cli/main\\.cpp$")
foreach(m ${GRANSHEAR_SKIP_MODULES})
  list(FILTER GRANSHEAR_CLI_SOURCES EXCLUDE REGEX "cmd_${m}\\.cpp$")
endforeach()
set(_libs)
foreach(m ${GRANSHEAR_MODULES})
  if(TARGET granshear_${m})
    list(APPEND _libs granshear_${m})
  endif()
endforeach()
add_library(granshear_cli OBJECT ${GRANSHEAR_CLI_SOURCES})
target_include_directories(granshear_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(granshear_cli PUBLIC ${_libs} CLI11::CLI11 fmt::fmt OpenMP::OpenMP_CXX)
target_compile_definitions(granshear_cli PRIVATE GRANSHEAR_SOURCE_DIR="${GRANSHEAR_SOURCE_DIR}"
                                                 GRANSHEAR_VERSION="${PROJECT_VERSION}")
# The commands parse options and call the libraries: no hot loop is in them, and -O3's code
# generation of CLI11's and fmt's templates was most of their compile time (cmd_sweep.cpp 14.7 s
# at -O3, 10.5 s at -O1).  -O1 in optimised builds (after the configuration's flags, so it wins);
# the numbers are the same (no fast-math, -ffp-contract=off: IEEE operations in the same order).
if(CMAKE_BUILD_TYPE STREQUAL "Release")
  target_compile_options(granshear_cli PRIVATE -O1)
endif()
add_executable(granshear cli/main.cpp)
target_link_libraries(granshear PRIVATE granshear_cli)
target_compile_definitions(granshear PRIVATE GRANSHEAR_VERSION="${PROJECT_VERSION}")

# The Python module `granshear` (pybind11): build/<preset>/python/granshear*.so; it needs every
# library it binds (a build that leaves modules out, such as the fuzzing one, has no module).
# Not in the asan preset: a sanitized module would need the sanitizer runtime preloaded into
# Python.
set(_py_needs granshear_setup granshear_driver granshear_fields granshear_kinetic
              granshear_steady granshear_hydro granshear_dem granshear_core)
set(_py_ok ${GRANSHEAR_PYTHON})
foreach(t ${_py_needs})
  if(NOT TARGET ${t})
    set(_py_ok OFF)
  endif()
endforeach()
if(_py_ok)
  add_subdirectory(python)
endif()
