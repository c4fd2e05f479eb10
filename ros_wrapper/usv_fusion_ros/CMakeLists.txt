cmake_minimum_required(VERSION 3.16)
project(usv_fusion_ros LANGUAGES CXX)

# The ROS 1 front end of usv_fusion (README.md). Built by colcon beside the library, which it finds
# installed through find_package(usv_fusion).
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(_msg_deps roscpp std_msgs sensor_msgs geometry_msgs nav_msgs diagnostic_msgs tf2 tf2_ros tf2_msgs)
find_package(catkin REQUIRED COMPONENTS ${_msg_deps} rosgraph_msgs rosbag)
find_package(usv_fusion 0.1 REQUIRED COMPONENTS sim)
find_package(yaml-cpp REQUIRED)
list(APPEND CMAKE_MODULE_PATH /usr/share/cmake/geographiclib)
find_package(GeographicLib REQUIRED)

catkin_package(CATKIN_DEPENDS ${_msg_deps})

add_library(usv_fusion_ros_warnings INTERFACE)
target_compile_options(usv_fusion_ros_warnings INTERFACE -Wall -Wextra)

add_library(usv_fusion_ros_node STATIC src/fusion_node.cpp)
target_include_directories(usv_fusion_ros_node PUBLIC include ${catkin_INCLUDE_DIRS})
target_link_libraries(usv_fusion_ros_node PUBLIC usv_fusion::engine ${catkin_LIBRARIES} yaml-cpp
                      ${GeographicLib_LIBRARIES} PRIVATE usv_fusion_ros_warnings)

add_executable(usv_fusion_node src/usv_fusion_node.cpp)
target_link_libraries(usv_fusion_node PRIVATE usv_fusion_ros_node usv_fusion_ros_warnings)

# Real-time measurement (README: "Real time and CPU"): publishes 1 kHz IMU, 10 Hz GPS, 20 Hz
# heading to a running node and reports latency, drops and the node's CPU.
add_executable(realtime_probe tools/realtime_probe.cpp)
target_include_directories(realtime_probe PRIVATE include ${catkin_INCLUDE_DIRS})
target_link_libraries(realtime_probe PRIVATE usv_fusion::engine usv_fusion::sim ${catkin_LIBRARIES} usv_fusion_ros_warnings)

# roscpp's own cost of receiving imu/data: a subscriber with an empty inline callback.
add_executable(bare_subscriber tools/bare_subscriber.cpp)
target_include_directories(bare_subscriber PRIVATE include ${catkin_INCLUDE_DIRS})
target_link_libraries(bare_subscriber PRIVATE ${catkin_LIBRARIES} usv_fusion_ros_warnings)

# The rostest's scenario over many seeds through the same conversions (no ROS transport): the
# spread behind the rostest's bounds.
add_executable(replay_seeds tools/replay_seeds.cpp)
target_include_directories(replay_seeds PRIVATE include ${catkin_INCLUDE_DIRS})
target_link_libraries(replay_seeds PRIVATE usv_fusion::engine usv_fusion::sim ${catkin_LIBRARIES} usv_fusion_ros_warnings)

# The rostest's run as a bag, with the truth (README: rosbag example, side-by-side comparison).
add_executable(scenario_to_bag tools/scenario_to_bag.cpp)
target_include_directories(scenario_to_bag PRIVATE include ${catkin_INCLUDE_DIRS})
target_link_libraries(scenario_to_bag PRIVATE usv_fusion::engine usv_fusion::sim ${catkin_LIBRARIES} usv_fusion_ros_warnings)

install(TARGETS usv_fusion_node realtime_probe bare_subscriber scenario_to_bag replay_seeds RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY launch DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(PROGRAMS scripts/measure_realtime.sh scripts/score_bag.py DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
# One configuration file for the daemon, fuse_log and the node: the repository's own.
set(USV_FUSION_CONFIG ${CMAKE_CURRENT_SOURCE_DIR}/../../config/usv_fusion.yaml CACHE FILEPATH
    "The library's YAML configuration that launch/usv_fusion.launch loads")
install(FILES ${USV_FUSION_CONFIG} DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}/config)
# The devel space (colcon test, rostest) sees the same file.
configure_file(${USV_FUSION_CONFIG} ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_SHARE_DESTINATION}/config/usv_fusion.yaml COPYONLY)

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  find_package(GTest REQUIRED)

  # Translation tests, no ROS master needed.
  add_executable(test_conversions test/test_conversions.cpp)
  target_link_libraries(test_conversions PRIVATE usv_fusion_ros_node GTest::gtest GTest::gtest_main usv_fusion_ros_warnings)
  target_compile_definitions(test_conversions PRIVATE USV_FUSION_ROS_LAUNCH_FILE="${CMAKE_CURRENT_SOURCE_DIR}/launch/usv_fusion.launch")
  add_test(NAME test_conversions COMMAND test_conversions
           --gtest_output=xml:${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/gtest-test_conversions.xml)

  # The rostest: a master, two nodes and the replaying test node. The test node is built with the
  # package (not EXCLUDE_FROM_ALL as add_rostest_gtest would) so that `colcon build` then
  # `colcon test` runs it through ctest.
  add_executable(replay_test test/replay_test.cpp)
  target_include_directories(replay_test PRIVATE include ${catkin_INCLUDE_DIRS})
  target_link_libraries(replay_test PRIVATE usv_fusion::engine usv_fusion::sim ${catkin_LIBRARIES} ${GeographicLib_LIBRARIES} GTest::gtest usv_fusion_ros_warnings)
  add_rostest(test/usv_fusion_node.test DEPENDENCIES replay_test usv_fusion_node)
  set(_rostest_ctest _ctest_${PROJECT_NAME}_rostest_test_usv_fusion_node.test)
  set_tests_properties(${_rostest_ctest} PROPERTIES TIMEOUT 900
    ENVIRONMENT "ROS_HOME=${CMAKE_CURRENT_BINARY_DIR}/ros_home;ROS_LOG_DIR=${CMAKE_CURRENT_BINARY_DIR}/ros_home/log")
endif()
