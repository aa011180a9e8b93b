# File formats read and written by the program (JSON via Qt's QJsonDocument). QtCore only.
add_library(cdhm_io
  json_reader.cpp
  arm_file.cpp
  calibration_file.cpp
  path_file.cpp
  urdf.cpp
  mcap_writer.cpp
  mcap_reader.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/build_version.cpp
)
add_library(cdhm::io ALIAS cdhm_io)
# The build's version (build_version.h), written at every build, rewritten only when it changes.
find_package(Git QUIET)
add_custom_target(cdhm_build_version
  COMMAND ${CMAKE_COMMAND} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/build_version.cpp -DVERSION=${PROJECT_VERSION}
          -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -P ${PROJECT_SOURCE_DIR}/cmake/build_version.cmake
  BYPRODUCTS ${CMAKE_CURRENT_BINARY_DIR}/build_version.cpp
  COMMENT "Build version" VERBATIM)
add_dependencies(cdhm_io cdhm_build_version)
target_link_libraries(cdhm_io PUBLIC cdhm::model Qt6::Core)
target_compile_definitions(cdhm_io PRIVATE CDHM_RESOURCE_DIR="${CDHM_RESOURCE_DIR}")
# A path on its own as JSON (path_file.h) is a planning::PathSpec.
target_link_libraries(cdhm_io PUBLIC cdhm::planning)
# MCAP (mcap.h): chunks compressed with zstd (Debian's libzstd), CRC32 from zlib.
find_package(PkgConfig REQUIRED)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)
find_package(ZLIB REQUIRED)
target_link_libraries(cdhm_io PRIVATE PkgConfig::ZSTD ZLIB::ZLIB)
