# The simulated arm on MuJoCo (the only folder that uses MuJoCo), and SimulatedArm: the seam's Arm
# on it (simulated_arm_factory.h for those that may know only the seam). No Qt.
add_library(cdhm_sim
  mjcf_builder.cpp
  mujoco_model.cpp
  arm_physics.cpp
  leadscrew_servo.cpp
  potentiometer.cpp
  arm_simulator.cpp
  simulated_arm.cpp
)
add_library(cdhm::sim ALIAS cdhm_sim)
target_link_libraries(cdhm_sim PUBLIC cdhm::model cdhm::hw cdhm::env_geometry mujoco::mujoco)
