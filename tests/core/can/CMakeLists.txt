cdhm_add_test(can_codec_test
  SOURCES
    codec_test.cpp
    pdo_test.cpp
    cia402_test.cpp
    sdo_test.cpp
    epos2_config_test.cpp
    candump_test.cpp
    bus_load_test.cpp
    fuzz_test.cpp
  LIBS cdhm::can_codec
)
# The bus map and its layout on interfaces, and the emulated nodes behind cdhm-armsim (pure C++).
cdhm_add_test(can_emulation_test
  SOURCES bus_map_test.cpp emulated_drive_test.cpp node_set_test.cpp
  LIBS cdhm::can_emulation
)
# CanArm against emulated nodes in process (loopback transport, simulated time), and the property
# test of the setpoints it sends.
cdhm_add_test(can_arm_test SOURCES can_arm_test.cpp LIBS cdhm::can_arm cdhm::runtime cdhm::armsim_plant)
# The same against the EPOS2's ways: transient states, 0x6007, limits and margin, the feed's homing.
cdhm_add_test(can_arm_epos2_test SOURCES can_arm_epos2_test.cpp LIBS cdhm::can_arm cdhm::runtime cdhm::armsim_plant)
cdhm_add_test(can_arm_tension_test SOURCES can_arm_tension_test.cpp LIBS cdhm::can_arm cdhm::runtime cdhm::armsim_plant)
# And in Interpolated Position Mode: the lead of the drives' buffers, their underflow.
cdhm_add_test(can_arm_ipm_test SOURCES can_arm_ipm_test.cpp LIBS cdhm::can_arm cdhm::runtime cdhm::armsim_plant)
# The transport on QtSerialBus with fake devices, the plugins' messages, the CAN log (Qt main).
add_executable(can_transport_test can_transport_test.cpp ${PROJECT_SOURCE_DIR}/tests/support/qt_core_test_main.cpp)
target_link_libraries(can_transport_test PRIVATE cdhm::can_bus GTest::gtest)
target_include_directories(can_transport_test PRIVATE ${PROJECT_SOURCE_DIR})
gtest_discover_tests(can_transport_test DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 120)
