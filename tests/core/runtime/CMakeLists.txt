cdhm_add_test(runtime_test SOURCES experiment_test.cpp experiment_runner_test.cpp experiment_bars_test.cpp path_execution_test.cpp control_cycle_test.cpp control_loop_test.cpp motion_sources_test.cpp recorder_test.cpp replay_test.cpp LIBS cdhm::runtime)
# CanArm against emulated nodes in process (loopback transport, simulated time), and the property
# test of the setpoints it sends.
cdhm_add_test(can_arm_test SOURCES can_arm_test.cpp LIBS cdhm::runtime cdhm::armsim_plant)
add_dependencies(runtime_test cdhm)
# The sensor-model consistency monitor on the simulated arm in lockstep (docs/sensor-consistency.md).
cdhm_add_test(sensor_consistency_test SOURCES sensor_consistency_test.cpp LIBS cdhm::runtime)
# The threading tests under ThreadSanitizer (the tsan preset: ctest --preset tsan runs label
# `threads` only): the newest-value box and the command queue between threads, the real-time
# ControlLoop thread, the recorder's writer thread.
if(CDHM_TSAN)
  add_test(NAME tsan.runtime_threads
           COMMAND runtime_test --gtest_filter=LatestValueBox.*:SpscQueue.*:ControlLoop.*:Recorder.*)
  set_tests_properties(tsan.runtime_threads PROPERTIES LABELS threads TIMEOUT 900)
endif()
