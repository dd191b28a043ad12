add_library(granshear_dem STATIC params.cpp boundary.cpp neighbor_list.cpp engine.cpp
            sweep_engine.cpp lazy_engine.cpp simulation.cpp checkpoint.cpp decomposed.cpp)
target_include_directories(granshear_dem PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(granshear_dem PUBLIC granshear_core OpenMP::OpenMP_CXX fmt::fmt)
