# Widget and console tests, offscreen (one QApplication in qt_test_main.cpp).
add_executable(widgets_test
  cable_gauge_widget_test.cpp
  arm_view_widget_test.cpp
  live_chart_widget_test.cpp
  nice_axis_test.cpp
  number_text_test.cpp
  panels_test.cpp
  console_test.cpp
  console_stop_test.cpp
  console_steer_test.cpp
  console_environment_test.cpp
  console_observer_test.cpp
  connection_dialog_test.cpp
  demo_test.cpp
  trajectory_panel_test.cpp
  replay_test.cpp
  calibration_wizard_test.cpp
  tip_camera_test.cpp
  monitor_control_test.cpp
  step_readout_test.cpp
  ${PROJECT_SOURCE_DIR}/tests/support/qt_test_main.cpp)
find_package(SDL2 REQUIRED)  # the virtual gamepad of console_steer_test.cpp
target_link_libraries(widgets_test PRIVATE cdhm::console_ui cdhm::widgets cdhm::plot_chart GTest::gtest Qt6::Test SDL2::SDL2)
target_include_directories(widgets_test PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(widgets_test PRIVATE CDHM_RESOURCE_DIR="${CDHM_RESOURCE_DIR}")
cdhm_reuse_test_pch(widgets_test)
gtest_discover_tests(widgets_test DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 300
                     TEST_FILTER "-*OnDisplay*:*NeverBlocks*")

# The loop-timing test runs alone: other tests in parallel would measure the machine, not the GUI.
add_test(NAME Console.TheGuiNeverBlocksTheLoopAtFullRefresh
         COMMAND widgets_test --gtest_filter=Console.TheGuiNeverBlocksTheLoopAtFullRefresh)
set_tests_properties(Console.TheGuiNeverBlocksTheLoopAtFullRefresh PROPERTIES RUN_SERIAL TRUE TIMEOUT 120 LABELS realtime)

# The OpenGL rendering test needs a display: run it under xvfb-run with the xcb platform.
find_program(XVFB_RUN xvfb-run)
if(XVFB_RUN)
  add_test(NAME widgets.gl_renders_under_xvfb
           COMMAND ${XVFB_RUN} -a -s "-screen 0 1920x1080x24" $<TARGET_FILE:widgets_test> --gtest_filter=*OnDisplay*)
  set_tests_properties(widgets.gl_renders_under_xvfb PROPERTIES ENVIRONMENT "QT_QPA_PLATFORM=xcb;CDHM_REQUIRE_GL=1" TIMEOUT 300)
  if(CDHM_SANITIZE)
    # Under xvfb-run the process loads Mesa's llvmpipe driver and libdbus, which keep a few
    # allocations to exit (1144 bytes, their stacks in the unloaded driver: "<unknown module>", no
    # frame of ours; measured in the sanitize stage). Leak checking is off for this one test only;
    # ASan's other checks and UBSan stay on, and every other test is leak-checked.
    set_tests_properties(widgets.gl_renders_under_xvfb PROPERTIES
                         ENVIRONMENT "QT_QPA_PLATFORM=xcb;CDHM_REQUIRE_GL=1;ASAN_OPTIONS=detect_leaks=0")
  endif()
endif()

# The console on a CAN arm: cdhm-armsim over virtualcan (and cdhm-console --can as a process). Like
# the integration tests: one virtualcan user at a time (RESOURCE_LOCK), both CI cores. Label `can`:
# not built under the sanitizers, whose ctest leaves it out (tests/CMakeLists.txt).
if(NOT CDHM_SANITIZE)
  find_package(Qt6 6.4 REQUIRED COMPONENTS Network)
  add_executable(console_can_test
    console_can_test.cpp
    console_fault_test.cpp
    ${PROJECT_SOURCE_DIR}/tests/support/qt_test_main.cpp)
  target_link_libraries(console_can_test PRIVATE cdhm::console_ui cdhm::widgets Qt6::Network GTest::gtest Qt6::Test)
  target_include_directories(console_can_test PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(console_can_test PRIVATE CDHM_RESOURCE_DIR="${CDHM_RESOURCE_DIR}"
                                                      CDHM_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
  add_dependencies(console_can_test cdhm-console cdhm-armsim)
  cdhm_reuse_test_pch(console_can_test)
  gtest_discover_tests(console_can_test DISCOVERY_TIMEOUT 30
                       PROPERTIES TIMEOUT 180 RESOURCE_LOCK cdhm_virtualcan PROCESSORS 2 LABELS can)
endif()

# The "Sensors" panel (sensor-consistency residuals) on its own, offscreen.
add_executable(sensor_consistency_widget_test
  sensor_consistency_widget_test.cpp
  ${PROJECT_SOURCE_DIR}/tests/support/qt_test_main.cpp)
target_link_libraries(sensor_consistency_widget_test PRIVATE cdhm::widgets GTest::gtest Qt6::Test)
target_include_directories(sensor_consistency_widget_test PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(sensor_consistency_widget_test PRIVATE CDHM_RESOURCE_DIR="${CDHM_RESOURCE_DIR}")
cdhm_reuse_test_pch(sensor_consistency_widget_test)
gtest_discover_tests(sensor_consistency_widget_test DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 120)
