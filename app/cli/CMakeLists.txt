qt_add_executable(cdhm
  main.cpp
  cli_common.cpp
  kinematics_command.cpp
  run_command.cpp
  sim_check_command.cpp
  record_command.cpp
  calibrate_command.cpp
  replay_command.cpp
  convert_command.cpp
  export_urdf_command.cpp
  doctor_command.cpp
  can_map_command.cpp
  sweep_command.cpp
  sweep_dir.cpp
  sweep_slurm.cpp
)
target_link_libraries(cdhm PRIVATE cdhm::calibration_sim cdhm::experiment cdhm::record cdhm::sim cdhm::can_arm cdhm::runtime cdhm::io cdhm::model cdhm::doctor Qt6::Core)
