# The run driver: a DEM run into a directory with its measurement (observer), checkpoints and
# summary; used by `granshear dem` and the Python module.  I/O lives here, not in the physics.
add_library(granshear_driver STATIC observer.cpp dem_run.cpp snapshot_frame.cpp
                                     snapshot_writers.cpp)
target_include_directories(granshear_driver PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(granshear_driver PUBLIC granshear_fields granshear_kinetic granshear_dem
                                              granshear_core nlohmann_json::nlohmann_json fmt::fmt)
target_compile_definitions(granshear_driver PRIVATE GRANSHEAR_VERSION="${PROJECT_VERSION}")
