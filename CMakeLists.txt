cmake_minimum_required(VERSION 3.22)
project(cdhm VERSION 0.1.0 DESCRIPTION "Operator console for a cable-driven hyper-redundant manipulator"
        LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(CDHM_WERROR "Treat warnings as errors" OFF)
option(CDHM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(CDHM_BUILD_TESTS "Build the tests and benchmarks" ON)
# The sanitizer builds leave cdhm-bench out: its figures mean nothing under a sanitizer, and CI
# builds the sanitize preset on top of the default one (scripts/test.sh ci).
option(CDHM_BUILD_BENCH "Build cdhm-bench (with the tests)" ON)
option(CDHM_TSAN "Build with ThreadSanitizer (the threading tests: ctest -L threads)" OFF)
# libFuzzer targets (tests/fuzz, scripts/fuzz.sh): clang only. The libraries are instrumented with
# fuzzer-no-link (coverage, no main), the targets link the fuzzer's main; both carry ASan + UBSan.
option(CDHM_FUZZ "Build the libFuzzer targets of tests/fuzz (clang only)" OFF)

# Every executable lands in <build>/bin.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

add_compile_options(-Wall -Wextra -Wpedantic)
if(CDHM_WERROR)
  add_compile_options(-Werror)
endif()
if(CDHM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(CDHM_TSAN)
  if(CDHM_SANITIZE)
    message(FATAL_ERROR "CDHM_TSAN and CDHM_SANITIZE cannot be combined (TSan excludes ASan)")
  endif()
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()
if(CDHM_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "CDHM_FUZZ needs clang (libFuzzer), not ${CMAKE_CXX_COMPILER_ID}: "
                        "cmake --preset fuzz, or -DCMAKE_CXX_COMPILER=clang++")
  endif()
  if(CDHM_SANITIZE OR CDHM_TSAN)
    message(FATAL_ERROR "CDHM_FUZZ brings its own sanitizers: leave CDHM_SANITIZE and CDHM_TSAN off")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Qt6 6.4 REQUIRED COMPONENTS Core Gui Widgets Charts OpenGL OpenGLWidgets Test LinguistTools)
# QCanBusDevice (socketcan for real buses, virtualcan for runs without hardware): core/can, app/armsim.
find_package(Qt6 6.4 REQUIRED COMPONENTS SerialBus)
# The live monitor over the Foxglove WebSocket protocol (core/monitor): QWebSocketServer, TLS.
find_package(Qt6 6.4 REQUIRED COMPONENTS WebSockets Network)
qt_standard_project_setup()
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(mujoco REQUIRED)
# Environments (core/env): meshes read with Assimp, clearance with FCL (Debian's libassimp-dev, libfcl-dev).
find_package(assimp REQUIRED)
find_package(fcl REQUIRED)
# Debian's libmujoco-dev 2.2.2 names /usr/include/libqhull_r/ in its target without depending on the
# qhull headers; MuJoCo's public headers do not need them, so drop the path rather than install qhull.
get_target_property(_mujoco_includes mujoco::mujoco INTERFACE_INCLUDE_DIRECTORIES)
list(FILTER _mujoco_includes EXCLUDE REGEX "libqhull_r")
set_target_properties(mujoco::mujoco PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${_mujoco_includes}")

# The directory holding the shipped arm files and experiments, for tests and the CLI's defaults.
set(CDHM_RESOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/resources)

add_subdirectory(core)
if(CDHM_FUZZ)
  # Only the libraries the loaders and decoders live in, and the fuzz targets.
  add_subdirectory(tests/fuzz)
  return()
endif()
add_subdirectory(widgets)
add_subdirectory(app)

# Installed like any Linux application (issue 33): the programs to bin/, what they read to
# share/cdhm/ (found there first, beside the binaries: core/io/arm_file.cpp), the console's desktop
# entry, icon and AppStream metainfo. The translations and shaders are compiled into the programs.
include(GNUInstallDirs)
install(TARGETS cdhm cdhm-console cdhm-armsim cdhm-plot RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY resources/arms resources/environments resources/experiments DESTINATION ${CMAKE_INSTALL_DATADIR}/cdhm)
install(FILES resources/desktop/cdhm-console.desktop DESTINATION ${CMAKE_INSTALL_DATADIR}/applications)
install(FILES resources/desktop/cdhm-console.svg DESTINATION ${CMAKE_INSTALL_DATADIR}/icons/hicolor/scalable/apps)
install(FILES resources/desktop/io.github.cdhm.console.metainfo.xml DESTINATION ${CMAKE_INSTALL_DATADIR}/metainfo)
install(FILES ${PROJECT_BINARY_DIR}/app/console/cdhm_zh_CN.qm DESTINATION ${CMAKE_INSTALL_DATADIR}/cdhm/translations)
install(FILES resources/desktop/cdhm.bash-completion DESTINATION ${CMAKE_INSTALL_DATADIR}/bash-completion/completions RENAME cdhm)
# Man pages from the installed programs' --help and --version (help2man, Debian's), at install time.
find_program(CDHM_HELP2MAN help2man)  # scripts/setup.sh installs it; without it the build works, the install says so
foreach(entry "cdhm|headless tools for the cable-driven snake arm" "cdhm-console|operator console for the cable-driven snake arm"
              "cdhm-armsim|the simulated snake arm as CANopen nodes on CAN interfaces" "cdhm-plot|plot telemetry columns into a PNG")
  string(REPLACE "|" ";" entry "${entry}")
  list(GET entry 0 program)
  list(GET entry 1 name)
  install(CODE "
    if(NOT EXISTS \"${CDHM_HELP2MAN}\")
      message(FATAL_ERROR \"the man pages need help2man (sudo apt-get install help2man), then configure again\")
    endif()
    set(man \"\$ENV{DESTDIR}\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_MANDIR}/man1\")
    file(MAKE_DIRECTORY \"\${man}\")
    execute_process(COMMAND ${CMAKE_COMMAND} -E env QT_QPA_PLATFORM=offscreen
                            ${CDHM_HELP2MAN} --no-info \"--name=${name}\" --output=\${man}/${program}.1
                            \"\$ENV{DESTDIR}\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_BINDIR}/${program}\"
                    RESULT_VARIABLE rc)
    if(rc)
      message(FATAL_ERROR \"help2man ${program}: \${rc}\")
    endif()
    execute_process(COMMAND gzip -9nf \${man}/${program}.1 RESULT_VARIABLE rc)
    if(rc)
      message(FATAL_ERROR \"gzip ${program}.1: \${rc}\")
    endif()")
endforeach()
# share/doc/cdhm: the copyright file and a Debian changelog of this version (gzip -9n, as Debian
# packages have them).
install(FILES resources/desktop/copyright DESTINATION ${CMAKE_INSTALL_DOCDIR})
string(TIMESTAMP cdhm_changelog_date "%a, %d %b %Y %H:%M:%S +0000" UTC)
install(CODE "
  set(doc \"\$ENV{DESTDIR}\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_DOCDIR}\")
  file(MAKE_DIRECTORY \"\${doc}\")
  file(WRITE \"\${doc}/changelog\" \"cdhm (${PROJECT_VERSION}) unstable; urgency=medium\n\n  * Built from the project's CMake install rules (see README and docs).\n\n -- cdhm maintainers <cdhm-maintainers@example.org>  ${cdhm_changelog_date}\n\")
  execute_process(COMMAND gzip -9nf \"\${doc}/changelog\")")

# The Debian package (issue 33): cpack -G DEB in the build directory writes cdhm_<version>_amd64.deb,
# stripped, its dependencies from the binaries (dpkg-shlibdeps), with the real-time group set up
# by its postinst (resources/desktop/postinst).
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME cdhm)
set(CPACK_PACKAGE_VENDOR "cdhm")
set(CPACK_PACKAGE_CONTACT "cdhm maintainers <cdhm-maintainers@example.org>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "Operator console for a cable-driven snake arm")
set(CPACK_DEBIAN_PACKAGE_DESCRIPTION "The operator workstation of a cable-driven hyper-redundant
manipulator: the puller-follower controller and the CANopen master of its
EPOS2 drives, a 3D view with per-cable gauges and live charts, joint targets,
trajectories and live steering, and a simulated arm (cdhm-armsim on
virtualcan) for tests and demonstrations.
.
Real time: the package makes a group cdhm whose members may run the control
and CAN threads under SCHED_FIFO and lock memory
(/etc/security/limits.d/cdhm.conf). Add the operator with
'sudo adduser USER cdhm' and log in again; 'cdhm doctor' says what is still
missing.")
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "adduser")
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_STRIP_FILES ON)
set(CPACK_DEBIAN_COMPRESSION_TYPE gzip)
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA "${PROJECT_SOURCE_DIR}/resources/desktop/postinst;${PROJECT_SOURCE_DIR}/resources/desktop/postrm")
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)
include(CPack)

if(CDHM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# The libraries' link closures, for the layering test (cmake/link_closure.cmake).
include(cmake/link_closure.cmake)
cdhm_write_link_closure(${CMAKE_BINARY_DIR}/layering/link_closure.txt
  cdhm_model cdhm_hw cdhm_io cdhm_control cdhm_planning cdhm_runtime cdhm_record cdhm_experiment
  cdhm_session cdhm_calibration cdhm_widgets cdhm_console_ui)
