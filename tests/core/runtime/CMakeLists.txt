cdhm_add_test(runtime_test SOURCES experiment_test.cpp experiment_runner_test.cpp experiment_bars_test.cpp path_execution_test.cpp control_cycle_test.cpp control_loop_test.cpp recorder_test.cpp replay_test.cpp LIBS cdhm::runtime)
# CanArm against emulated nodes in process (loopback transport, simulated time), and the property
# test of the setpoints it sends.
cdhm_add_test(can_arm_test SOURCES can_arm_test.cpp LIBS cdhm::runtime cdhm::armsim_plant)
add_dependencies(runtime_test cdhm)
