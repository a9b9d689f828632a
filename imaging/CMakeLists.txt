find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs features2d calib3d)
find_package(exiv2 REQUIRED CONFIG)
find_package(Ceres REQUIRED)

add_library(fleetmap_imaging
  camera_model.cc
  camera_table.cc
  exif_tags.cc
  gdal_output.cc
  imaging_options.cc
  opencv_threads.cc
  photo_intrinsics.cc
  capture/capture.cc
  check/photo_check.cc
  check/photo_footprint.cc
  check/photo_quality.cc
  check/preview_map.cc
  check/registration.cc
  check/strip_overlap.cc
  capture/capture_files.cc
  capture/ground_truth.cc
  capture/photo_effects.cc
  capture/truth_raster.cc
  mosaic/geo_file.cc
  mosaic/map_size.cc
  mosaic/mosaic.cc
  mosaic/photo_set.cc
  mosaic/features/homography.cc
  mosaic/features/matching.cc
  mosaic/bundle/bundle_adjust.cc
  mosaic/bundle/initial_poses.cc
  mosaic/bundle/pair_checks.cc
  mosaic/bundle/solver.cc
  mosaic/bundle/tracks.cc
  mosaic/bundle/flight_heights.cc
  mosaic/bundle/ground_surface.cc
  mosaic/compose/blender.cc
  mosaic/compose/block_order.cc
  mosaic/compose/compose_block.cc
  mosaic/compose/exposure.cc
  mosaic/compose/gain_field.cc
  mosaic/compose/lattice.cc
  mosaic/compose/node_views.cc
  mosaic/compose/ortho.cc
  mosaic/compose/photo_cache.cc
  mosaic/compose/seam_finder.cc
  mosaic/compose/seam_graph_cut.cc
  mosaic/compose/seam_shift.cc
  mosaic/compose/seam_ties.cc
  mosaic/compose/seam_visibility.cc
  mosaic/compose/vignetting.cc
  mosaic/outputs/mosaic_quality.cc
  mosaic/outputs/overviews.cc
  mosaic/outputs/tiled_map_writer.cc
  mosaic/outputs/vegetation_index.cc
)
target_link_libraries(fleetmap_imaging
  PUBLIC fleetmap_mission ${OpenCV_LIBS} Ceres::ceres
  PRIVATE exiv2lib GDAL::GDAL)
target_include_directories(fleetmap_imaging SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
# exiv2 0.27's headers still use std::auto_ptr.
set_source_files_properties(exif_tags.cc PROPERTIES COMPILE_OPTIONS -Wno-deprecated-declarations)
