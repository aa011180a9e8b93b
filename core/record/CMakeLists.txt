# The recordings (docs/recording.md, docs/mcap.md): the recorder (a sink of the loop's cycle
# records), telemetry.csv, the recording directory and its MCAP file, their readers and the one
# that picks between them, convert, replay and the console's replay source. On the loop's library;
# no MuJoCo, no QtSerialBus.
add_library(cdhm_record
  telemetry.cpp
  recorder.cpp
  recording.cpp
  csv_recording_reader.cpp
  recording_loader.cpp
  mcap_recording.cpp
  mcap_recording_reader.cpp
  mcap_convert.cpp
  replay.cpp
  replay_source.cpp
)
add_library(cdhm::record ALIAS cdhm_record)
target_link_libraries(cdhm_record PUBLIC cdhm::runtime cdhm::control cdhm::io Qt6::Core)
