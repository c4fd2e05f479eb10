#include "usv_fusion_ros/fusion_node.hpp"

#include <diagnostic_msgs/DiagnosticStatus.h>
#include <diagnostic_msgs/KeyValue.h>
#include <GeographicLib/UTMUPS.hpp>

#include <cmath>
#include <cstdio>
#include <string_view>

namespace usv_fusion_ros {

namespace {

constexpr const char* kInputNames[FusionNode::kNumInputs] = {"fix", "vel", "heading", "imu/data", "nmea_sentence"};

// roscpp's subscriber queues. The callbacks run inline, so a queue holds at most the message being
// handled; a backlog waits in the socket. Sized as a second of each sensor all the same.
constexpr std::uint32_t kImuQueue = 1000;
constexpr std::uint32_t kQueue = 100;
constexpr std::uint32_t kNmeaQueue = 1000;  // every sentence of a serial line, IMU included

void add(diagnostic_msgs::DiagnosticStatus& s, const std::string& key, const std::string& value) {
  diagnostic_msgs::KeyValue kv;
  kv.key = key;
  kv.value = value;
  s.values.push_back(kv);
}
void add(diagnostic_msgs::DiagnosticStatus& s, const std::string& key, std::uint64_t v) { add(s, key, std::to_string(v)); }
void add(diagnostic_msgs::DiagnosticStatus& s, const std::string& key, double v, const char* format = "%.6g") {
  char b[48];
  std::snprintf(b, sizeof b, format, v);
  add(s, key, std::string(b));
}

}  // namespace

FusionNode::Settings FusionNode::load(const ros::NodeHandle& pnh) {
  Settings s;
  load_params(pnh, s.engine, s.node);
  return s;
}

FusionNode::FusionNode(ros::NodeHandle nh, ros::NodeHandle pnh)
    : nh_(nh),
      pnh_(pnh),
      sensor_nh_(nh),
      settings_(load(pnh_)),
      engine_(settings_.engine),
      decoder_(usv_fusion::nmea::DecodeOptions{settings_.node.nmea_lenient_checksum}),
      mounts_(tf_buffer_, settings_.node.frames.base),
      grid_(settings_.node.frequency) {
  publish_config(pnh_, engine_.config());
  const auto& c = engine_.config();
  ROS_INFO("usv_fusion_node: odom frame '%s', base frame '%s', %.1f Hz, tf %s, heading convention %s, ENU origin %s",
           p_.frames.odom.c_str(), p_.frames.base.c_str(), p_.frequency, p_.publish_tf ? "on" : "off",
           p_.heading == HeadingConvention::enu ? "enu" : "compass",
           c.datum.use_configured ? ("the datum " + std::to_string(c.datum.lat_deg) + ", " + std::to_string(c.datum.lon_deg)).c_str()
                                  : "the first confirmed fix");

  odom_pub_ = nh_.advertise<nav_msgs::Odometry>("odometry/filtered", 50);
  fix_pub_ = nh_.advertise<sensor_msgs::NavSatFix>("fix/filtered", 50);
  diag_pub_ = nh_.advertise<diagnostic_msgs::DiagnosticArray>("/diagnostics", 10);  // as diagnostic_updater

  const auto hints = ros::TransportHints().tcpNoDelay();
  sensor_nh_.setCallbackQueue(&inline_queue_);
  fix_sub_ = sensor_nh_.subscribe("fix", kQueue, &FusionNode::on_fix, this, hints);
  vel_sub_ = sensor_nh_.subscribe("vel", kQueue, &FusionNode::on_vel, this, hints);
  heading_sub_ = sensor_nh_.subscribe("heading", kQueue, &FusionNode::on_heading, this, hints);
  imu_sub_ = sensor_nh_.subscribe("imu/data", kImuQueue, &FusionNode::on_imu, this, hints);
  if (p_.use_nmea_sentence)
    nmea_sub_ = sensor_nh_.subscribe("nmea_sentence", kNmeaQueue, &FusionNode::on_nmea, this, hints);

  // tf goes through the spinner thread, not inline: the node publishes /tf and /tf_static itself,
  // from inside its sensor callbacks, and roscpp delivers those to its own subscribers at once.
  // The tf2 buffer has its own lock.
  tf_static_sub_ = nh_.subscribe<tf2_msgs::TFMessage>(
      "/tf_static", 100, [this](const tf2_msgs::TFMessageConstPtr& m) { on_tf(m, true); }, ros::VoidConstPtr(), hints);

  started_ = ros::Time::now();  // zero under sim time before the first clock: set by the diagnostics
  diag_timer_ = nh_.createTimer(ros::Duration(p_.diagnostics_period_s), &FusionNode::on_diagnostics, this);

  if (p_.publish_map_tf) {
    geometry_msgs::TransformStamped t;
    t.header.stamp = ros::Time::now();
    t.header.frame_id = p_.map_frame;
    t.child_frame_id = p_.frames.odom;
    t.transform.rotation.w = 1.0;
    static_broadcaster_.sendTransform(t);
  }
}

// ---- inputs --------------------------------------------------------------------------------

void FusionNode::refuse(Input in, Refusal r, const char* detail) {
  ++counters_[in].refused[static_cast<std::size_t>(r)];
  ROS_WARN_THROTTLE(10.0, "usv_fusion_node: %s message refused (%s)%s%s", kInputNames[in], refusal_name(r),
                    detail ? ": " : "", detail ? detail : "");
}

template <class Sample> void FusionNode::push(Input in, const Sample& s) {
  engine_.push(s);
  ++counters_[in].pushed;
  maybe_publish();
}

void FusionNode::on_fix(const sensor_msgs::NavSatFixConstPtr& m) {
  auto& c = counters_[kFix];
  ++c.received;
  c.last_receipt = ros::Time::now();
  if (m->header.stamp.isZero()) return refuse(kFix, Refusal::no_stamp);
  usv_fusion::GpsFix f;
  if (const Refusal r = to_fix(*m, time_base_.to_engine(m->header.stamp), f); r != Refusal::none) return refuse(kFix, r);
  push(kFix, f);
}

void FusionNode::on_vel(const geometry_msgs::TwistStampedConstPtr& m) {
  auto& c = counters_[kVel];
  ++c.received;
  c.last_receipt = ros::Time::now();
  if (m->header.stamp.isZero()) return refuse(kVel, Refusal::no_stamp);
  usv_fusion::GpsVelocity v;
  if (const Refusal r = to_velocity(*m, time_base_.to_engine(m->header.stamp), v); r != Refusal::none)
    return refuse(kVel, r);
  push(kVel, v);
}

void FusionNode::on_heading(const geometry_msgs::QuaternionStampedConstPtr& m) {
  auto& c = counters_[kHeading];
  ++c.received;
  c.last_receipt = ros::Time::now();
  if (m->header.stamp.isZero()) return refuse(kHeading, Refusal::no_stamp);
  // A heading sensor's frame (nmea_navsat_driver: "gps") often has no tf: it is then taken as
  // aligned with the base frame (as navsat_transform does), counted and warned about.
  Eigen::Quaterniond mount;
  if (!this->mount(m->header.frame_id, c.last_receipt, mount)) {
    mount.setIdentity();
    ++c.assumed_aligned;
    ROS_WARN_ONCE("usv_fusion_node: no transform %s <- %s for the heading; taking the heading sensor as aligned with %s (%s)",
                  p_.frames.base.c_str(), m->header.frame_id.c_str(), p_.frames.base.c_str(), mounts_.error().c_str());
  }
  usv_fusion::CompassHeading h;
  const Refusal r = to_heading(*m, time_base_.to_engine(m->header.stamp), p_.heading, yaw_of(mount), h);
  if (r != Refusal::none) return refuse(kHeading, r);
  push(kHeading, h);
}

void FusionNode::on_imu(const sensor_msgs::ImuConstPtr& m) {
  auto& c = counters_[kImu];
  ++c.received;
  c.last_receipt = ros::Time::now();
  if (m->header.stamp.isZero()) return refuse(kImu, Refusal::no_stamp);
  Eigen::Quaterniond mount;
  if (!this->mount(m->header.frame_id, c.last_receipt, mount)) {
    c.missing_transform = p_.frames.base + " <- " + m->header.frame_id;
    return refuse(kImu, Refusal::no_transform, mounts_.error().c_str());
  }
  c.missing_transform.clear();
  usv_fusion::ImuSample s;
  bool orientation_invalid = false;
  if (const Refusal r = to_imu(*m, time_base_.to_engine(m->header.stamp), mount, s, &orientation_invalid);
      r != Refusal::none)
    return refuse(kImu, r);
  if (orientation_invalid) {
    ++c.orientation_invalid;
    ROS_WARN_THROTTLE(10.0, "usv_fusion_node: imu/data orientation is not a unit quaternion while its covariance "
                      "says it is given; using the rates and acceleration without it");
  }
  // The body yaw rate for the odometry's twist, with the variance the driver gave (0: unknown).
  const Eigen::Matrix3d r = mount.toRotationMatrix();
  const double var_zz = (r * Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(
                                 m->angular_velocity_covariance.data()) * r.transpose())(2, 2);
  yaw_rate_rps_ = s.gyro_rps.z();
  yaw_rate_var_ = var_zz > 0.0 && std::isfinite(var_zz) ? var_zz : kUnknownVariance;
  push(kImu, s);
}

void FusionNode::on_tf(const tf2_msgs::TFMessageConstPtr& m, bool is_static) {
  for (const auto& t : m->transforms) {
    try {
      tf_buffer_.setTransform(t, is_static ? "tf_static" : "tf", is_static);
    } catch (const tf2::TransformException& e) {
      ROS_WARN_THROTTLE(10.0, "usv_fusion_node: a transform on %s was refused by tf2: %s", is_static ? "/tf_static" : "/tf",
                        e.what());
    }
  }
}

bool FusionNode::mount(const std::string& frame, const ros::Time& now, Eigen::Quaterniond& q) {
  if (mounts_.rotation(frame, now, q)) return true;
  if (!want_dynamic_tf_) {
    // Not on /tf_static (yet): read /tf as well from now on. Subscribing talks to the master, so it
    // is done from the spinner thread, not here in the network thread.
    want_dynamic_tf_ = true;
    ROS_INFO("usv_fusion_node: no transform %s <- %s on /tf_static; reading /tf too", p_.frames.base.c_str(), frame.c_str());
    tf_subscribe_timer_ = nh_.createWallTimer(
        ros::WallDuration(0.001),
        [this](const ros::WallTimerEvent&) {
          tf_sub_ = nh_.subscribe<tf2_msgs::TFMessage>(
              "/tf", 1000, [this](const tf2_msgs::TFMessageConstPtr& msg) { on_tf(msg, false); }, ros::VoidConstPtr(),
              ros::TransportHints().tcpNoDelay());
        },
        true);
  }
  return false;
}

void FusionNode::on_nmea(const std_msgs::StringConstPtr& m) {
  auto& c = counters_[kNmea];
  ++c.received;
  c.last_receipt = ros::Time::now();
  // std_msgs/String has no header: the receive time is the sentence's stamp (as for a serial line).
  if (c.last_receipt.isZero()) return refuse(kNmea, Refusal::no_stamp);
  const auto r = decoder_.decode(std::string_view(m->data), time_base_.to_engine(c.last_receipt));
  if (!r.ok()) {
    ROS_WARN_THROTTLE(10.0, "usv_fusion_node: nmea_sentence rejected by the decoder (%s): %s",
                      usv_fusion::nmea::to_string(r.error), m->data.c_str());
    return;  // counted by the decoder, reported in diagnostics
  }
  for (int i = 0; i < r.count; ++i) {
    engine_.push(r.samples[static_cast<std::size_t>(i)]);
    ++c.pushed;
  }
  maybe_publish();
}

// ---- outputs -------------------------------------------------------------------------------

void FusionNode::maybe_publish() {
  if (!engine_.initialised()) return;
  const double t = engine_.time();
  if (have_tick_ && t < last_published_t_) have_tick_ = false;  // the engine's time went back (new time base)
  if (have_tick_ && grid_.interval(t) < next_tick_) return;
  engine_.settle();  // late fixes replayed into the engine once, not per read
  const usv_fusion::NavState s = engine_.state();
  if (!s.valid()) return;
  publish(s);
  have_tick_ = true;
  last_published_t_ = t;
  next_tick_ = grid_.interval(t) + 1;
}

void FusionNode::publish(const usv_fusion::NavState& s) {
  const ros::Time stamp = time_base_.to_ros(s.t);
  const bool imu_ok = (s.flags & usv_fusion::kNavImuOk) != 0;
  const double rate = imu_ok ? yaw_rate_rps_ - s.yaw_rate_bias_rps : 0.0;
  to_odometry(s, stamp, p_.frames, rate, imu_ok ? yaw_rate_var_ : kUnknownVariance, odom_msg_);
  odom_pub_.publish(odom_msg_);
  if (p_.publish_tf) {
    to_transform(s, stamp, p_.frames, tf_msg_);
    tf_broadcaster_.sendTransform(tf_msg_);
  }
  to_navsatfix(s, stamp, p_.frames.base, fix_msg_);
  fix_pub_.publish(fix_msg_);
  ++published_;
  if (p_.publish_utm_tf) publish_static_frames(s);
}

void FusionNode::publish_static_frames(const usv_fusion::NavState& s) {
  const std::pair<double, double> origin{s.origin_lat_deg, s.origin_lon_deg};
  if (static_origin_ && *static_origin_ == origin) return;
  static_origin_ = origin;
  int zone = 0;
  bool north = true;
  double x = 0, y = 0, gamma_deg = 0, k = 0;
  try {
    GeographicLib::UTMUPS::Forward(origin.first, origin.second, zone, north, x, y, gamma_deg, k);
  } catch (const std::exception& e) {
    ROS_ERROR("usv_fusion_node: no UTM coordinates for the origin %.7f, %.7f: %s", origin.first, origin.second, e.what());
    return;
  }
  // The ENU frame's x axis is true East; UTM's y axis is grid North, which lies gamma clockwise of
  // true North. So map is utm turned by +gamma (counter-clockwise), placed at the origin.
  geometry_msgs::TransformStamped t;
  t.header.stamp = time_base_.to_ros(s.t);
  t.header.frame_id = p_.utm_frame;
  t.child_frame_id = p_.map_frame;
  t.transform.translation.x = x;
  t.transform.translation.y = y;
  t.transform.rotation = yaw_quaternion(usv_fusion::deg2rad(gamma_deg));
  static_broadcaster_.sendTransform(t);
  ROS_INFO("usv_fusion_node: %s -> %s: UTM zone %d%s, E %.3f N %.3f, convergence %.4f deg, scale %.6f",
           p_.utm_frame.c_str(), p_.map_frame.c_str(), zone, north ? "N" : "S", x, y, gamma_deg, k);
}

// ---- diagnostics ---------------------------------------------------------------------------

void FusionNode::on_diagnostics(const ros::TimerEvent&) {
  std::lock_guard<std::recursive_mutex> lock(mutex_);
  diagnostic_msgs::DiagnosticArray a;
  const ros::Time now = ros::Time::now();
  a.header.stamp = now;
  fill_diagnostics(a, now);
  diag_pub_.publish(a);
}

void FusionNode::fill_diagnostics(diagnostic_msgs::DiagnosticArray& out, const ros::Time& now) {
  using diagnostic_msgs::DiagnosticStatus;
  const auto& cfg = engine_.config();
  const auto& k = engine_.counters();
  const std::string hw = ros::this_node::getName();
  // As diagnostic_updater names them ("<node>: <task>"), so that two instances do not collide.
  const std::string prefix = hw.substr(hw.empty() || hw[0] != '/' ? 0 : 1) + ": ";
  if (started_.isZero()) started_ = now;

  // The engine's flags at the current time: its timeouts run on while no sample arrives (past
  // timing.max_horizon_s the state is flagged stale, not predicted).
  usv_fusion::NavState s = engine_.state();
  double age = 0.0;
  if (time_base_.set()) {
    const double t_now = (now - time_base_.to_ros(0.0)).toSec();
    age = t_now - engine_.time();
    if (age > 0.0) s = engine_.state_at(t_now);
  }

  DiagnosticStatus f;
  f.name = prefix + "filter";
  f.hardware_id = hw;
  if (!engine_.initialised()) {
    f.level = DiagnosticStatus::WARN;
    f.message = "initialising: waiting for confirmed fixes and a heading";
  } else if (s.flags & usv_fusion::kNavStale) {
    f.level = DiagnosticStatus::ERROR;
    f.message = "stale: no sample for " + std::to_string(age) + " s (beyond timing.max_horizon_s)";
  } else if (!s.valid()) {
    f.level = DiagnosticStatus::ERROR;
    f.message = "no valid state";
  } else if (s.flags & usv_fusion::kNavFault) {
    f.level = DiagnosticStatus::ERROR;
    f.message = "filter fault since the last initialisation";
  } else if (k.out_of_order + k.time_suspect > dropped_at_last_report_) {
    f.level = DiagnosticStatus::WARN;
    f.message = std::to_string(k.out_of_order + k.time_suspect - dropped_at_last_report_) +
                " samples dropped for their time since the last report (out_of_order, time_suspect: more than "
                "timing.backward_tolerance_s older than the filter, or an unconfirmed jump)";
  } else if (s.dead_reckoning()) {
    f.level = DiagnosticStatus::WARN;
    f.message = "dead reckoning: no GPS fix used within gps.timeout_s";
  } else if (!(s.flags & usv_fusion::kNavCompassAided) || !(s.flags & usv_fusion::kNavImuOk)) {
    f.level = DiagnosticStatus::WARN;
    f.message = std::string("GPS aided") + ((s.flags & usv_fusion::kNavCompassAided) ? "" : ", no heading used within compass.timeout_s") +
                ((s.flags & usv_fusion::kNavImuOk) ? "" : ", no IMU within imu.timeout_s");
  } else {
    f.level = DiagnosticStatus::OK;
    f.message = "GPS aided, heading aided, IMU ok";
  }
  add(f, "initialised", std::string(s.valid() ? "true" : "false"));
  add(f, "gps_aided", std::string((s.flags & usv_fusion::kNavGpsAided) ? "true" : "false"));
  add(f, "compass_aided", std::string((s.flags & usv_fusion::kNavCompassAided) ? "true" : "false"));
  add(f, "imu_ok", std::string((s.flags & usv_fusion::kNavImuOk) ? "true" : "false"));
  add(f, "dead_reckoning", std::string(s.dead_reckoning() ? "true" : "false"));
  add(f, "fault", std::string((s.flags & usv_fusion::kNavFault) ? "true" : "false"));
  add(f, "stale", std::string((s.flags & usv_fusion::kNavStale) ? "true" : "false"));
  add(f, "flags", static_cast<std::uint64_t>(s.flags));
  add(f, "seconds_since_last_sample", age);
  add(f, "std_east_m", s.std_east_m);
  add(f, "std_north_m", s.std_north_m);
  add(f, "std_ve_mps", s.std_ve_mps);
  add(f, "std_vn_mps", s.std_vn_mps);
  add(f, "std_heading_deg", s.std_heading_deg);
  add(f, "accel_bias_x_mps2", s.accel_bias_mps2.x());
  add(f, "accel_bias_y_mps2", s.accel_bias_mps2.y());
  add(f, "yaw_rate_bias_rps", s.yaw_rate_bias_rps);
  add(f, "origin_lat_deg", s.origin_lat_deg, "%.10f");
  add(f, "origin_lon_deg", s.origin_lon_deg, "%.10f");
  add(f, "published", published_);
  add(f, "callbacks_not_run", inline_queue_.not_run());
  // The engine's counters: every sample it was given is in exactly one of the first group.
  add(f, "samples", k.samples());
  for (const usv_fusion::CounterInfo& c : usv_fusion::kOutcomes) add(f, c.name, k.*c.field);
  for (const usv_fusion::CounterInfo& c : usv_fusion::kEvents) add(f, c.name, k.*c.field);
  dropped_at_last_report_ = k.out_of_order + k.time_suspect;
  out.status.push_back(f);

  // One status per input topic: rate, age, refusals. Its timeout is the library's for that sensor.
  const double timeouts[kNumInputs] = {cfg.gps.timeout_s, cfg.gps.timeout_s, cfg.compass.timeout_s, cfg.imu.timeout_s,
                                       cfg.gps.timeout_s};
  for (std::size_t i = 0; i < kNumInputs; ++i) {
    if (i == kNmea && !p_.use_nmea_sentence) continue;
    auto& c = counters_[i];
    DiagnosticStatus t;
    t.name = prefix + kInputNames[i];
    t.hardware_id = hw;
    const double rate = static_cast<double>(c.received - c.received_at_last_report) / p_.diagnostics_period_s;
    c.received_at_last_report = c.received;
    const double since = c.received ? (now - c.last_receipt).toSec() : -1.0;
    // Every condition that holds is in the message; the level is the worst of them.
    t.level = DiagnosticStatus::OK;
    std::string msg;
    auto warn = [&](const std::string& m) {
      t.level = DiagnosticStatus::WARN;
      msg += (msg.empty() ? "" : "; ") + m;
    };
    const double waited = (now - started_).toSec();
    if (c.received == 0 && waited > timeouts[i])
      warn("no message since the node started " + std::to_string(waited) + " s ago (timeout " +
           std::to_string(timeouts[i]) + " s)");
    else if (c.received > 0 && since > timeouts[i])
      warn("timeout: no message for " + std::to_string(since) + " s");
    if (!c.missing_transform.empty())
      warn("no transform " + c.missing_transform + " in tf: its messages are refused (publish the sensor's mounting, "
           "e.g. a static_transform_publisher)");
    if (c.refused_total() > 0) warn("some messages refused");
    if (c.orientation_invalid > 0)
      warn(std::to_string(c.orientation_invalid) + " orientations not a unit quaternion (rates and acceleration used)");
    if (msg.empty()) msg = c.received == 0 ? "waiting for the first message" : "receiving";
    t.message = msg;
    add(t, "topic", nh_.resolveName(kInputNames[i]));
    add(t, "rate_hz", rate);
    add(t, "seconds_since_last", since);
    add(t, "received", c.received);
    add(t, "pushed", c.pushed);
    add(t, "refused", c.refused_total());
    if (i == kHeading) add(t, "frame_assumed_aligned", c.assumed_aligned);
    if (i == kImu) {
      add(t, "orientation_invalid", c.orientation_invalid);
      add(t, "missing_transform", c.missing_transform);
    }
    for (std::size_t r = 1; r < kNumRefusals; ++r)
      add(t, std::string("refused_") + refusal_name(static_cast<Refusal>(r)), c.refused[r]);
    if (i == kNmea) {
      const auto& d = decoder_.counters();
      add(t, "sentences_accepted", d.accepted_total());
      add(t, "sentences_rejected", d.rejected_total());
      add(t, "sentences_without_sample", d.no_sample);
    }
    out.status.push_back(t);
  }
}

}  // namespace usv_fusion_ros
