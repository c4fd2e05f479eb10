#pragma once
// The rotation of a sensor frame into the base frame, from tf2 (e.g. a static_transform_publisher
// base_link -> imu_link). Looked up once per frame and refreshed every second, so a 1 kHz IMU
// costs no tf lookup per message. Only the rotation is used: the node rotates vectors, it does not
// compensate lever arms.
#include <tf2_ros/buffer.h>

#include <Eigen/Geometry>
#include <string>
#include <vector>

namespace usv_fusion_ros {

class MountLookup {
 public:
  MountLookup(const tf2_ros::Buffer& buffer, std::string base_frame) : buffer_(buffer), base_(std::move(base_frame)) {}

  /// q rotates vectors of `frame` into the base frame. False while no transform is known (the
  /// message is refused and counted); error() then says why.
  bool rotation(const std::string& frame_in, const ros::Time& now, Eigen::Quaterniond& q) {
    const std::string& frame = frame_in.empty() || frame_in[0] != '/' ? frame_in : (stripped_ = strip(frame_in));
    if (frame.empty() || frame == base_) {
      q.setIdentity();
      return true;
    }
    Entry* e = find(frame);
    if (e && e->ok && now >= e->looked_up && (now - e->looked_up).toSec() < kRefreshS) {
      q = e->q;
      return true;
    }
    if (!e) {
      entries_.push_back(Entry{frame, Eigen::Quaterniond::Identity(), ros::Time(), false});
      e = &entries_.back();
    }
    try {
      const auto t = buffer_.lookupTransform(base_, frame, ros::Time(0));
      const auto& r = t.transform.rotation;
      e->q = Eigen::Quaterniond(r.w, r.x, r.y, r.z).normalized();
      e->ok = true;
      e->looked_up = now;
    } catch (const tf2::TransformException& ex) {
      error_ = ex.what();
      if (!e->ok) return false;  // never known: refuse
      e->looked_up = now;        // once known, keep the last rotation and retry in a second
    }
    q = e->q;
    return true;
  }

  const std::string& error() const { return error_; }

 private:
  static constexpr double kRefreshS = 1.0;
  struct Entry {
    std::string frame;
    Eigen::Quaterniond q;
    ros::Time looked_up;
    bool ok;
  };

  static std::string strip(const std::string& f) {
    std::size_t i = 0;
    while (i < f.size() && f[i] == '/') ++i;
    return f.substr(i);
  }
  Entry* find(const std::string& frame) {
    for (auto& e : entries_)
      if (e.frame == frame) return &e;
    return nullptr;
  }

  const tf2_ros::Buffer& buffer_;
  std::string base_;
  std::vector<Entry> entries_;
  std::string error_;
  std::string stripped_;
};

}  // namespace usv_fusion_ros
