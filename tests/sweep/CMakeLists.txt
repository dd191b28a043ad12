# The stage runner (src/runner/) and `granshear sweep` (issue 18).
granshear_add_test(test_stage_runner SOURCES test_stage_runner.cpp LIBS granshear_runner)
