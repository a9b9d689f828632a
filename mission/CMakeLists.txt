add_library(fleetmap_mission
  camera.cc
  field.cc
  flight_plan.cc
  geo_frame.cc
  geoid.cc
  output_files.cc
  output_root.cc
  safe_name.cc
  plane_geometry.cc
  platform.cc
  polygon.cc
)
target_include_directories(fleetmap_mission PUBLIC ${FLEETMAP_INCLUDE_ROOT}
  ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(fleetmap_mission PUBLIC Eigen3::Eigen GDAL::GDAL)
