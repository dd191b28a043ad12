add_library(granshear_core STATIC config.cpp io.cpp)
target_include_directories(granshear_core PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(granshear_core PUBLIC tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json fmt::fmt)

# The paper's numbers, one source for C++ and Python: data/paper_values.json becomes the
# header <core/paper_values.hpp> (namespace gs::paper) at configure time; analysis/ reads the
# JSON file itself.  Editing the JSON reconfigures.
set(_paper_json ${PROJECT_SOURCE_DIR}/data/paper_values.json)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${_paper_json})
file(READ ${_paper_json} _paper)
string(JSON _paper_n LENGTH "${_paper}" values)
math(EXPR _paper_last "${_paper_n} - 1")
set(GRANSHEAR_PAPER_VALUES "")
foreach(_i RANGE ${_paper_last})
  string(JSON _name MEMBER "${_paper}" values ${_i})
  string(JSON _value GET "${_paper}" values ${_name} value)
  string(JSON _source GET "${_paper}" values ${_name} source)
  string(JSON _units GET "${_paper}" values ${_name} units)
  if(_units STREQUAL "")
    set(_units "dimensionless")
  endif()
  string(APPEND GRANSHEAR_PAPER_VALUES
         "// ${_source} [${_units}]\ninline constexpr double ${_name} = ${_value};\n")
endforeach()
configure_file(paper_values.hpp.in ${CMAKE_BINARY_DIR}/generated/core/paper_values.hpp @ONLY)
target_include_directories(granshear_core PUBLIC ${CMAKE_BINARY_DIR}/generated)
