#pragma once
// ROS stamps <-> the engine's double seconds. The engine counts seconds from an origin in whole
// seconds (the first stamp's), so that doubles keep nanoseconds and an output stamp is the input
// stamp it came from, exactly. A jump of the stamps (rosbag loop, new clock) is the engine's to
// judge: it sees the jump in these seconds.
#include <ros/time.h>

namespace usv_fusion_ros {

class TimeBase {
 public:
  /// Seconds since the origin; the first call sets the origin.
  double to_engine(const ros::Time& stamp) {
    if (!set_) {
      origin_ = ros::Time(stamp.sec, 0);
      set_ = true;
    }
    return (stamp - origin_).toSec();
  }

  /// The stamp of engine time t (t from to_engine, or the engine's own time).
  ros::Time to_ros(double t) const { return origin_ + ros::Duration(t); }

  bool set() const { return set_; }

 private:
  ros::Time origin_;
  bool set_ = false;
};

}  // namespace usv_fusion_ros
