# The sensor fit, the calibration file (with the arm file's calibration_file), and the collection
# on the simulated arm (docs/calibration.md).
cdhm_add_test(calibration_test
  SOURCES
    sensor_fit_test.cpp
    arm_calibration_test.cpp
    calibration_file_test.cpp
    sim_calibration_test.cpp
  LIBS cdhm::calibration_sim cdhm::sim)
