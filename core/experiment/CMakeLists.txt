# The experiments (experiments.md): experiment files, the runner (`cdhm run`: an experiment paced
# cycle by cycle on any arm; the simulated one is handed in by the program as a factory), the
# summary figures, steering and clearance runs. On the loop's and the recordings' libraries; no
# MuJoCo, no QtSerialBus.
add_library(cdhm_experiment
  experiment.cpp
  summary.cpp
  experiment_runner.cpp
  steer_run.cpp
  clearance_run.cpp
  observer_run.cpp
  sweep.cpp
  sweep_results.cpp
)
add_library(cdhm::experiment ALIAS cdhm_experiment)
target_link_libraries(cdhm_experiment PUBLIC cdhm::record cdhm::runtime cdhm::io cdhm::planning cdhm::env Qt6::Core)
