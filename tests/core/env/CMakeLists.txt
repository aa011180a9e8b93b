cdhm_add_test(env_test
  SOURCES
    environment_file_test.cpp
    clearance_test.cpp
    fixture_test.cpp
  LIBS cdhm::env cdhm::io)
