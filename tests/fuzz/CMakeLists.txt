# libFuzzer targets (CDHM_FUZZ, the `fuzz` preset; scripts/fuzz.sh builds and runs them on copies
# of tests/fuzz/corpus/<target>/). The libraries are built with -fsanitize=fuzzer-no-link,address,
# undefined (top-level CMakeLists.txt); each target links libFuzzer's main with
# -fsanitize=fuzzer,address,undefined. Binaries: <build>/bin/fuzz_<target>.
function(cdhm_add_fuzzer name)
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE ${ARGN})
  target_include_directories(fuzz_${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(fuzz_${name} PRIVATE CDHM_RESOURCE_DIR="${CDHM_RESOURCE_DIR}")
  target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  set_target_properties(fuzz_${name} PROPERTIES AUTOMOC OFF AUTOUIC OFF AUTORCC OFF)
endfunction()

# Every CAN frame decoder (NMT, SYNC, heartbeat, EMCY, drive and sensor PDOs, SDO incl. responses
# against a request) and the candump log line parser: core/can.
cdhm_add_fuzzer(can_frame cdhm::can_codec)
cdhm_add_fuzzer(candump cdhm::can_codec)
# The file loaders: arm file and calibration file (core/io), experiment (core/experiment), path
# CSV (core/planning).
cdhm_add_fuzzer(arm_file cdhm::io)
cdhm_add_fuzzer(calibration_file cdhm::io)
# The experiments' library names neither MuJoCo's simulated arm nor the CAN transport.
cdhm_add_fuzzer(experiment cdhm::experiment)
cdhm_add_fuzzer(path_csv cdhm::planning)
# The environment file (core/env): its loader, tessellation and the physics' wall pieces.
cdhm_add_fuzzer(environment cdhm::env)

# MCAP (core/io) and the recording read from it (core/record: no MuJoCo, no QtSerialBus).
cdhm_add_fuzzer(mcap cdhm::record)

# What the fuzz build preset builds: the targets and only the libraries they link.
add_custom_target(cdhm_fuzzers DEPENDS fuzz_can_frame fuzz_candump fuzz_arm_file
                                       fuzz_calibration_file fuzz_experiment fuzz_path_csv fuzz_environment fuzz_mcap)
