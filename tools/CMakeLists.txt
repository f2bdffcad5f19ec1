add_executable(clumpkit
  main.cpp
  cmd_mesh.cpp
  cmd_fit.cpp
  cmd_info.cpp
  cmd_export.cpp
  cmd_import.cpp
  cmd_run.cpp
  cmd_pile.cpp
  pile_run.cpp
  progress_line.cpp
  cmd_study.cpp
  cmd_calibrate.cpp
  calibration_options.cpp
  cmd_repose.cpp
  cmd_compare.cpp
  cmd_meter.cpp
  report.cpp
)
target_compile_definitions(clumpkit PRIVATE CLUMPKIT_VERSION="${PROJECT_VERSION}")
target_link_libraries(clumpkit PRIVATE clumpkit::core clumpkit::shape clumpkit::dem clumpkit::study CLI11::CLI11 nlohmann_json::nlohmann_json fmt::fmt)
install(TARGETS clumpkit RUNTIME DESTINATION bin)
