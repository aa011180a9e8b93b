# The live, read-only monitor (monitor.h, docs/monitor.md): the console's snapshots over the
# Foxglove WebSocket protocol on a thread of its own. QtCore, QtNetwork, QtWebSockets; the recording's
# topics and schemas from cdhm::record.
add_library(cdhm_monitor
  monitor.cpp
  monitor_worker.cpp
)
add_library(cdhm::monitor ALIAS cdhm_monitor)
target_link_libraries(cdhm_monitor PUBLIC cdhm::record Qt6::Core Qt6::Network Qt6::WebSockets)
