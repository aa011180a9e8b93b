cdhm_add_test(io_test SOURCES arm_file_test.cpp json_reader_test.cpp path_file_test.cpp urdf_test.cpp mcap_test.cpp LIBS cdhm::io)
