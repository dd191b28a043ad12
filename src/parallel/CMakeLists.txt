if(NOT MPI_CXX_FOUND)
  return()
endif()
# The DEM over MPI ranks (docs/mpi.md): built only where MPI is found (GRANSHEAR_MPI).
add_library(granshear_parallel STATIC mpi_transport.cpp ranks.cpp)
target_include_directories(granshear_parallel PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(granshear_parallel PUBLIC granshear_dem MPI::MPI_CXX)
target_compile_definitions(granshear_parallel PUBLIC GRANSHEAR_HAVE_MPI=1)
