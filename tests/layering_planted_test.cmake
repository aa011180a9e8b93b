# The layering check fails on a planted violation of each of its rules, and passes the same tree
# without them (so that it is the violation it fails on, not the planting):
#   cmake -DCHECK=<tests/layering_check.cmake> -DWORK=<scratch dir> -P layering_planted_test.cmake
cmake_minimum_required(VERSION 3.22)
if(NOT CHECK OR NOT WORK)
  message(FATAL_ERROR "layering_planted_test: -DCHECK=<layering_check.cmake> -DWORK=<dir> are needed")
endif()
file(REMOVE_RECURSE ${WORK})

# A tree that keeps the rules: the seam, the factories included by the console alone, rooms that
# include downward, clean closures.
file(WRITE ${WORK}/tree/core/hw/arm.h "#pragma once\n")
file(WRITE ${WORK}/tree/core/model/bus_map.h "#pragma once\n")
file(WRITE ${WORK}/tree/core/runtime/control_loop.cpp "#include \"core/hw/arm.h\"\n")
file(WRITE ${WORK}/tree/core/record/recorder.h "#include \"core/runtime/control_loop.h\"\n")
file(WRITE ${WORK}/tree/core/experiment/experiment_runner.cpp "#include \"core/record/recorder.h\"\n#include \"core/hw/arm.h\"\n")
file(WRITE ${WORK}/tree/core/session/session.cpp "#include \"core/record/recorder.h\"\n")
file(WRITE ${WORK}/tree/core/io/arm_file.h "#include \"core/model/bus_map.h\"\n")
file(WRITE ${WORK}/tree/core/sim/simulated_arm.cpp "#include \"core/sim/simulated_arm_factory.h\"\n")
file(WRITE ${WORK}/tree/widgets/panel.cpp "#include <QWidget>\n#include \"core/hw/arm.h\"\n#include \"core/session/session.h\"\n")
file(WRITE ${WORK}/tree/app/console/main.cpp "#include \"core/can/can_arm_factory.h\"\n#include \"core/sim/simulated_arm_factory.h\"\n")
set(clean_closure "")
foreach(lib cdhm_model cdhm_hw cdhm_io cdhm_control cdhm_planning cdhm_runtime cdhm_record cdhm_experiment
            cdhm_session cdhm_calibration)
  string(APPEND clean_closure "${lib}: cdhm_hw;Qt6::Core\n")
endforeach()
string(APPEND clean_closure "cdhm_widgets: cdhm_runtime;cdhm_hw;Qt6::Widgets\ncdhm_console_ui: cdhm_widgets;mujoco::mujoco;Qt6::SerialBus\n")
file(WRITE ${WORK}/clean.txt "${clean_closure}")

function(run_check tree closure out_result out_text)
  execute_process(COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${tree} -DLINK_CLOSURE=${closure} -P ${CHECK}
                  RESULT_VARIABLE result OUTPUT_VARIABLE out ERROR_VARIABLE err)
  set(${out_result} ${result} PARENT_SCOPE)
  set(${out_text} "${out}${err}" PARENT_SCOPE)
endfunction()

run_check(${WORK}/tree ${WORK}/clean.txt result text)
if(NOT result EQUAL 0)
  message(FATAL_ERROR "the check fails a tree that keeps the rules:\n${text}")
endif()

