# Control laws (Eigen + std only, reusable in firmware): docs/control.md.
add_library(cdhm_control
  cable_controller.cpp
  step_analysis.cpp
)
add_library(cdhm::control ALIAS cdhm_control)
target_link_libraries(cdhm_control PUBLIC cdhm::model)
