# The console's window, demo and languages as a library, so that tests drive the real MainWindow.
add_library(cdhm_console_ui STATIC main_window.cpp main_window_menus.cpp estop_key.cpp demo.cpp language.cpp arm_connection.cpp replay_mode.cpp
            monitor_control.cpp)
add_library(cdhm::console_ui ALIAS cdhm_console_ui)
target_include_directories(cdhm_console_ui PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# The console composes: the panels, the session and its recordings, and both arms through their
# factories (the calibration wizard's collection on the simulator too).
target_link_libraries(cdhm_console_ui PUBLIC cdhm::widgets cdhm::session cdhm::record cdhm::sim cdhm::can_arm
                      cdhm::calibration_sim cdhm::io cdhm::monitor cdhm::doctor Qt6::Widgets)

# Translations: every user-visible string of the console, its panels and the session.
# `cmake --build … --target update_translations` rewrites the .ts files in the source tree (by
# hand only, never in CI); the build compiles them into the resources under /i18n.
file(GLOB cdhm_translated_sources
  ${PROJECT_SOURCE_DIR}/widgets/*.cpp ${PROJECT_SOURCE_DIR}/widgets/*.h
  ${PROJECT_SOURCE_DIR}/app/console/*.cpp ${PROJECT_SOURCE_DIR}/app/console/*.h
  ${PROJECT_SOURCE_DIR}/core/session/session.cpp ${PROJECT_SOURCE_DIR}/core/session/session.h
  ${PROJECT_SOURCE_DIR}/core/monitor/monitor_worker.cpp)
qt_add_translations(cdhm_console_ui
  TS_FILES ${PROJECT_SOURCE_DIR}/translations/cdhm_zh_CN.ts
  SOURCES ${cdhm_translated_sources}
  INCLUDE_DIRECTORIES ${PROJECT_SOURCE_DIR}
  RESOURCE_PREFIX /i18n)

qt_add_executable(cdhm-console main.cpp)
target_link_libraries(cdhm-console PRIVATE cdhm::console_ui)
