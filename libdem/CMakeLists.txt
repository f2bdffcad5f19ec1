# libdem: the compact DEM (contact laws first; the engine comes with its issue).
add_library(clumpkit_dem INTERFACE)
add_library(clumpkit::dem ALIAS clumpkit_dem)
target_include_directories(clumpkit_dem INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(clumpkit_dem INTERFACE clumpkit::shape Eigen3::Eigen)
