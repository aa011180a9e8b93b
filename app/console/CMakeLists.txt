qt_add_executable(cdhm-console
  main.cpp
  main_window.cpp
  demo.cpp
)
target_link_libraries(cdhm-console PRIVATE cdhm::widgets cdhm::runtime cdhm::io Qt6::Widgets)
