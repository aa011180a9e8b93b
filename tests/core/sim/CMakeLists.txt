cdhm_add_test(sim_test SOURCES mjcf_builder_test.cpp arm_physics_test.cpp arm_simulator_test.cpp LIBS cdhm::sim cdhm::io)
