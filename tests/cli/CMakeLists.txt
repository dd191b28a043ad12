granshear_add_test(test_bad_input SOURCES test_bad_input.cpp LIBS granshear_core)
granshear_add_test(test_resume SOURCES test_resume.cpp LIBS granshear_core)
