// rosrun usv_fusion_ros usv_fusion_node: FusionEngine behind ROS topics (fusion_node.hpp).
#include <ros/ros.h>

#include <exception>
#include <iostream>

#include "usv_fusion_ros/fusion_node.hpp"

int main(int argc, char** argv) {
  ros::init(argc, argv, "usv_fusion_node");
  try {
    usv_fusion_ros::FusionNode node{ros::NodeHandle(), ros::NodeHandle("~")};
    ros::spin();
  } catch (const std::exception& e) {
    // Also on stderr: rosconsole may not flush before the process ends.
    std::cerr << "usv_fusion_node: " << e.what() << std::endl;
    ROS_FATAL("usv_fusion_node: %s", e.what());
    return 1;
  }
  return 0;
}
