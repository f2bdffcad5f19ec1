# libdem, by folder (src/ and include/clumpkit/dem/ alike):
#   engine/    what every simulation needs: the world, contact laws and histories, forces, plane
#              and mesh walls, the neighbour list, integration, the time step, insertion,
#              counters, checkpoints, VTK output and its reader, the TOML readers' helpers
#   scenario/  the TOML scenarios of `clumpkit run`, on the engine
#   piling/    the angle-of-repose test (setup, run, read-out, pictures), on the engine
#   meter/     the seed-meter test, on the engine and the piling test's material
#   liggghts/  the LIGGGHTS decks of both tests, from their configs (never the engine's insides)
add_library(clumpkit_dem
  src/engine/world.cpp src/engine/world_measures.cpp src/engine/contact_state.cpp src/engine/forces.cpp src/engine/wall_contacts.cpp src/engine/mesh_wall.cpp src/engine/neighbours.cpp src/engine/integrate.cpp src/engine/time_step.cpp src/engine/insertion.cpp src/engine/checkpoint.cpp src/engine/output.cpp src/engine/vtk_xml_read.cpp src/engine/counter.cpp
  src/scenario/scenario_load.cpp src/scenario/scenario.cpp src/scenario/scenario_speed.cpp
  src/piling/piling.cpp src/piling/pile.cpp src/piling/piling_config.cpp src/piling/piling_picture.cpp src/piling/piling_readout.cpp src/piling/piling_walls.cpp src/piling/repose.cpp src/piling/final_state.cpp
  src/meter/seed_meter.cpp src/meter/seed_meter_config.cpp src/meter/seed_meter_geometry.cpp
  src/liggghts/liggghts_deck.cpp src/liggghts/piling_liggghts.cpp src/liggghts/seed_meter_liggghts.cpp)
add_library(clumpkit::dem ALIAS clumpkit_dem)
target_include_directories(clumpkit_dem PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)  # private headers by folder: "engine/threads.hpp"
set_target_properties(clumpkit_dem PROPERTIES EXPORT_NAME dem)
target_link_libraries(clumpkit_dem PUBLIC clumpkit::core clumpkit::shape Eigen3::Eigen PRIVATE OpenMP::OpenMP_CXX fmt::fmt tomlplusplus::tomlplusplus EXPAT::EXPAT ZLIB::ZLIB)
