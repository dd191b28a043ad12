granshear_add_test(test_fields SOURCES test_coarse_graining.cpp test_contacts_blocks.cpp
                   test_equilibrium_pressure.cpp test_momentum_balance.cpp
                   LIBS granshear_fields granshear_dem granshear_kinetic granshear_core)
