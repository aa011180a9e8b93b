# The console's window and demo as a library, so that tests drive the real MainWindow.
add_library(cdhm_console_ui STATIC main_window.cpp demo.cpp)
add_library(cdhm::console_ui ALIAS cdhm_console_ui)
target_include_directories(cdhm_console_ui PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cdhm_console_ui PUBLIC cdhm::widgets cdhm::runtime cdhm::io Qt6::Widgets)

qt_add_executable(cdhm-console main.cpp)
target_link_libraries(cdhm-console PRIVATE cdhm::console_ui)
