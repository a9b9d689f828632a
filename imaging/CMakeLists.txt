find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs features2d calib3d)
find_package(exiv2 REQUIRED CONFIG)
find_package(Ceres REQUIRED)

add_library(fleetmap_imaging
  block_order.cc
  bundle_adjust.cc
  camera_model.cc
  capture.cc
  capture_files.cc
  exif_tags.cc
  flight_heights.cc
  gdal_output.cc
  homography.cc
  ground_surface.cc
  geo_file.cc
  ground_truth.cc
  matching.cc
  mosaic.cc
  mosaic_quality.cc
  ortho.cc
  overviews.cc
  photo_effects.cc
  camera_table.cc
  photo_intrinsics.cc
  photo_set.cc
  seam_shift.cc
  seam_ties.cc
  truth_raster.cc
  vegetation_index.cc
  vignetting.cc
)
target_link_libraries(fleetmap_imaging
  PUBLIC fleetmap_mission ${OpenCV_LIBS} Ceres::ceres
  PRIVATE exiv2lib GDAL::GDAL)
target_include_directories(fleetmap_imaging SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
# exiv2 0.27's headers still use std::auto_ptr.
set_source_files_properties(exif_tags.cc PROPERTIES COMPILE_OPTIONS -Wno-deprecated-declarations)
