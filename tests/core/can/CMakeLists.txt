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