# Each planted violation alone: where, what, and the text the check must name in its failure (a
# closure case replaces that library's line of the clean closures; its links separated by commas;
# "A+B" plants two files, A with the first content and B with the second).
set(cases
  "core/runtime/planted.cpp|#include \"core/can/can_bus.h\"|core/runtime/planted.cpp: #include \"core/can/can_bus.h\""
  "widgets/planted.cpp|#include \"core/sim/arm_physics.h\"|widgets/planted.cpp: #include \"core/sim/arm_physics.h\""
  "app/console/planted.cpp|#include \"core/can/can_arm.h\"|app/console/planted.cpp: #include \"core/can/can_arm.h\""
  "widgets/planted_bus.cpp|#include <QCanBus>|widgets/planted_bus.cpp: #include <QCanBus>"
  "core/model/planted.cpp|#include <QWidget>|core/model/planted.cpp: #include <QWidget>"
  "closure|cdhm_widgets: cdhm_runtime,cdhm_sim,mujoco::mujoco|cdhm_widgets links mujoco::mujoco"
  "closure|cdhm_runtime: cdhm_hw,cdhm_can_bus,Qt6::SerialBus|cdhm_runtime links Qt6::SerialBus"
  "core/experiment/planted.cpp|#include \"core/sim/simulated_arm_factory.h\"|core/experiment/planted.cpp: #include \"core/sim/simulated_arm_factory.h\""
  "core/calibration/planted.cpp|#include \"core/sim/simulated_arm.h\"|core/calibration/planted.cpp: #include \"core/sim/simulated_arm.h\""
  "widgets/planted_factory.cpp|#include \"core/sim/simulated_arm_factory.h\"|widgets/planted_factory.cpp: #include \"core/sim/simulated_arm_factory.h\""
  "core/io/planted.h|#include \"core/can/bus_map.h\"|core/io/planted.h: #include \"core/can/bus_map.h\""
  "core/runtime/planted.cpp|#include \"core/record/recorder.h\"|core/runtime/planted.cpp: #include \"core/record/recorder.h\" (core/runtime is below core/record"
  "core/record/planted.cpp|#include \"core/experiment/experiment.h\"|core/record/planted.cpp: #include \"core/experiment/experiment.h\" (core/record is below core/experiment"
  "core/experiment/planted.cpp|#include \"core/session/session.h\"|core/experiment/planted.cpp: #include \"core/session/session.h\" (core/experiment is below core/session"
  "core/io/planted.cpp|#include \"core/runtime/control_loop.h\"|core/io/planted.cpp: #include \"core/runtime/control_loop.h\" (core/io is below core/runtime"
  "core/record/planted_a.h+core/record/planted_a.cpp+core/record/planted_b.cpp|#include \"core/runtime/control_loop.h\"+#include \"core/record/planted_b.h\"+#include \"core/record/planted_a.h\"|circle: core/record/planted_a -> core/record/planted_b -> core/record/planted_a"
  "closure|cdhm_experiment: cdhm_record,cdhm_sim,mujoco::mujoco|cdhm_experiment links mujoco::mujoco"
  "closure|cdhm_io: cdhm_model,cdhm_can_codec,Qt6::SerialBus|cdhm_io links Qt6::SerialBus")
set(index 0)
foreach(c ${cases})
  string(REPLACE "|" ";" parts "${c}")
  list(GET parts 0 where)
  list(GET parts 1 content)
  list(GET parts 2 expect)
  math(EXPR index "${index} + 1")
  set(tree ${WORK}/case${index})
  file(COPY ${WORK}/tree/ DESTINATION ${tree})
  set(closure ${WORK}/clean.txt)
  if(where STREQUAL "closure")
    set(closure ${WORK}/case${index}.txt)
    file(READ ${WORK}/clean.txt clean)
    string(REGEX MATCH "^[a-z_]+" lib "${content}")
    string(REPLACE "," ";" line "${content}")  # the library's links, as the closure file lists them
    string(REGEX REPLACE "${lib}: [^\n]*\n" "${line}\n" planted "${clean}")
    file(WRITE ${closure} "${planted}")
  else()
    string(REPLACE "+" ";" files "${where}")
    string(REPLACE "+" ";" contents "${content}")
    foreach(f ${files})
      list(POP_FRONT contents text)
      file(WRITE ${tree}/${f} "${text}\n")
    endforeach()
  endif()
  run_check(${tree} ${closure} result text)
  if(result EQUAL 0)
    message(FATAL_ERROR "planted violation ${index} (${where}: ${content}) passed the check:\n${text}")
  endif()
  string(FIND "${text}" "${expect}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "planted violation ${index} failed the check without naming \"${expect}\":\n${text}")
  endif()
  message(STATUS "planted violation ${index} refused: ${expect}")
endforeach()
file(REMOVE_RECURSE ${WORK})
