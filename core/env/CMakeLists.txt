# Where the arm goes (docs/environments.md).
# cdhm_env_geometry: the solids as plain data, their tessellation and convex pieces (Eigen only; the
# simulated arm builds its contact geoms from it without Qt).
add_library(cdhm_env_geometry environment.cpp)
add_library(cdhm::env_geometry ALIAS cdhm_env_geometry)
target_link_libraries(cdhm_env_geometry PUBLIC Eigen3::Eigen)
target_include_directories(cdhm_env_geometry PUBLIC ${PROJECT_SOURCE_DIR})
# cdhm_env: the environment file (Qt's JSON, meshes through Assimp), the arm's body, clearance every
# cycle with FCL, the virtual fixture. No QtGui, no MuJoCo.
add_library(cdhm_env
  environment_file.cpp
  arm_body.cpp
  hollow_distance.cpp
  clearance.cpp
  fixture.cpp
  path_clearance.cpp
)
add_library(cdhm::env ALIAS cdhm_env)
target_link_libraries(cdhm_env PUBLIC cdhm::env_geometry cdhm::model cdhm::io cdhm::planning PRIVATE assimp::assimp fcl)
