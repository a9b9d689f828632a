# fleetmap_control_sim: built by a later issue; an interface target keeps the
# dependency graph in place until then.
add_library(fleetmap_control_sim INTERFACE)
target_link_libraries(fleetmap_control_sim INTERFACE fleetmap_mission)
