add_library(granshear_collide STATIC binary_collision.cpp)
    target_include_directories(granshear_collide PUBLIC ${PROJECT_SOURCE_DIR} / src)
        target_link_libraries(granshear_collide PUBLIC granshear_dem granshear_core)
