# Curved paths, tip following, feed profiles and a path's execution cycle by cycle: Eigen + std only
# (architecture.md: layers).
add_library(cdhm_planning
  feed_profile.cpp
  leader_path.cpp
  live_steering.cpp
  tip_motion.cpp
  path.cpp
  path_check.cpp
  path_execution.cpp
  path_csv.cpp
  path_presets.cpp
  path_spec.cpp
  target_sequence.cpp
  tip_following_planner.cpp
)
add_library(cdhm::planning ALIAS cdhm_planning)
target_link_libraries(cdhm_planning PUBLIC cdhm::model)
