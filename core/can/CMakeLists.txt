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
  interface_spec.cpp
)
add_library(cdhm::can_codec ALIAS cdhm_can_codec)
target_include_directories(cdhm_can_codec PUBLIC ${PROJECT_SOURCE_DIR})
# The bus map is the arm file's data (core/model/bus_map.h): plain C++ too.
target_link_libraries(cdhm_can_codec PUBLIC cdhm::model)
# Plain C++: nothing for Qt's code generators to do.
set_target_properties(cdhm_can_codec PROPERTIES AUTOMOC OFF AUTOUIC OFF AUTORCC OFF)

# Emulated CANopen nodes (EPOS2-like drives, sensor boards), the node set of a bus map with fault
# injection, and an in-process loopback transport: the far side of the bus for cdhm-armsim and the
# tests. Pure C++ like the codec: frames in, frames out, the caller's clock.
add_library(cdhm_can_emulation
  emulation/emulated_drive.cpp
  emulation/emulated_drive_objects.cpp
  emulation/emulated_drive_homing.cpp
  emulation/emulated_drive_ipm.cpp
  emulation/emulated_sensor_board.cpp
  emulation/node_set.cpp
  emulation/loopback_transport.cpp
)
add_library(cdhm::can_emulation ALIAS cdhm_can_emulation)
target_link_libraries(cdhm_can_emulation PUBLIC cdhm::can_codec)
set_target_properties(cdhm_can_emulation PROPERTIES AUTOMOC OFF AUTOUIC OFF AUTORCC OFF)


# The transport on QtSerialBus: several QCanBusDevice at once in an I/O thread of their own,
# connect timeouts, bus events, counters, the candump log. QtCore + QtSerialBus only.
add_library(cdhm_can_bus
  can_bus.cpp
  can_log.cpp
  can_transport.cpp
  connect_errors.cpp
  virtual_bus_host.cpp
)
add_library(cdhm::can_bus ALIAS cdhm_can_bus)
# QtNetwork (a dependency of QtSerialBus anyway): TCP_NODELAY on virtualcan's sockets, the relay.
find_package(Qt6 6.4 REQUIRED COMPONENTS Network)
target_link_libraries(cdhm_can_bus PUBLIC cdhm::can_codec cdhm::hw Qt6::Core Qt6::SerialBus Qt6::Network)

# The Arm over CAN (CanArm, can_arm.h): the CANopen master of the drives and sensor boards on the
# bus above; the cycle (can_arm.cpp) and the setup (can_arm_connect.cpp). can_arm_factory.h is what
# the console and the loop's side may include of it.
add_library(cdhm_can_arm
  can_arm.cpp
  can_arm_connect.cpp
  can_arm_homing.cpp
  can_arm_ipm.cpp
)
add_library(cdhm::can_arm ALIAS cdhm_can_arm)
target_link_libraries(cdhm_can_arm PUBLIC cdhm::can_bus cdhm::hw cdhm::model)
