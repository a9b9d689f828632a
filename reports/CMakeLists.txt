add_library(fleetmap_reports
  colour_ramp.cc
  flight_tables.cc
  check_report.cc
  html_report.cc
  photo_reasons.cc
  mosaic_summary.cc
  report_tables.cc
  summary_json.cc
)
target_link_libraries(fleetmap_reports
  PUBLIC fleetmap_mission fleetmap_planning fleetmap_control_sim fleetmap_imaging nlohmann_json::nlohmann_json)
