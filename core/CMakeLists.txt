# core/ never links QtWidgets or QtGui: the layering test (tests/layering_check.cmake) fails if it does.
add_subdirectory(model)
add_subdirectory(io)
add_subdirectory(sim)
add_subdirectory(can)
add_subdirectory(control)
add_subdirectory(runtime)
add_subdirectory(planning)
add_subdirectory(calibration)
