# Sensor calibration (docs/calibration.md): the least-squares fit of each potentiometer's ADC
# mapping with outlier rejection and refusals, the arm's calibration file (its format is core/io's),
# the pairs CSV. QtCore (files, dates) + Eigen only.
add_library(cdhm_calibration
  sensor_fit.cpp
  arm_calibration.cpp
  pairs_csv.cpp
)
add_library(cdhm::calibration ALIAS cdhm_calibration)
target_link_libraries(cdhm_calibration PUBLIC cdhm::model cdhm::io Qt6::Core)

# Collecting pairs on the simulated arm (ControlCycle on the arm a factory makes; the program hands
# in the simulated arm's): a target of its own so that the fit does not pull in the control loop.
add_library(cdhm_calibration_sim
  sim_collection.cpp
)
add_library(cdhm::calibration_sim ALIAS cdhm_calibration_sim)
target_link_libraries(cdhm_calibration_sim PUBLIC cdhm::calibration cdhm::runtime)
