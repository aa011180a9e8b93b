find_package(GTest REQUIRED)
include(GoogleTest)

# A test binary per source folder of the tree, linking the real libraries.
function(cdhm_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE CDHM_RESOURCE_DIR="${CDHM_RESOURCE_DIR}"
                                             CDHM_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 600)
endfunction()

add_subdirectory(core)
add_subdirectory(cli)
add_subdirectory(bench)

# core/ stays free of QtGui and QtWidgets (architecture.md: layers).
add_test(NAME layering.core_has_no_gui
         COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/layering_check.cmake)
add_subdirectory(widgets)

# translations/cdhm_zh_CN.ts covers every string and has no unfinished entry (checked on a copy).
find_program(CDHM_LUPDATE lupdate HINTS /usr/lib/qt6/bin ${QT6_INSTALL_PREFIX}/bin)
if(CDHM_LUPDATE)
  add_test(NAME translations.zh_CN_complete COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/translations_check.sh ${CDHM_LUPDATE} ${PROJECT_SOURCE_DIR})
endif()
add_subdirectory(integration)
