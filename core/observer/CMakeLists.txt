# The state observer (issue 30, design/observer.md): fused angles, tensions, the external
# generalized force, contacts and cable faults. Eigen + std, and core/env for the known solids.
add_library(cdhm_observer
  observer.cpp
  observer_isolation.cpp
)
add_library(cdhm::observer ALIAS cdhm_observer)
target_link_libraries(cdhm_observer PUBLIC cdhm::model PRIVATE cdhm::env)
