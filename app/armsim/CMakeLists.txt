# cdhm-armsim: the simulated arm (core/sim) behind emulated CANopen nodes (core/can/emulation) on a
# real or virtual CAN bus. The plant adapter is a library so that tests run the same arm in process.
add_library(cdhm_armsim_plant simulator_plant.cpp)
add_library(cdhm::armsim_plant ALIAS cdhm_armsim_plant)
target_link_libraries(cdhm_armsim_plant PUBLIC cdhm::sim cdhm::can_emulation)
target_include_directories(cdhm_armsim_plant PUBLIC ${PROJECT_SOURCE_DIR})

qt_add_executable(cdhm-armsim main.cpp)
target_link_libraries(cdhm-armsim PRIVATE cdhm::armsim_plant cdhm::can_bus cdhm::io cdhm::env Qt6::Core)
