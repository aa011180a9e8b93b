# The control loop and its record: the control cycle on the seam (core/hw), the paced loop and its
# thread, snapshots, the session a front end holds, the recorder, recordings and their replay,
# telemetry and experiment files. It knows no arm: a session gets one from a factory. QtCore for
# JSON and files; no MuJoCo, no QtSerialBus (the layering test checks both).
add_library(cdhm_runtime
  control_cycle.cpp
  experiment.cpp
  telemetry.cpp
  arm_snapshot.cpp
  control_loop.cpp
  cycle_record.cpp
  pacer.cpp
  session.cpp
  steer_source.cpp
  recorder.cpp
  recording.cpp
  mcap_recording.cpp
  mcap_recording_reader.cpp
  mcap_convert.cpp
  replay.cpp
  replay_source.cpp
)
add_library(cdhm::runtime ALIAS cdhm_runtime)
target_link_libraries(cdhm_runtime PUBLIC cdhm::hw cdhm::control cdhm::io cdhm::planning cdhm::env Qt6::Core)
target_compile_definitions(cdhm_runtime PRIVATE CDHM_PROGRAM_VERSION="${PROJECT_VERSION}")

# The experiment runner (`cdhm run`): an experiment paced cycle by cycle on any arm, and on the
# simulated one through its factory. A target of its own so that the loop's library, and the panels
# on it, do not link MuJoCo.
add_library(cdhm_experiment_runner
  experiment_runner.cpp
  steer_run.cpp
  clearance_run.cpp
)
add_library(cdhm::experiment_runner ALIAS cdhm_experiment_runner)
target_link_libraries(cdhm_experiment_runner PUBLIC cdhm::runtime cdhm::sim)
