# cdhm-plot: renders columns of a telemetry CSV, or of an MCAP recording's messages, to a PNG with Qt Charts (offscreen, raster).
# The chart (round axes: widgets/nice_axis.h) as a library, so that a test reads its axes.
add_library(cdhm_plot_chart STATIC plot_chart.cpp)
add_library(cdhm::plot_chart ALIAS cdhm_plot_chart)
target_include_directories(cdhm_plot_chart PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR})
target_link_libraries(cdhm_plot_chart PUBLIC Qt6::Widgets Qt6::Charts cdhm::widgets)
qt_add_executable(cdhm-plot main.cpp mcap_columns.cpp)
# An MCAP recording's messages (docs/mcap.md): the reader of core/io, isMcapFile of core/record.
target_link_libraries(cdhm-plot PRIVATE cdhm::plot_chart cdhm::io cdhm::record)
target_include_directories(cdhm-plot PRIVATE ${PROJECT_SOURCE_DIR})
