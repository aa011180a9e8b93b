# The console's panels (Qt Widgets, OpenGL, Charts). Each only shows snapshots and asks for
# commands through signals; none calls the controller.
add_library(cdhm_widgets
  arm_scene.cpp
  arm_view_widget.cpp
  cable_gauge_widget.cpp
  live_chart_widget.cpp
  nice_axis.cpp
  number_text.cpp
  bounded_spin_box.cpp
  joint_target_panel.cpp
  controller_panel.cpp
  operation_panel.cpp
  event_log_widget.cpp
  observer_indicator.cpp
  step_readout_widget.cpp
  connection_dialog.cpp
  trajectory_panel.cpp
  steering_keys.cpp
  gamepad_input.cpp
  steering_panel.cpp
  replay_bar.cpp
  calibration_wizard.cpp
  calibration_wizard_source.cpp
  calibration_wizard_sensors.cpp
  calibration_wizard_save.cpp
  sensor_consistency_widget.cpp
  tip_camera_renderer.cpp
  tip_camera_widget.cpp
  camera_feed.cpp
)
add_library(cdhm::widgets ALIAS cdhm_widgets)
target_link_libraries(cdhm_widgets PUBLIC cdhm::session cdhm::runtime Qt6::Widgets Qt6::OpenGL Qt6::OpenGLWidgets Qt6::Charts)
# Gamepads for steering (gamepad_input.h): SDL2's game-controller API, Debian's libsdl2.
find_package(SDL2 REQUIRED)
target_link_libraries(cdhm_widgets PRIVATE SDL2::SDL2)
# The calibration wizard: the fit, and a collection (the console's on the simulator) off the GUI
# thread. Neither MuJoCo nor QtSerialBus: the console hands the panels what needs them (the layering
# test checks).
find_package(Qt6 6.4 REQUIRED COMPONENTS Concurrent)
target_link_libraries(cdhm_widgets PUBLIC cdhm::calibration Qt6::Concurrent)
# A real tip camera (camera_feed.h): Qt Multimedia, its GStreamer backend on Debian.
find_package(Qt6 6.4 REQUIRED COMPONENTS Multimedia)
target_link_libraries(cdhm_widgets PUBLIC Qt6::Multimedia)
qt_add_resources(cdhm_widgets shaders PREFIX "/" BASE ${PROJECT_SOURCE_DIR}/resources
  FILES ${PROJECT_SOURCE_DIR}/resources/shaders/arm.vert ${PROJECT_SOURCE_DIR}/resources/shaders/arm.frag
        ${PROJECT_SOURCE_DIR}/resources/shaders/camera.vert ${PROJECT_SOURCE_DIR}/resources/shaders/camera.frag)
