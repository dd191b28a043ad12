add_library(granshear_hydro STATIC
  hydro_system.cpp
  time_integrators.cpp
  polynomial_fit.cpp
  initial_profile.cpp
  hydro_solver.cpp)
target_link_libraries(granshear_hydro
  PUBLIC granshear_kinetic granshear_core
  PRIVATE Eigen3::Eigen SUNDIALS::cvode SUNDIALS::nvecserial SUNDIALS::sunmatrixband
          SUNDIALS::sunlinsolband)
