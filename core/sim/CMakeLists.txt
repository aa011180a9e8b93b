# The simulated arm on MuJoCo (the only folder that uses MuJoCo). No Qt.
add_library(cdhm_sim
  mjcf_builder.cpp
  mujoco_model.cpp
  arm_physics.cpp
  leadscrew_servo.cpp
  potentiometer.cpp
  arm_simulator.cpp
)
add_library(cdhm::sim ALIAS cdhm_sim)
target_link_libraries(cdhm_sim PUBLIC cdhm::model mujoco::mujoco)
