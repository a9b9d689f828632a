# Utilities below every module: errors, text, digests, atomic files.
add_library(fleetmap_core
  input_file.cc
  option_schema.cc
  output_files.cc
  safe_name.cc
)
target_include_directories(fleetmap_core PUBLIC ${FLEETMAP_INCLUDE_ROOT}
  ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(fleetmap_core PUBLIC nlohmann_json::nlohmann_json)
