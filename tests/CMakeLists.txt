find_package(GTest REQUIRED)
include(GoogleTest)

if(CDHM_BUILD_BENCH)
  # Before the flags below: the benchmarks measure the preset's optimised build.
  add_subdirectory(bench)
endif()

# The tests' own code (everything built in tests/ but the benchmarks) compiles at -O1 with line
# tables (-g1: a failure's stack keeps file and line), after the preset's flags, which stay on the
# libraries, the apps and cdhm-armsim the tests run: the build spends its time in code generation,
# not parsing, and CI builds two presets on a fresh machine. Measured on 2 cores:
# tests/cli/bad_input_test.cpp sanitized 44 s at -O2 -g, 35 s at -O2 -g1, 22 s at -O1 -g1; in the
# default preset 21.5 s at -O2 -g, 13.7 s at -O1 -g, 10.0 s at -O1 -g1 (tests/widgets/console_test.cpp
# 11.6, 10.1, 8.1 s).
add_compile_options(-O1 -g1)

# One precompiled header for the tests' own sources (measured: parsing is half of a test source's
# time at -O1 -g1; six of widgets_test's sources 32.0 s one by one, 16.8 s with a precompiled
# header). Only what every test target sees alike: the standard library, gtest, Eigen and QtCore
# (a header of the project in it would rebuild every test on each change of that header). The
# targets reuse the one header (REUSE_FROM), so it is built once per preset; the definitions a
# target adds (QT_WIDGETS_LIB, CDHM_BIN_DIR) appear in none of these headers, which gcc requires,
# and -Winvalid-pch under -Werror makes a header that cannot be used an error, not a slow build.
option(CDHM_TEST_PCH "The tests' sources with one precompiled header" ON)
if(CDHM_TEST_PCH)
  add_library(cdhm_test_pch OBJECT ${PROJECT_SOURCE_DIR}/tests/support/test_pch.cpp)
  target_link_libraries(cdhm_test_pch PRIVATE Qt6::Core Eigen3::Eigen GTest::gtest)
  target_precompile_headers(cdhm_test_pch PRIVATE
    <algorithm> <array> <cmath> <cstdint> <cstdio> <functional> <limits> <map> <memory> <numbers>
    <optional> <random> <set> <string> <vector>
    <gtest/gtest.h> <Eigen/Core> <Eigen/Dense>
    <QByteArray> <QDir> <QFile> <QFileInfo> <QJsonArray> <QJsonDocument> <QJsonObject> <QProcess>
    <QString> <QStringList> <QTemporaryDir>)
endif()
# A target that reuses it sees the header's libraries too: QtCore's headers and its -fPIC, which
# gcc requires to match (a test of pure C++ code links QtCore for it, and calls none of it).
function(cdhm_reuse_test_pch target)
  if(CDHM_TEST_PCH)
    target_link_libraries(${target} PRIVATE Qt6::Core Eigen3::Eigen)
    target_precompile_headers(${target} REUSE_FROM cdhm_test_pch)
  endif()
endfunction()

