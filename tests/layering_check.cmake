# The layers of architecture.md, checked on the sources and on the build's link closures:
#   cmake -DSOURCE_DIR=<tree> -DLINK_CLOSURE=<build>/layering/link_closure.txt -P layering_check.cmake
# Fails, naming every file and line (or library and link) at fault, when
#  1. anything under core/ includes a QtGui/QtWidgets header or links a GUI module;
#  2. anything under core/ but core/sim and core/can includes a header of either (the loop, the
#     recordings, the experiments, the calibration, the arm file's reader know an arm only through
#     core/hw/arm.h; the program hands in the arms: the bus map is the arm file's data,
#     core/model/bus_map.h); widgets/ include any header of either; app/console includes anything
#     of either but the seam's factories (core/can/can_arm_factory.h, core/sim/simulated_arm_factory.h);
#  3. widgets/ include a QtSerialBus or MuJoCo header;
#  4. a library of core/ (but core/sim's and core/can's) or the panels' (cdhm_widgets) links MuJoCo
#     or QtSerialBus, directly or through another library (LINK_CLOSURE, written by
#     cmake/link_closure.cmake);
#  5. a room of core/ includes one above it: the lower rooms (model, hw, io, control, observer
#     (issue 30's, beside the controllers), planning, env) none of runtime, record, experiment,
#     session, calibration, monitor; core/runtime (the
#     loop alone) none of record, experiment, session; core/record none of experiment, session;
#     core/experiment not session;
#  6. components of core/ (a header and its source) include each other in a circle, directly or
#     through others (tests/include_cycles.py).
# tests/layering_planted_test.cmake plants one violation of each kind and shows that each fails.
cmake_minimum_required(VERSION 3.22)
if(NOT SOURCE_DIR OR NOT LINK_CLOSURE)
  message(FATAL_ERROR "layering_check: -DSOURCE_DIR=<tree> -DLINK_CLOSURE=<file> are both needed")
endif()
set(bad "")
set(checked 0)

# Every line of FILES matching `regex` (and not EXCEPT) as "file: text (WHY)" appended to `bad`.
function(_find_lines regex)
  cmake_parse_arguments(ARG "" "EXCEPT;WHY" "FILES" ${ARGN})
  set(found "")
  foreach(f ${ARG_FILES})
    file(STRINGS ${f} lines REGEX "${regex}")
    foreach(l ${lines})
      if(ARG_EXCEPT AND l MATCHES "${ARG_EXCEPT}")
        continue()
      endif()
      file(RELATIVE_PATH rel ${SOURCE_DIR} ${f})
      string(STRIP "${l}" l)
      if(ARG_WHY)
        string(APPEND l " (${ARG_WHY})")
      endif()
      list(APPEND found "${rel}: ${l}")
    endforeach()
  endforeach()
  set(bad ${bad} ${found} PARENT_SCOPE)
endfunction()

