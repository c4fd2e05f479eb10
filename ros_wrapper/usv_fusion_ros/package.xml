<?xml version="1.0"?>
<package format="3">
  <name>usv_fusion_ros</name>
  <version>0.1.0</version>
  <description>ROS 1 front end of usv_fusion: a thin roscpp node that fuses NavSatFix, TwistStamped, QuaternionStamped heading and Imu (or raw NMEA) through the usv_fusion UKF engine and publishes odometry, tf, a fused NavSatFix and diagnostics.</description>
  <maintainer email="dev@usv-fusion.org">usv_fusion developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>

  <depend>usv_fusion</depend>
  <depend>roscpp</depend>
  <depend>std_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>diagnostic_msgs</depend>
  <depend>tf2</depend>
  <depend>tf2_ros</depend>
  <depend>tf2_msgs</depend>
  <depend>rosbag</depend>
  <depend>yaml-cpp</depend>
  <depend>geographiclib</depend>
  <depend>eigen</depend>

  <test_depend>rostest</test_depend>
  <test_depend>rosgraph_msgs</test_depend>
  <test_depend>gtest</test_depend>

  <export>
    <build_type>catkin</build_type>
  </export>
</package>
