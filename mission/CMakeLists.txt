add_library(fleetmap_mission
  camera.cc
  field.cc
  flight_plan.cc
  geo_frame.cc
  geoid.cc
  plane_geometry.cc
  platform.cc
  polygon.cc
)
target_link_libraries(fleetmap_mission PUBLIC fleetmap_core Eigen3::Eigen GDAL::GDAL)
