# The Python module's tests (pytest, Debian's python3-pytest), one CTest test per file so that
# ctest runs them in parallel; they import the module built into build/<preset>/python and run
# the granshear binary where they compare with the CLI.
if(NOT TARGET granshear_python)
  return()
endif()
# The kinetic library's values from C++, compared with the module's (test_kinetic.py).
add_executable(kinetic_reference kinetic_reference.cpp)
target_include_directories(kinetic_reference PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(kinetic_reference PRIVATE granshear_kinetic)
file(GLOB _py_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.py)
foreach(t ${_py_tests})
  get_filename_component(_name ${t} NAME_WE)
  add_test(NAME python.${_name}
           COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${t})
  set_tests_properties(python.${_name} PROPERTIES
    LABELS unit
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;GRANSHEAR_BINARY=$<TARGET_FILE:granshear>;GRANSHEAR_SOURCE_DIR=${PROJECT_SOURCE_DIR};GRANSHEAR_BUILD_DIR=${CMAKE_BINARY_DIR};GRANSHEAR_KINETIC_REFERENCE=$<TARGET_FILE:kinetic_reference>;OMP_NUM_THREADS=1")
endforeach()
