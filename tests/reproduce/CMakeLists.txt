# `granshear reproduce` (issue 7): the --quick pipeline builds a complete report (default suite,
# about 40 s on 2 cores); the full default pipeline is a `validate` test (about 15 minutes).
granshear_add_test(test_reproduce SOURCES test_reproduce.cpp LIBS granshear_core)
granshear_add_test(test_reproduce_full SOURCES test_reproduce_full.cpp LIBS granshear_core LABEL validate)