# 1. core/ is free of QtGui and QtWidgets.
file(GLOB_RECURSE core_sources ${SOURCE_DIR}/core/*.h ${SOURCE_DIR}/core/*.cpp)
_find_lines("#include *<(QtWidgets|QtGui|QtOpenGL|QtCharts|QWidget|QMainWindow|QPainter|QImage|QColor|QOpenGL)"
            FILES ${core_sources})
file(GLOB_RECURSE core_cmakes ${SOURCE_DIR}/core/CMakeLists.txt)
_find_lines("Qt6?::(Widgets|Gui|OpenGL|OpenGLWidgets|Charts)" FILES ${core_cmakes})
list(LENGTH core_sources n)
math(EXPR checked "${checked} + ${n}")

# 2. Nothing in core/ but core/sim and core/can names either; the panels neither; the console only
#    through the seam's factories.
set(arm_include "#include *[\"<]core/(can|sim)/")
set(arm_free_sources ${core_sources})
list(FILTER arm_free_sources EXCLUDE REGEX "/core/(sim|can)/")
_find_lines("${arm_include}" FILES ${arm_free_sources}
            WHY "core/ knows an arm only through core/hw/arm.h: the program hands it in")
file(GLOB_RECURSE widget_sources ${SOURCE_DIR}/widgets/*.h ${SOURCE_DIR}/widgets/*.cpp)
_find_lines("${arm_include}" FILES ${widget_sources}
            WHY "the panels know an arm only through the session and core/hw/arm.h")
file(GLOB_RECURSE console_sources ${SOURCE_DIR}/app/console/*.h ${SOURCE_DIR}/app/console/*.cpp)
_find_lines("${arm_include}" FILES ${console_sources}
            EXCEPT "#include *[\"<]core/(can/can_arm_factory|sim/simulated_arm_factory)\\.h[\">]"
            WHY "only core/hw/arm.h and the factories")
list(LENGTH widget_sources n)
math(EXPR checked "${checked} + ${n}")
list(LENGTH console_sources n)
math(EXPR checked "${checked} + ${n}")

# 3. The panels include neither QtSerialBus nor MuJoCo.
_find_lines("#include *<(QCan|QtSerialBus|QModbus|mujoco)" FILES ${widget_sources})

# 4. No library of core/ but core/sim's and core/can's, nor the panels', links MuJoCo or QtSerialBus.
set(arm_free cdhm_model cdhm_hw cdhm_io cdhm_control cdhm_planning cdhm_runtime cdhm_record
             cdhm_experiment cdhm_session cdhm_calibration cdhm_widgets)
if(NOT EXISTS ${LINK_CLOSURE})
  list(APPEND bad "${LINK_CLOSURE}: missing (configure the build: cmake/link_closure.cmake writes it)")
else()
  file(STRINGS ${LINK_CLOSURE} closures)
  set(found_libraries "")
  foreach(line ${closures})
    if(NOT line MATCHES "^([A-Za-z0-9_:]+): (.*)$")
      continue()
    endif()
    set(lib ${CMAKE_MATCH_1})
    set(links "${CMAKE_MATCH_2}")
    list(APPEND found_libraries ${lib})
    if(lib IN_LIST arm_free)
      foreach(link ${links})
        if(link MATCHES "^(mujoco::mujoco|mujoco|Qt6::SerialBus|Qt::SerialBus)$")
          list(APPEND bad "${lib} links ${link} (${LINK_CLOSURE})")
        endif()
      endforeach()
    endif()
  endforeach()
  foreach(lib ${arm_free})
    if(NOT lib IN_LIST found_libraries)
      list(APPEND bad "${LINK_CLOSURE}: no line for ${lib}")
    endif()
  endforeach()
endif()

# 5. The rooms of core/ include only downward: `room` none of the rooms after it.
function(_check_room room)
  file(GLOB_RECURSE sources ${SOURCE_DIR}/core/${room}/*.h ${SOURCE_DIR}/core/${room}/*.cpp)
  foreach(above ${ARGN})
    _find_lines("#include *[\"<]core/${above}/" FILES ${sources}
                WHY "core/${room} is below core/${above}: architecture.md, layers")
  endforeach()
  set(bad ${bad} PARENT_SCOPE)
endfunction()
set(upper_rooms runtime record experiment session calibration monitor)
foreach(room model hw io control observer planning env)
  _check_room(${room} ${upper_rooms})
endforeach()
_check_room(runtime record experiment session calibration monitor)
_check_room(record experiment session calibration monitor)
_check_room(experiment session monitor)

# 6. No circle among the components of core/.
find_program(PYTHON3 python3 REQUIRED)
execute_process(COMMAND ${PYTHON3} ${CMAKE_CURRENT_LIST_DIR}/include_cycles.py ${SOURCE_DIR}
                RESULT_VARIABLE cycles_result OUTPUT_VARIABLE cycles ERROR_QUIET)
if(NOT cycles_result EQUAL 0)
  list(APPEND bad "tests/include_cycles.py failed (${cycles_result})")
endif()
string(REGEX MATCHALL "circle: [^\n]*" circles "${cycles}")
list(APPEND bad ${circles})

if(bad)
  list(JOIN bad "\n  " text)
  message(FATAL_ERROR "layering violated (architecture.md, layers):\n  ${text}")
endif()
message(STATUS "layering holds: ${checked} sources checked, no circle in core/, no library of core/ (but sim's and can's) nor the panels' links MuJoCo or QtSerialBus")
