# The domain decomposition under a real mpirun, 1-4 ranks (oversubscribed on two cores: the
# OpenMP threads and MPI wait passively, else the spinning ranks starve each other, 5 s -> minutes).
if(NOT TARGET granshear_parallel)
  return()
endif()
add_executable(mpi_bits mpi_bits.cpp)
target_include_directories(mpi_bits PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(mpi_bits PRIVATE granshear_parallel)
foreach(np 1 2 3 4)
  add_test(NAME MpiBits.Ranks${np}
           COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} ${np} --oversubscribe
                   --bind-to none $<TARGET_FILE:mpi_bits>)
  set_tests_properties(MpiBits.Ranks${np} PROPERTIES LABELS "unit;mpi" TIMEOUT 600
    ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMP_WAIT_POLICY=passive;OMPI_MCA_mpi_yield_when_idle=1")
endforeach()
# `mpirun granshear dem`: the files of one process, refusals, SIGTERM and resume on other ranks.
granshear_add_test(test_mpirun_dem SOURCES test_mpirun_dem.cpp LIBS nlohmann_json::nlohmann_json LABEL mpi)
