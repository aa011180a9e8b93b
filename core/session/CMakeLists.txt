# The session a front end holds (the console, tests): one arm from a factory, its control cycle,
# loop and thread, the recording, the environment; snapshots turned into Qt signals. QtCore only.
add_library(cdhm_session
  session.cpp
)
add_library(cdhm::session ALIAS cdhm_session)
target_link_libraries(cdhm_session PUBLIC cdhm::record cdhm::runtime Qt6::Core)
