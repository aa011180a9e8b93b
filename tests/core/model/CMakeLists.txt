cdhm_add_test(model_test SOURCES kinematics_test.cpp arm_model_test.cpp tip_jacobian_test.cpp tip_camera_test.cpp feasibility_test.cpp LIBS cdhm::model cdhm::io)
