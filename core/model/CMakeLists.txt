add_library(cdhm_model
  arm_model.cpp
  kinematics.cpp
  tip_jacobian.cpp
  tip_camera.cpp
  motor_current.cpp
  bus_map.cpp
  bus_load.cpp
  feasibility.cpp
)
add_library(cdhm::model ALIAS cdhm_model)
target_include_directories(cdhm_model PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(cdhm_model PUBLIC Eigen3::Eigen)
