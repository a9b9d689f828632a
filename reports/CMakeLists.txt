add_library(fleetmap_reports
  summary_json.cc
)
target_link_libraries(fleetmap_reports
  PUBLIC fleetmap_mission fleetmap_planning nlohmann_json::nlohmann_json)
