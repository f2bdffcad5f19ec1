# libdem: the compact multi-sphere DEM (contact laws, bodies, integration, plane walls).
add_library(clumpkit_dem src/world.cpp src/contact_state.cpp src/forces.cpp src/wall_contacts.cpp src/integrate.cpp src/world_measures.cpp src/neighbours.cpp src/time_step.cpp src/insertion.cpp src/output.cpp src/scenario.cpp src/scenario_speed.cpp src/mesh_wall.cpp src/checkpoint.cpp src/repose.cpp src/piling.cpp src/piling_readout.cpp src/piling_picture.cpp src/final_state.cpp src/vtk_xml_read.cpp src/pile.cpp src/piling_config.cpp src/piling_walls.cpp src/liggghts_deck.cpp src/piling_liggghts.cpp src/counter.cpp src/seed_meter.cpp src/seed_meter_config.cpp src/seed_meter_geometry.cpp src/seed_meter_liggghts.cpp)
add_library(clumpkit::dem ALIAS clumpkit_dem)
target_include_directories(clumpkit_dem PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
set_target_properties(clumpkit_dem PROPERTIES EXPORT_NAME dem)
target_link_libraries(clumpkit_dem PUBLIC clumpkit::shape Eigen3::Eigen PRIVATE OpenMP::OpenMP_CXX fmt::fmt tomlplusplus::tomlplusplus EXPAT::EXPAT ZLIB::ZLIB)
