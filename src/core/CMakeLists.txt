add_library(granshear_core STATIC config.cpp io.cpp)
target_include_directories(granshear_core PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(granshear_core PUBLIC tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json fmt::fmt)
