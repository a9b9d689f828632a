add_library(fleetmap_pipeline
  capture_stage.cc
  cli.cc
  config_loader.cc
  diagnostics.cc
  field_file.cc
  mission_summary.cc
  mosaic_stage.cc
  plan_stage.cc
  progress.cc
  report_stage.cc
  run_stages.cc
  simulate_stage.cc
  yaml_reader.cc
)
target_link_libraries(fleetmap_pipeline
  PUBLIC fleetmap_mission fleetmap_planning fleetmap_control_sim
         fleetmap_imaging fleetmap_reports
  PUBLIC nlohmann_json::nlohmann_json
  PRIVATE yaml-cpp CLI11::CLI11)

add_executable(fleetmap main.cc)
target_link_libraries(fleetmap PRIVATE fleetmap_pipeline)
set_target_properties(fleetmap PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
