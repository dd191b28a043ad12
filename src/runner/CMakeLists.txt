# The stage runner shared by `reproduce` and `sweep` (process spawning, hashes of the inputs,
# stage.json / manifest.json, SIGINT), the sweep's plan (spec, axes, points) and its Slurm
# scripts.  Machinery only: no physics.
add_library(granshear_runner STATIC process.cpp stage_runner.cpp sweep_plan.cpp slurm.cpp)
target_include_directories(granshear_runner PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(granshear_runner PUBLIC granshear_core nlohmann_json::nlohmann_json tomlplusplus::tomlplusplus fmt::fmt)
target_compile_definitions(granshear_runner PRIVATE GRANSHEAR_VERSION="${PROJECT_VERSION}")
