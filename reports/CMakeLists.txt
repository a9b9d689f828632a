# fleetmap_reports: built by a later issue; an interface target keeps the
# dependency graph in place until then.
add_library(fleetmap_reports INTERFACE)
target_link_libraries(fleetmap_reports INTERFACE fleetmap_mission)
