# The experiments on the simulated arm: the files, the runner, the paper's bars, paths, steering and
# environment runs (lockstep, seeded).
cdhm_add_test(experiment_test SOURCES experiment_test.cpp experiment_runner_test.cpp experiment_bars_test.cpp path_execution_test.cpp steer_run_test.cpp environment_run_test.cpp arm_family_test.cpp sweep_test.cpp LIBS cdhm::experiment cdhm::sim)
add_dependencies(experiment_test cdhm)
