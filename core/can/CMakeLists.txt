# The pure CANopen frame codec: frames in, values or reasons out. C++ standard library only (no Qt,
# no I/O), so that the console, the simulated arm and the tests share one implementation.
add_library(cdhm_can_codec
  frame.cpp
  cob_id.cpp
  nmt.cpp
  heartbeat.cpp
  sdo.cpp
  sdo_abort.cpp
  emcy.cpp
  drive_pdo.cpp
  sensor_pdo.cpp
  cia402.cpp
  epos2_config.cpp
  candump.cpp
  bus_load.cpp
)
add_library(cdhm::can_codec ALIAS cdhm_can_codec)
target_include_directories(cdhm_can_codec PUBLIC ${PROJECT_SOURCE_DIR})
# Plain C++: nothing for Qt's code generators to do.
set_target_properties(cdhm_can_codec PROPERTIES AUTOMOC OFF AUTOUIC OFF AUTORCC OFF)
