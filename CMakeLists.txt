cmake_minimum_required(VERSION 3.16)
project(usv_fusion VERSION 0.1.0 LANGUAGES CXX)

# Header-only navigation sensor fusion library for small USVs (see README.md).
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(USV_FUSION_BUILD_TESTS "Build the GoogleTest suites" ON)
option(USV_FUSION_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(USV_FUSION_BUILD_EXAMPLES "Build the example programs" ON)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)

# The library: headers only, depends on Eigen.
add_library(usv_fusion INTERFACE)
add_library(usv_fusion::usv_fusion ALIAS usv_fusion)
target_include_directories(usv_fusion INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(usv_fusion INTERFACE cxx_std_17)
target_link_libraries(usv_fusion INTERFACE Eigen3::Eigen)

# The simulator and the evaluation (include/usv_fusion/sim/, eval/) allocate and use threads: a
# target of their own, so that what links only usv_fusion::usv_fusion stays the no-heap core.
find_package(Threads REQUIRED)
add_library(usv_fusion_sim INTERFACE)
add_library(usv_fusion::sim ALIAS usv_fusion_sim)
target_link_libraries(usv_fusion_sim INTERFACE usv_fusion Threads::Threads)
target_compile_definitions(usv_fusion_sim INTERFACE USV_FUSION_WITH_SIM=1)
set_target_properties(usv_fusion_sim PROPERTIES EXPORT_NAME sim)

# Warnings for the project's own programs (not exported).
add_library(usv_fusion_warnings INTERFACE)
target_compile_options(usv_fusion_warnings INTERFACE -Wall -Wextra -Wpedantic)

find_package(yaml-cpp QUIET)

if(USV_FUSION_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/src/CMakeLists.txt)
  add_subdirectory(src)
endif()
if(USV_FUSION_BUILD_TESTS)
  include(CTest)
  add_subdirectory(test)
endif()
if(USV_FUSION_BUILD_BENCHMARKS)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_subdirectory(bench)
  else()
    message(WARNING "Google Benchmark not found: benchmarks are not built")
  endif()
endif()

# Install and export so that find_package(usv_fusion) works from an installed tree.
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS usv_fusion usv_fusion_sim EXPORT usv_fusionTargets)
install(EXPORT usv_fusionTargets NAMESPACE usv_fusion::
        DESTINATION ${CMAKE_INSTALL_DATADIR}/usv_fusion/cmake)
configure_package_config_file(cmake/usv_fusionConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/usv_fusionConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_DATADIR}/usv_fusion/cmake)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/usv_fusionConfigVersion.cmake
  COMPATIBILITY SameMajorVersion ARCH_INDEPENDENT)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/usv_fusionConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/usv_fusionConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_DATADIR}/usv_fusion/cmake)
install(FILES package.xml DESTINATION ${CMAKE_INSTALL_DATADIR}/usv_fusion)
