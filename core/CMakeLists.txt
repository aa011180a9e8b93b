# core/ never links QtWidgets or QtGui: the layering test (tests/layering_check.cmake) fails if it does.
add_subdirectory(model)
add_subdirectory(io)
add_subdirectory(sim)
