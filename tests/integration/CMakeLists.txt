# End to end over Qt's virtualcan: cdhm-armsim as a separate process, the console side (CanArm on
# QtCanTransport) in the test, in real time. Each test hosts its bus on a port of its own; they run
# one at a time (RESOURCE_LOCK) and claim both CI cores (PROCESSORS 2) so that the real-time loops
# are not starved by parallel builds of other tests.
find_package(Qt6 6.4 REQUIRED COMPONENTS Network)
add_executable(can_integration_test
  can_integration_test.cpp
  can_fault_test.cpp
  recording_can_test.cpp
  can_tension_test.cpp
  ${PROJECT_SOURCE_DIR}/tests/support/qt_core_test_main.cpp
)
target_link_libraries(can_integration_test PRIVATE cdhm::runtime cdhm::experiment cdhm::session cdhm::can_arm cdhm::sim cdhm::can_emulation Qt6::Network Qt6::Test GTest::gtest)
target_include_directories(can_integration_test PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(can_integration_test PRIVATE CDHM_RESOURCE_DIR="${CDHM_RESOURCE_DIR}"
                                                        CDHM_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
add_dependencies(can_integration_test cdhm cdhm-armsim cdhm_fake_socketcan)
cdhm_reuse_test_pch(can_integration_test)

# canplayer (can-utils) on a kernel without SocketCAN: a preloaded shim fakes the kernel's socket
# calls only (tests/support/fake_socketcan.c), never sanitized (canplayer is not).
enable_language(C)
add_library(cdhm_fake_socketcan MODULE ${PROJECT_SOURCE_DIR}/tests/support/fake_socketcan.c)
set_target_properties(cdhm_fake_socketcan PROPERTIES C_STANDARD 11 AUTOMOC OFF AUTOUIC OFF AUTORCC OFF)
target_compile_options(cdhm_fake_socketcan PRIVATE -fno-sanitize=all)
target_link_options(cdhm_fake_socketcan PRIVATE -fno-sanitize=all)
target_link_libraries(cdhm_fake_socketcan PRIVATE ${CMAKE_DL_LIBS})
target_compile_definitions(can_integration_test PRIVATE CDHM_FAKE_SOCKETCAN="$<TARGET_FILE:cdhm_fake_socketcan>")
gtest_discover_tests(can_integration_test DISCOVERY_TIMEOUT 30
                     PROPERTIES TIMEOUT 120 RESOURCE_LOCK cdhm_virtualcan PROCESSORS 2 LABELS can)
