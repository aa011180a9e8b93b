# cdhm-plot: renders columns of a telemetry CSV to a PNG with Qt Charts (offscreen, raster).
qt_add_executable(cdhm-plot main.cpp)
target_link_libraries(cdhm-plot PRIVATE Qt6::Widgets Qt6::Charts)
