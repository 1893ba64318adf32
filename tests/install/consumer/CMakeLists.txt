# A program outside kelp's tree that uses the installed package: find_package(kelp) and its
# exported targets (tests/install/CMakeLists.txt builds and runs it).
cmake_minimum_required(VERSION 3.18)
project(kelp_consumer LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(kelp 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE kelp::app kelp::multibody kelp::sph)
