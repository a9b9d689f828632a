find_package(GTest REQUIRED)
include(GoogleTest)

# Generated fields shared by the tests and bench/.
add_library(fleetmap_testsupport support/generated_fields.cc)
target_link_libraries(fleetmap_testsupport PUBLIC fleetmap_mission)

add_executable(fleetmap_tests
  core/option_schema_test.cc
  core/safe_name_test.cc
  mission/geo_frame_test.cc
  mission/field_test.cc
  mission/camera_test.cc
  pipeline/config_test.cc
  pipeline/check_test.cc
  pipeline/cli_test.cc
  pipeline/bad_input_test.cc
  pipeline/output_folder_test.cc
  pipeline/read_only_inputs_test.cc
  pipeline/concurrent_run_test.cc
  pipeline/stopped_run_test.cc
  pipeline/output_root_test.cc
  pipeline/progress_test.cc
  pipeline/safe_flights_test.cc
  pipeline/output_formats_test.cc
  pipeline/option_docs_test.cc
  pipeline/stage_table_test.cc
  planning/negotiation/negotiation_test.cc
  planning/coverage/coverage_test.cc
  planning/coverage/route_order_test.cc
  planning/survey/detour_test.cc
  planning/survey/flown_coverage_test.cc
  planning/survey/fleet_plan_test.cc
  planning/survey/survey_plan_test.cc
  planning/survey/grid_angle_search_test.cc
  control_sim/flight_test.cc
  control_sim/frenet_serret_test.cc
  reports/html_report_test.cc
  reports/report_tables_test.cc
  reports/flight_csv_test.cc
  imaging/capture/capture_test.cc
  imaging/check/photo_check_test.cc
  imaging/mosaic/compose/block_order_test.cc
  imaging/mosaic/bundle/initial_poses_test.cc
  imaging/mosaic/features/matching_test.cc
  imaging/mosaic/features/homography_test.cc
  imaging/mosaic/mosaic_test.cc
  imaging/mosaic/photo_set_test.cc
  imaging/mosaic/bundle/flight_heights_test.cc
  imaging/mosaic/bundle/ground_surface_test.cc
  imaging/mosaic/compose/seam_shift_test.cc
  imaging/mosaic/compose/seam_ties_test.cc
  imaging/mosaic/compose/seam_visibility_test.cc
  imaging/mosaic/compose/ortho_test.cc
  imaging/mosaic/real_photos_test.cc
  imaging/mosaic/outputs/vegetation_index_test.cc
)
target_link_libraries(fleetmap_tests PRIVATE fleetmap_pipeline fleetmap_testsupport nlohmann_json::nlohmann_json
  GTest::gtest_main GTest::gmock)
target_compile_definitions(fleetmap_tests PRIVATE
  FLEETMAP_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  FLEETMAP_BINARY="$<TARGET_FILE:fleetmap>")
gtest_discover_tests(fleetmap_tests DISCOVERY_TIMEOUT 60 NO_PRETTY_VALUES)
# ctest's names are readable and the same from build to build: no case is
# listed by its bytes.
add_test(NAME tests.names_are_stable COMMAND ${CMAKE_CTEST_COMMAND} -N
  WORKING_DIRECTORY ${CMAKE_BINARY_DIR})
set_tests_properties(tests.names_are_stable PROPERTIES FAIL_REGULAR_EXPRESSION "GetParam|byte object")

# The real binary on the shipped datasets, as a user runs it.
foreach(ds belmonte mendoza_pivots lamancha_large)
  add_test(NAME e2e.validate.${ds}
    COMMAND fleetmap validate ${CMAKE_SOURCE_DIR}/datasets/${ds}/mission.yaml)
endforeach()
# The batch workflow, locally and through a one-node Slurm cluster it starts
# (needs root; fails, saying why, when Slurm cannot start).
add_test(NAME workflow.batch_through_slurm
  COMMAND bash ${CMAKE_SOURCE_DIR}/tests/workflow/batch_test.sh $<TARGET_FILE:fleetmap>)
# Started first: it is the longest (3 to 4 min), and ctest has no timings on a fresh clone.
set_tests_properties(workflow.batch_through_slurm PROPERTIES TIMEOUT 1200 COST 10000)
# The workflow's stages and outputs against the binary's stage table.
add_test(NAME workflow.stages_match_fleetmap
  COMMAND python3 ${CMAKE_SOURCE_DIR}/tests/workflow/stages_test.py $<TARGET_FILE:fleetmap>)
add_test(NAME e2e.validate.belmonte_paper_grid
  COMMAND fleetmap validate ${CMAKE_SOURCE_DIR}/datasets/belmonte/paper_grid.yaml)
