# A tiny downstream project: find_package(usv_fusion) from an installed tree, and a program that
# runs the compiled engine (usv_fusion::engine) on sensor sentences.
cmake_minimum_required(VERSION 3.16)
project(usv_fusion_consumer LANGUAGES CXX)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
find_package(usv_fusion REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE usv_fusion::engine)