# A test binary per source folder of the tree, linking the real libraries.
function(cdhm_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE CDHM_RESOURCE_DIR="${CDHM_RESOURCE_DIR}"
                                             CDHM_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
  cdhm_reuse_test_pch(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 600)
endfunction()

add_subdirectory(core)
add_subdirectory(cli)

# What the sanitize preset's ctest leaves out (CMakePresets.json, testPresets "sanitize"), because
# it is real-time by nature and ASan + UBSan slow every process 2-5x on 2 cores (measured,
# docs/reliability.md); the code they run is covered under the sanitizers by deterministic tests:
# - label `can`: the end-to-end runs over virtualcan against cdhm-armsim in real time at 100 Hz
#   (tests/integration, tests/widgets/console_can_test). Instrumented, the armsim's answers miss the
#   cycle deadline and the console faults on "no feedback for 3 cycles" before the fault under
#   test. CanArm, the codec, the watchdogs and the transport run under the sanitizers in can_arm_test
#   (emulated nodes, simulated time), can_codec_test, can_emulation_test and can_transport_test.
# - label `no_sanitize`: any test added later for the same reason.
# - label `realtime`: Console.TheGuiNeverBlocksTheLoopAtFullRefresh (tests/widgets) asserts the
#   loop's p99 jitter < 1 ms while every panel refreshes, a figure of the optimised build.
# - label `soak` and, by name, the six longest simulations (each 1-6 min under the sanitizers, 20
#   min together, measured 2026-12-16 at -O2): SimCalibration.RecoversKnownSensorErrors…,
#   SimCalibration.BadDataIsRefused…, CdhmCalibrate.OnTheSimulatedArmThenFromItsPairs,
#   CalibrationWizard.CollectsOnTheSimulator…, CurvedTrajectory.MeetsTheBarFeedingInAndBackingOut,
#   SensorConsistency.NormalCurvedPathWithFeedRaisesNothing. Their code runs under the sanitizers in
#   shorter tests: the collection in SimCalibration.ACancelEndsTheCollection…, the fit in
#   calibration_test and CalibrationWizard.*, the path and feed in ControlLoop.TracesAPath… and
#   MotionSources.*, the monitor in the other SensorConsistency tests.

# The layers (architecture.md): core/ free of QtGui and QtWidgets; nothing in core/ but sim and can
# names either arm, the panels neither, the console only their factories; no library of core/ (but
# theirs) nor the panels' links MuJoCo or QtSerialBus; the rooms of core/ include downward only and
# no components of core/ include each other in a circle. And the check fails on a planted violation
# of each rule.
add_test(NAME layering.check
         COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -DLINK_CLOSURE=${CMAKE_BINARY_DIR}/layering/link_closure.txt
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/layering_check.cmake)
# No source file over 600 lines and no function over 100 in core/, widgets/ and app/ (issue 14;
# scripts/check-sizes.sh lists what is over). And the picture of the targets in
# docs/architecture.md is what the build draws (scripts/dependency-graph.sh --check, its own
# configure in build/graph).
add_test(NAME sizes.files_and_functions COMMAND ${PROJECT_SOURCE_DIR}/scripts/check-sizes.sh)
# cmake --install into an empty prefix, the programs run from there (issue 33).
add_test(NAME install.runs_from_a_fresh_prefix COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install_check.sh ${PROJECT_BINARY_DIR})
# The Debian package built, unpacked and run (issue 33); not under the sanitizers (no_sanitize: a
# package of instrumented binaries says nothing more, and cpack costs a minute there).
add_test(NAME install.the_debian_package_unpacked_runs COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/package_check.sh ${PROJECT_BINARY_DIR})
set_tests_properties(install.the_debian_package_unpacked_runs PROPERTIES LABELS no_sanitize TIMEOUT 300 RUN_SERIAL TRUE SKIP_RETURN_CODE 77)
# `cdhm sweep --engine slurm` on a one-node Slurm cluster started by the test (issue 32); not under
# the sanitizers (no_sanitize: the sweep's code runs sanitized in Sweep.* and SweepPlan.*, and the
# daemons and sbatch are Debian's).
add_test(NAME sweep.slurm_one_node_cluster COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/slurm_check.sh $<TARGET_FILE:cdhm>)
set_tests_properties(sweep.slurm_one_node_cluster PROPERTIES LABELS no_sanitize TIMEOUT 600)
add_test(NAME docs.dependency_graph_is_current COMMAND ${PROJECT_SOURCE_DIR}/scripts/dependency-graph.sh --check)
set_tests_properties(docs.dependency_graph_is_current PROPERTIES RESOURCE_LOCK cdhm_graph_build TIMEOUT 300)
add_test(NAME layering.fails_on_planted_violations
         COMMAND ${CMAKE_COMMAND} -DCHECK=${CMAKE_CURRENT_SOURCE_DIR}/layering_check.cmake
                 -DWORK=${CMAKE_CURRENT_BINARY_DIR}/layering_planted
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/layering_planted_test.cmake)
add_subdirectory(widgets)

# translations/cdhm_zh_CN.ts covers every string and has no unfinished entry (checked on a copy).
find_program(CDHM_LUPDATE lupdate HINTS /usr/lib/qt6/bin ${QT6_INSTALL_PREFIX}/bin)
if(CDHM_LUPDATE)
  add_test(NAME translations.zh_CN_complete COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/translations_check.sh ${CDHM_LUPDATE} ${PROJECT_SOURCE_DIR})
endif()
# Not built under the sanitizers: the sanitize preset's ctest leaves every test of these out (labels
# `can` and `soak`, above), and CI builds that preset from scratch.
if(NOT CDHM_SANITIZE)
  add_subdirectory(integration)
  add_subdirectory(soak)
endif()
