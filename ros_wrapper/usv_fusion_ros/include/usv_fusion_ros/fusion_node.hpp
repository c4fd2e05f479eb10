#pragma once
// usv_fusion_node: the ROS 1 front end of FusionEngine. It subscribes to the sensors' messages,
// translates them into samples (conversions.hpp) and pushes them, stamped by their headers; it
// translates the engine's NavState into odometry, tf and a fused NavSatFix; it reports the
// engine's health on /diagnostics. Every estimation decision is the library's.
//
// Output timing: the odometry is published from the callback of the sample whose stamp crosses
// the next point of the ~frequency grid (so with a 1 kHz IMU it is 50 Hz, and it leaves the node
// within the IMU callback that completes it). The stamp is the engine's time, i.e. the stamp of
// the newest sample it includes; nothing is predicted ahead of the data. The sensor callbacks
// run in roscpp's network thread as messages arrive (inline_callback_queue.hpp).
#include <diagnostic_msgs/DiagnosticArray.h>
#include <geometry_msgs/QuaternionStamped.h>
#include <geometry_msgs/TwistStamped.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/NavSatFix.h>
#include <std_msgs/String.h>
#include <tf2_ros/static_transform_broadcaster.h>
#include <tf2_ros/transform_broadcaster.h>
#include <tf2_msgs/TFMessage.h>
#include <tf2_ros/buffer.h>

#include <array>
#include <cstdint>
#include <mutex>
#include <optional>
#include <string>

#include <usv_fusion/core/time_grid.hpp>
#include <usv_fusion/engine.hpp>
#include <usv_fusion/nmea/decoder.hpp>

#include "usv_fusion_ros/conversions.hpp"
#include "usv_fusion_ros/inline_callback_queue.hpp"
#include "usv_fusion_ros/mount_lookup.hpp"
#include "usv_fusion_ros/params.hpp"
#include "usv_fusion_ros/time_base.hpp"

namespace usv_fusion_ros {

/// What happened to the messages of one input topic. received = pushed + sum(refused).
struct TopicCounters {
  std::uint64_t received = 0;
  std::uint64_t pushed = 0;  // samples handed to the engine (which counts each one itself)
  std::array<std::uint64_t, kNumRefusals> refused{};
  std::uint64_t assumed_aligned = 0;  // heading: used without a tf for its frame (taken as the base frame)
  std::uint64_t orientation_invalid = 0;  // imu: rates and acceleration used, the orientation not (not a unit quaternion)
  std::string missing_transform;      // "base <- frame" while a frame's messages are refused for want of it
  ros::Time last_receipt;    // ROS time of the last message
  std::uint64_t received_at_last_report = 0;
  std::uint64_t refused_total() const {
    std::uint64_t n = 0;
    for (auto v : refused) n += v;
    return n;
  }
};

class FusionNode {
 public:
  enum Input : std::size_t { kFix = 0, kVel, kHeading, kImu, kNmea, kNumInputs };

  /// Reads the parameters (throws usv_fusion::ConfigError / std::invalid_argument on a bad one),
  /// advertises and subscribes.
  FusionNode(ros::NodeHandle nh, ros::NodeHandle pnh);

  const usv_fusion::FusionEngine& engine() const { return engine_; }

 private:
  void on_fix(const sensor_msgs::NavSatFixConstPtr& m);
  void on_vel(const geometry_msgs::TwistStampedConstPtr& m);
  void on_heading(const geometry_msgs::QuaternionStampedConstPtr& m);
  void on_imu(const sensor_msgs::ImuConstPtr& m);
  void on_nmea(const std_msgs::StringConstPtr& m);
  void on_tf(const tf2_msgs::TFMessageConstPtr& m, bool is_static);
  /// The rotation base <- frame, from tf; false (and /tf subscribed from then on) when unknown.
  bool mount(const std::string& frame, const ros::Time& now, Eigen::Quaterniond& q);
  void on_diagnostics(const ros::TimerEvent&);

  void refuse(Input in, Refusal r, const char* detail = nullptr);
  template <class Sample> void push(Input in, const Sample& s);
  void maybe_publish();
  void publish(const usv_fusion::NavState& s);
  void publish_static_frames(const usv_fusion::NavState& s);
  void fill_diagnostics(diagnostic_msgs::DiagnosticArray& out, const ros::Time& now);

  struct Settings {
    usv_fusion::EngineConfig engine;
    NodeParams node;
  };
  static Settings load(const ros::NodeHandle& pnh);

  ros::NodeHandle nh_, pnh_;
  std::recursive_mutex mutex_;          // the sensor callbacks (network thread) vs the diagnostics timer
  InlineCallbackQueue inline_queue_{mutex_};
  ros::NodeHandle sensor_nh_;           // nh_ with inline_queue_: sensor callbacks run on receipt
  Settings settings_;
  const NodeParams& p_ = settings_.node;
  usv_fusion::FusionEngine engine_;
  usv_fusion::nmea::SampleDecoder decoder_;
  TimeBase time_base_;

  // Sensor mounts. /tf_static is always read; /tf only once a sensor frame is not found there
  // (so the node does not read its own odom -> base_link at 50 Hz for nothing).
  tf2_ros::Buffer tf_buffer_;
  ros::Subscriber tf_static_sub_, tf_sub_;
  ros::WallTimer tf_subscribe_timer_;
  bool want_dynamic_tf_ = false;
  tf2_ros::TransformBroadcaster tf_broadcaster_;
  tf2_ros::StaticTransformBroadcaster static_broadcaster_;
  MountLookup mounts_;

  ros::Publisher odom_pub_, fix_pub_, diag_pub_;
  ros::Subscriber fix_sub_, vel_sub_, heading_sub_, imu_sub_, nmea_sub_;
  ros::Timer diag_timer_;

  std::array<TopicCounters, kNumInputs> counters_{};
  std::uint64_t published_ = 0;
  ros::Time started_;  // when the node began to wait for its topics (sim time: the first clock)
  std::uint64_t dropped_at_last_report_ = 0;  // out_of_order + time_suspect at the last diagnostics

  // Output grid: publish when the engine's time reaches grid point next_tick_.
  usv_fusion::TimeGrid grid_;  // at ~frequency
  bool have_tick_ = false;
  std::int64_t next_tick_ = 0;
  double last_published_t_ = 0.0;

  // The last IMU yaw rate in the base frame (the NavState carries no rate) and its variance.
  double yaw_rate_rps_ = 0.0;
  double yaw_rate_var_ = kUnknownVariance;

  // ENU origin for which the static utm/map frames were published.
  std::optional<std::pair<double, double>> static_origin_;

  nav_msgs::Odometry odom_msg_;
  geometry_msgs::TransformStamped tf_msg_;
  sensor_msgs::NavSatFix fix_msg_;
};

}  // namespace usv_fusion_ros
