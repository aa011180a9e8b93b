# The system check of `cdhm doctor` and the console's Help → System check (system_check.h).
add_library(cdhm_doctor STATIC system_check.cpp)
add_library(cdhm::doctor ALIAS cdhm_doctor)
target_include_directories(cdhm_doctor PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(cdhm_doctor PUBLIC cdhm::io cdhm::hw cdhm::can_codec Qt6::Core PRIVATE Qt6::SerialBus)
