# fleetmap_imaging: built by a later issue; an interface target keeps the
# dependency graph in place until then.
add_library(fleetmap_imaging INTERFACE)
target_link_libraries(fleetmap_imaging INTERFACE fleetmap_mission)
