add_library(fleetmap_planning
  coverage.cc
  detour.cc
  flown_coverage.cc
  geofence.cc
  grid.cc
  message_bus.cc
  negotiation.cc
  negotiation_agent.cc
  negotiation_messages.cc
  options.cc
  plan_export.cc
  slab_geometry.cc
  survey_plan.cc
)
target_link_libraries(fleetmap_planning PUBLIC fleetmap_mission PRIVATE nlohmann_json::nlohmann_json)
