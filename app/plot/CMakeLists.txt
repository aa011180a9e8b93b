# cdhm-plot: renders columns of a telemetry CSV, or of an MCAP recording's messages, to a PNG with Qt Charts (offscreen, raster).
qt_add_executable(cdhm-plot main.cpp mcap_columns.cpp)
# An MCAP recording's messages (docs/mcap.md): the reader of core/io, isMcapFile of core/runtime.
target_link_libraries(cdhm-plot PRIVATE Qt6::Widgets Qt6::Charts cdhm::io cdhm::record)
target_include_directories(cdhm-plot PRIVATE ${PROJECT_SOURCE_DIR})
