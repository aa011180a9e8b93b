# The loop and its record on the simulated arm (the tests may know SimulatedArm itself).
cdhm_add_test(runtime_test SOURCES experiment_test.cpp experiment_runner_test.cpp experiment_bars_test.cpp path_execution_test.cpp steer_run_test.cpp environment_run_test.cpp pacer_test.cpp control_cycle_test.cpp control_loop_test.cpp motion_sources_test.cpp recorder_test.cpp mcap_recording_test.cpp replay_test.cpp LIBS cdhm::runtime cdhm::experiment_runner cdhm::sim)
add_dependencies(runtime_test cdhm)
# The threading tests under ThreadSanitizer (the tsan preset: ctest --preset tsan runs label
# `threads` only): the newest-value box and the command queue between threads, the real-time
# ControlLoop thread, the recorder's writer thread.
if(CDHM_TSAN)
  add_test(NAME tsan.runtime_threads
           COMMAND runtime_test --gtest_filter=LatestValueBox.*:SpscQueue.*:ControlLoop.*:Recorder.*)
  set_tests_properties(tsan.runtime_threads PROPERTIES LABELS threads TIMEOUT 900)
endif()
