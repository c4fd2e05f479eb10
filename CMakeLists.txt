cmake_minimum_required(VERSION 3.16)
project(usv_fusion VERSION 0.1.0 LANGUAGES CXX)

# Navigation sensor fusion for small USVs (README.md; the layout: docs/design.md).
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(USV_FUSION_BUILD_TESTS "Build the GoogleTest suites" ON)
option(USV_FUSION_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(USV_FUSION_BUILD_EXAMPLES "Build the example programs" ON)
# Robustness builds, each in a build folder of its own; see scripts/sanitize.sh, scripts/fuzz.sh,
# scripts/coverage.sh.
option(USV_FUSION_SANITIZE "Build everything with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(USV_FUSION_COVERAGE "Instrument everything for gcov line and branch coverage" OFF)
option(USV_FUSION_BUILD_FUZZERS "Build the libFuzzer targets in test/fuzz/ (needs clang)" OFF)
option(USV_FUSION_STRICT "The project's own code: -Wall -Wextra -Wpedantic -Wconversion -Wshadow -Werror" OFF)
# Code for the building machine's CPU (-march=native: AVX2/AVX-512 and FMA on x86-64), for the
# machine that replays logs or an on-board build. Off by default: the binaries then run only on
# that CPU model or newer, and every library that shares Eigen types with them must be built with
# the same flags (Eigen's alignment differs with AVX), so the ROS node keeps the default.
option(USV_FUSION_NATIVE "Tune the project's programs for this machine's CPU (-march=native; not portable)" OFF)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)

if(USV_FUSION_SANITIZE)
  # -O1 keeps the stacks readable (-g1: file and line in every report, for a third less build
  # time than -g); every report aborts (no recovery), so a test cannot pass over one.
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer -O1 -g1)
  add_link_options(-fsanitize=address,undefined -fno-sanitize-recover=all)
endif()
if(USV_FUSION_COVERAGE)
  add_compile_options(--coverage -O0 -fno-inline -fprofile-update=atomic)
  add_link_options(--coverage)
endif()
if(USV_FUSION_NATIVE)
  add_compile_options(-march=native)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    # GCC 12 reports -Wmaybe-uninitialized inside its own AVX-512 intrinsics (_mm256_undefined_pd,
    # inlined into Eigen's kernels): not our code, and an error under USV_FUSION_STRICT.
    add_compile_options(-Wno-maybe-uninitialized)
  endif()
endif()

# The core library: headers only, depends on Eigen (include/usv_fusion/). Header-only use
# instantiates the filter and engine templates in the user's own program, for any model.
add_library(usv_fusion INTERFACE)
add_library(usv_fusion::usv_fusion ALIAS usv_fusion)
target_include_directories(usv_fusion INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(usv_fusion INTERFACE cxx_std_17)
target_link_libraries(usv_fusion INTERFACE Eigen3::Eigen)

# Warnings for the project's own programs (not exported).
add_library(usv_fusion_warnings INTERFACE)
target_compile_options(usv_fusion_warnings INTERFACE -Wall -Wextra -Wpedantic)
if(USV_FUSION_STRICT)
  # Only our own headers and programs: Eigen, GoogleTest, yaml-cpp etc. come in as SYSTEM
  # include directories (imported targets), so their warnings stay silent.
  target_compile_options(usv_fusion_warnings INTERFACE -Wconversion -Wshadow -Werror)
  if(USV_FUSION_SANITIZE AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    # GCC 12 at -O1 with the sanitizers reports -Wmaybe-uninitialized inside libstdc++'s <regex>
    # and std::variant's copy of Eigen members: code it inlined from system headers, not ours.
    # Still printed, not an error; the release strict build keeps it an error.
    target_compile_options(usv_fusion_warnings INTERFACE -Wno-error=maybe-uninitialized)
  endif()
endif()

# usv_fusion::engine: the library's filters and engines compiled once (src/engine/), so that a
# program that runs a FusionEngine compiles none of it (engine/instances.hpp).
add_subdirectory(src/engine)

# usv_fusion::sim: the simulator and the evaluation (src/sim/include/usv_fusion/{sim,eval}/), a
# target and an include root of their own: they allocate and use threads, and what links only the
# core stays the no-heap library.
find_package(Threads REQUIRED)
add_subdirectory(src/sim)

find_package(yaml-cpp QUIET)

if(USV_FUSION_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
# (Its binary folder is not src/usv_fusiond: a build folder of the earlier layout has the program there.)
add_subdirectory(src/usv_fusiond src/daemon)
if(USV_FUSION_BUILD_TESTS)
  include(CTest)
  add_subdirectory(test)
endif()
if(USV_FUSION_BUILD_TESTS OR USV_FUSION_BUILD_FUZZERS)
  add_subdirectory(test/fuzz)
endif()
if(USV_FUSION_BUILD_BENCHMARKS)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_subdirectory(bench)
    add_subdirectory(bench/peers)
  else()
    message(WARNING "Google Benchmark not found: benchmarks are not built")
  endif()
endif()

# Install and export so that find_package(usv_fusion) works from an installed tree. Components:
# dev (the core headers, the compiled engine, the CMake package), sim (the simulator's headers),
# programs (the daemon and the example programs).
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} COMPONENT dev)
# The compiled engine makes the package architecture-specific: its CMake files go beside the library.
set(USV_FUSION_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/usv_fusion)
install(TARGETS usv_fusion usv_fusion_engine EXPORT usv_fusionTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT dev)
install(EXPORT usv_fusionTargets NAMESPACE usv_fusion:: DESTINATION ${USV_FUSION_CMAKE_DIR} COMPONENT dev)
install(TARGETS usv_fusion_sim EXPORT usv_fusionSimTargets COMPONENT sim)
install(EXPORT usv_fusionSimTargets NAMESPACE usv_fusion:: DESTINATION ${USV_FUSION_CMAKE_DIR} COMPONENT sim)
configure_package_config_file(cmake/usv_fusionConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/usv_fusionConfig.cmake
  INSTALL_DESTINATION ${USV_FUSION_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/usv_fusionConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/usv_fusionConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/usv_fusionConfigVersion.cmake
        DESTINATION ${USV_FUSION_CMAKE_DIR} COMPONENT dev)
install(FILES package.xml DESTINATION ${CMAKE_INSTALL_DATADIR}/usv_fusion COMPONENT dev)
