find_package(Threads REQUIRED)
# The control loop and everything around it: the Arm seam and both arms (SimulatedArm on core/sim,
# hence MuJoCo; CanArm on core/can's bus, hence QtSerialBus), the operating states, experiments,
# telemetry, recording and replay. QtCore for JSON and files. (Issue 14 moves the arms out.)
add_library(cdhm_runtime
  arm.cpp
  simulated_arm.cpp
  control_cycle.cpp
  experiment.cpp
  telemetry.cpp
  experiment_runner.cpp
  arm_snapshot.cpp
  control_loop.cpp
  session.cpp
  recorder.cpp
  recording.cpp
  replay.cpp
  replay_source.cpp
  path_execution.cpp
  sensor_consistency.cpp
)
add_library(cdhm::runtime ALIAS cdhm_runtime)
target_link_libraries(cdhm_runtime PUBLIC cdhm::control cdhm::sim cdhm::io cdhm::planning Qt6::Core Threads::Threads)
target_compile_definitions(cdhm_runtime PRIVATE CDHM_PROGRAM_VERSION="${PROJECT_VERSION}")
# The Arm over CAN (CanArm): the CANopen master of the drives and sensor boards on cdhm::can_bus.
target_sources(cdhm_runtime PRIVATE can_arm.cpp can_arm_connect.cpp)
target_link_libraries(cdhm_runtime PUBLIC cdhm::can_bus)
