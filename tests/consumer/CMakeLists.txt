# A project of a user's that links the installed clumpkit libraries (tests/consumer/check).
cmake_minimum_required(VERSION 3.25)
project(clumpkit_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(clumpkit 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE clumpkit::shape clumpkit::dem)
