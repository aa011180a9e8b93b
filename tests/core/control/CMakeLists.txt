cdhm_add_test(control_test SOURCES cable_controller_test.cpp step_analysis_test.cpp sensor_consistency_gravity_test.cpp LIBS cdhm::control cdhm::io)
# The sensor-model consistency monitor on the simulated arm in lockstep (docs/sensor-consistency.md).
cdhm_add_test(sensor_consistency_test SOURCES sensor_consistency_test.cpp LIBS cdhm::runtime cdhm::experiment cdhm::sim)
