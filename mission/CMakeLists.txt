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
# xxHash (Debian's libxxhash-dev): the digests that tell a file touched by
# a workflow from one changed (output_root.cc).
find_path(XXHASH_INCLUDE_DIR xxhash.h REQUIRED)
find_library(XXHASH_LIBRARY xxhash REQUIRED)
target_include_directories(fleetmap_mission PRIVATE ${XXHASH_INCLUDE_DIR})
target_link_libraries(fleetmap_mission PUBLIC Eigen3::Eigen GDAL::GDAL PRIVATE ${XXHASH_LIBRARY})
