cdhm_add_test(planning_test
  SOURCES
    feed_profile_test.cpp
    leader_path_test.cpp
    live_steering_test.cpp
    tip_motion_test.cpp
    path_check_test.cpp
    path_csv_test.cpp
    path_presets_test.cpp
    path_test.cpp
    tip_following_planner_test.cpp
  LIBS cdhm::planning cdhm::io)
