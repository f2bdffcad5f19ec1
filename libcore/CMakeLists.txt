# libcore: what every clumpkit library and the CLI share, and nothing of the physics: the error
# type, files written whole (atomic_file) and read with their checks (input_file), the bounds of
# physical values, the one hash, progress reports and numbers as text. Below libshape, libdem
# and libstudy; the Python module maps its exceptions from clumpkit::Error.
add_library(clumpkit_core src/atomic_file.cpp src/input_file.cpp src/progress.cpp src/value_text.cpp)
add_library(clumpkit::core ALIAS clumpkit_core)
target_include_directories(clumpkit_core PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
set_target_properties(clumpkit_core PROPERTIES EXPORT_NAME core)
target_link_libraries(clumpkit_core PUBLIC fmt::fmt)  # bounds.hpp and hash.hpp format with fmt
