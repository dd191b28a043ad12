# Checks of the theory against the DEM and the validate tier (issue 15).
granshear_add_test(test_early_cooling SOURCES test_early_cooling.cpp
                   LIBS granshear_dem granshear_kinetic granshear_core)
