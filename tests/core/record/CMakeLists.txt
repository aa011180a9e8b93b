# The recordings: the recorder's thread and files, CSV and MCAP recordings read back, replay.
cdhm_add_test(record_test SOURCES recorder_test.cpp mcap_recording_test.cpp replay_test.cpp LIBS cdhm::record cdhm::experiment cdhm::sim)
add_dependencies(record_test cdhm)
# The recorder's writer thread under ThreadSanitizer (label `threads`, the tsan preset).
if(CDHM_TSAN)
  add_test(NAME tsan.record_threads COMMAND record_test --gtest_filter=Recorder.*)
  set_tests_properties(tsan.record_threads PROPERTIES LABELS threads TIMEOUT 900)
endif()
