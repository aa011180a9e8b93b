# The loop on the simulated arm (the tests may know SimulatedArm itself): the pacer, the control
# cycle and its operator actions, the loop's thread, the motion sources.
cdhm_add_test(runtime_test SOURCES pacer_test.cpp control_cycle_test.cpp control_loop_test.cpp motion_sources_test.cpp LIBS cdhm::runtime cdhm::sim)
# The threading tests under ThreadSanitizer (the tsan preset: ctest --preset tsan runs label
# `threads` only): the newest-value box and the command queue between threads, the real-time
# ControlLoop thread.
if(CDHM_TSAN)
  add_test(NAME tsan.runtime_threads
           COMMAND runtime_test --gtest_filter=LatestValueBox.*:SpscQueue.*:ControlLoop.*)
  set_tests_properties(tsan.runtime_threads PROPERTIES LABELS threads TIMEOUT 900)
endif()
