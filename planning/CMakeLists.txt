add_library(fleetmap_planning
  options.cc
)
target_link_libraries(fleetmap_planning PUBLIC fleetmap_mission)
