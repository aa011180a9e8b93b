cdhm_add_test(control_test SOURCES cable_controller_test.cpp step_analysis_test.cpp LIBS cdhm::control cdhm::io)
