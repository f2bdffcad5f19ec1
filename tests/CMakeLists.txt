include(GoogleTest)

add_library(clumpkit_test_support STATIC support/test_meshes.cpp support/run_command.cpp)
target_include_directories(clumpkit_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(clumpkit_test_support PUBLIC clumpkit::shape GTest::gtest fmt::fmt)
target_compile_definitions(clumpkit_test_support PUBLIC
  CLUMPKIT_BIN="$<TARGET_FILE:clumpkit>"
  CLUMPKIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# clumpkit_test(NAME LABEL sources...): one GoogleTest executable, each test registered with CTest.
function(clumpkit_test name label)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE clumpkit_test_support clumpkit::shape GTest::gtest_main fmt::fmt)
  gtest_discover_tests(${name} PROPERTIES LABELS ${label} DISCOVERY_TIMEOUT 60)
endfunction()

clumpkit_test(core_tests unit core/atomic_file_test.cpp)

clumpkit_test(shape_mesh_tests unit
  shape/mesh_properties_test.cpp
  shape/principal_frame_test.cpp
  shape/mesh_io_test.cpp
  shape/mesh_health_test.cpp
  shape/mesh_repair_test.cpp
  shape/seed_shapes_test.cpp
  shape/sphere_union_test.cpp)
target_link_libraries(shape_mesh_tests PRIVATE OpenMP::OpenMP_CXX)

clumpkit_test(shape_fit_tests unit
  shape/fit_clump_test.cpp
  shape/fit_robustness_test.cpp
  shape/fit_layouts_test.cpp
  shape/clump_file_test.cpp
  shape/clump_export_test.cpp
  shape/sphere_masses_test.cpp
  shape/export_readers_test.cpp)

clumpkit_test(dem_tests unit dem/contact_validation_test.cpp dem/scenario_test.cpp dem/mesh_wall_test.cpp dem/repose_test.cpp
  dem/repose_heaps_test.cpp dem/size_classes_test.cpp dem/piling_test.cpp dem/sort_bodies_test.cpp dem/seed_meter_test.cpp
  dem/neighbours_test.cpp dem/checkpoint_test.cpp dem/time_step_test.cpp dem/output_test.cpp dem/vtk_files_test.cpp)
add_dependencies(dem_tests clumpkit)
target_link_libraries(dem_tests PRIVATE clumpkit::dem)

clumpkit_test(engine_tests engines engines/engines_test.cpp engines/dem_cross_check_test.cpp engines/piling_engines_test.cpp engines/meter_engines_test.cpp engines/pile_hand_off_test.cpp)
target_link_libraries(engine_tests PRIVATE clumpkit::dem clumpkit::study)
set_tests_properties(${engine_tests_TESTS} PROPERTIES ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")

clumpkit_test(cli_tests integration cli/cli_mesh_test.cpp cli/cli_fit_test.cpp cli/cli_export_test.cpp cli/cli_study_test.cpp
  cli/cli_meter_test.cpp cli/cli_pile_test.cpp)
add_dependencies(cli_tests clumpkit)
target_link_libraries(cli_tests PRIVATE clumpkit::dem)

clumpkit_test(study_tests unit study/statistics_test.cpp study/sequential_study_test.cpp study/sphere_count_choice_test.cpp study/calibration_test.cpp
               study/sample_comparison_test.cpp study/job_stream_test.cpp)
target_link_libraries(study_tests PRIVATE clumpkit::study)

clumpkit_test(bad_input_tests bad_input cli/bad_input_test.cpp cli/every_option_test.cpp)
add_dependencies(bad_input_tests clumpkit)

# Another project links the installed libraries (find_package(clumpkit)).
add_test(NAME Package.AConsumerProjectLinksTheInstalledLibraries COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/consumer/check ${CMAKE_BINARY_DIR})
set_tests_properties(Package.AConsumerProjectLinksTheInstalledLibraries PROPERTIES LABELS package)

# The libraries' functions read as the procedure they implement: none over 80 lines but a hot
# loop argued with its benchmark (scripts/long-functions).
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME Style.NoLibraryFunctionIsOver80Lines COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/long-functions)
set_tests_properties(Style.NoLibraryFunctionIsOver80Lines PROPERTIES LABELS unit)
add_test(NAME Scripts.StoredCampaignGivesEachScalesMeanAndItsTInterval COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/scripts/stored_campaign_test.py)
set_tests_properties(Scripts.StoredCampaignGivesEachScalesMeanAndItsTInterval PROPERTIES LABELS unit)
