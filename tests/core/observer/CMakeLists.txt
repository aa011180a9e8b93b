# The state observer (core/observer, issue 30): its kinematics, and on the simulated arm its
# estimates, contacts and cable faults (docs/observer.md).
cdhm_add_test(observer_test SOURCES observer_kinematics_test.cpp observer_sim_test.cpp
              LIBS cdhm::observer cdhm::runtime cdhm::experiment cdhm::sim cdhm::io)
