# The control loop alone (architecture.md): the control cycle on the seam (core/hw), the one pacer,
# the paced loop and its thread, the cycle's one record and the sinks it goes to, snapshots, the
# motion sources. It knows no arm (a session gets one from a factory) and no recording (a sink).
# QtCore for JSON and files; no MuJoCo, no QtSerialBus (the layering test checks both).
add_library(cdhm_runtime
  control_cycle.cpp
  arm_snapshot.cpp
  control_loop.cpp
  cycle_record.cpp
  pacer.cpp
  steer_source.cpp
)
add_library(cdhm::runtime ALIAS cdhm_runtime)
target_link_libraries(cdhm_runtime PUBLIC cdhm::hw cdhm::control cdhm::observer cdhm::io cdhm::planning cdhm::env Qt6::Core)
