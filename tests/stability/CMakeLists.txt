granshear_add_test(test_stability
  SOURCES test_homogeneous_cooling.cpp test_uniform_shear.cpp test_periodic_hydro.cpp
          test_time_integration.cpp test_couette.cpp
  LIBS granshear_stability granshear_hydro granshear_steady granshear_kinetic granshear_core)
