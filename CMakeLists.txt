cmake_minimum_required(VERSION 3.25)
project(clumpkit VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(CLUMPKIT_BUILD_TESTS "Build the test suites" ON)
option(CLUMPKIT_BUILD_BENCH "Build the benchmarks" ON)
# The sanitizer build (scripts/sanitize: build-san/, clang): every target instrumented, the fast
# tests run under it, and the libFuzzer harnesses of fuzz/ built beside them.
set(CLUMPKIT_SANITIZE "" CACHE STRING "Sanitizers for every target, e.g. address,undefined")
option(CLUMPKIT_FUZZ "Build the libFuzzer harnesses in fuzz/ (clang only)" OFF)
# The Python module (python/): on when pybind11 is found, off under the sanitizers (an
# instrumented module cannot load into an uninstrumented interpreter).
if(CLUMPKIT_SANITIZE)
  option(CLUMPKIT_PYTHON "Build the Python module clumpkit (pybind11)" OFF)
else()
  option(CLUMPKIT_PYTHON "Build the Python module clumpkit (pybind11)" ON)
endif()
if(CLUMPKIT_PYTHON)
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)  # the static libraries go into the module
endif()

add_compile_options(-Wall -Wextra)
if(CLUMPKIT_SANITIZE)
  add_compile_options(-fsanitize=${CLUMPKIT_SANITIZE} -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${CLUMPKIT_SANITIZE})
endif()
if(CLUMPKIT_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "CLUMPKIT_FUZZ needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)  # coverage for libFuzzer in every library
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(CGAL REQUIRED)
find_package(assimp REQUIRED)
find_package(NLopt REQUIRED)
if(TARGET NLopt::nlopt_cxx)  # the target's name differs between NLopt releases
  set(CLUMPKIT_NLOPT NLopt::nlopt_cxx)
else()
  set(CLUMPKIT_NLOPT NLopt::nlopt)
endif()
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(fmt REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(OpenMP REQUIRED)
find_package(EXPAT REQUIRED)
find_package(ZLIB REQUIRED)

add_subdirectory(libshape)
add_subdirectory(libdem)
add_subdirectory(libstudy)
add_subdirectory(tools)

# The libraries as a CMake package: find_package(clumpkit) and clumpkit::shape, ::dem, ::study.
include(CMakePackageConfigHelpers)
install(TARGETS clumpkit_shape clumpkit_dem clumpkit_study EXPORT clumpkitTargets ARCHIVE DESTINATION lib)
install(DIRECTORY libshape/include/ libdem/include/ libstudy/include/ DESTINATION include)
install(EXPORT clumpkitTargets NAMESPACE clumpkit:: DESTINATION lib/cmake/clumpkit)
configure_package_config_file(cmake/clumpkitConfig.cmake.in ${CMAKE_BINARY_DIR}/clumpkitConfig.cmake INSTALL_DESTINATION lib/cmake/clumpkit)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/clumpkitConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/clumpkitConfig.cmake ${CMAKE_BINARY_DIR}/clumpkitConfigVersion.cmake DESTINATION lib/cmake/clumpkit)

if(CLUMPKIT_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(CLUMPKIT_PYTHON)
  add_subdirectory(python)  # after enable_testing(): its pytest suites are CTest tests
endif()
if(CLUMPKIT_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(CLUMPKIT_FUZZ)
  add_subdirectory(fuzz)
endif()
