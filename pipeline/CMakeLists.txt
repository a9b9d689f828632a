# xxHash (Debian's libxxhash-dev): the digests that tell a file touched by
# a workflow from one changed (output_root.cc).
find_path(XXHASH_INCLUDE_DIR xxhash.h REQUIRED)
find_library(XXHASH_LIBRARY xxhash REQUIRED)
add_library(fleetmap_pipeline
  config/config_loader.cc
  config/diagnostics.cc
  config/field_file.cc
  config/yaml_reader.cc
  capture_stage.cc
  check_command.cc
  check_outputs.cc
  cli.cc
  mission_summary.cc
  interrupt.cc
  mosaic_stage.cc
  output_lock.cc
  output_root.cc
  plan_stage.cc
  progress.cc
  report_stage.cc
  run_stages.cc
  simulate_stage.cc
  staged_dir.cc
  stage_table.cc
)
target_link_libraries(fleetmap_pipeline
  PUBLIC fleetmap_mission fleetmap_planning fleetmap_control_sim
         fleetmap_imaging fleetmap_reports
  PUBLIC nlohmann_json::nlohmann_json
  PRIVATE yaml-cpp CLI11::CLI11 ${XXHASH_LIBRARY})
target_include_directories(fleetmap_pipeline PRIVATE ${XXHASH_INCLUDE_DIR})

add_executable(fleetmap main.cc)
target_link_libraries(fleetmap PRIVATE fleetmap_pipeline)
set_target_properties(fleetmap PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
