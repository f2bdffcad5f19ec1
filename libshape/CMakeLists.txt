add_library(clumpkit_shape
  src/fit_ladder.cpp
  src/units.cpp
  src/mesh.cpp
  src/mesh_load.cpp
  src/off_check.cpp
  src/ply_check.cpp
  src/mesh_save.cpp
  src/principal_frame.cpp
  src/mesh_properties.cpp
  src/cgal_mesh.cpp
  src/mesh_health.cpp
  src/mesh_repair.cpp
  src/mesh_split.cpp
  src/seed_shapes.cpp
  src/json_eigen.cpp
  src/sphere_union.cpp
  src/mesh_oracle.cpp
  src/clump.cpp
  src/clump_metrics.cpp
  src/surface_samples.cpp
  src/fit/fit_objective.cpp
  src/fit/fit_clump.cpp
  src/fit/fit_optimise.cpp
  src/fit/fit_polish.cpp
  src/fit/fit_starts.cpp
  src/fit/fit_constraints.cpp
  src/fit/fit_auto.cpp
  src/fit/fit_record.cpp
  src/clump_file.cpp
  src/clump_document.cpp
  src/preview_svg.cpp
  src/export/clump_export.cpp
  src/export/export_liggghts.cpp
  src/export/export_lammps.cpp
  src/export/export_yade.cpp
  src/export/export_vendor.cpp
  src/export/export_open_codes.cpp
  src/export/export_generic.cpp
  src/clump_import.cpp
  src/size_family.cpp
  src/sphere_masses.cpp
)
add_library(clumpkit::shape ALIAS clumpkit_shape)
target_include_directories(clumpkit_shape PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
set_target_properties(clumpkit_shape PROPERTIES EXPORT_NAME shape)
target_link_libraries(clumpkit_shape
  PUBLIC clumpkit::core Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE CGAL::CGAL assimp::assimp ${CLUMPKIT_NLOPT} fmt::fmt OpenMP::OpenMP_CXX)
