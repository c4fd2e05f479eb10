// The rostest's test node (test/usv_fusion_node.test). It owns the clock: it replays a simulated
// run (replay_scenario.hpp) under sim time, faster than real time, as the messages drivers
// publish (NavSatFix, TwistStamped, QuaternionStamped, Imu, and raw NMEA strings), to four
// usv_fusion_node instances, and checks what comes back:
//   a: IMU in base_link, ENU heading, NO_FIX fixes mixed in, datum by ~datum_latitude/longitude,
//      tf and the REP-105 frames on, output at every sample (~frequency 1000)
//                                                         -> accuracy, NEES, frames, tf, NO_FIX
//   b: as a, but the IMU in a rotated, upside-down imu_link (static tf), nmea_navsat_driver's
//      compass heading, datum by the ~datum section          -> the same answer as a
//   c: as a, but no datum, default 50 Hz                  -> origin at the first confirmed fix, rate
//   d: the raw sentences only (~use_nmea_sentence)         -> accuracy through the library's parser;
//      a few IMU messages in a frame without tf on its (otherwise unused) IMU topic
//                                                         -> refused, the transform named in diagnostics
//   e: as c, but every IMU message has a zero quaternion, and a 30 s GPS outage
//                                                         -> rates used; fix/filtered NO_FIX in the outage
// Pacing (lockstep): every message has its own stamp; after each one the test waits until a and b
// have published the odometry that includes it, and c every 20 ms of sim time (d, whose stamps
// are its receive clock, within one 50 Hz step of the clock: kDLagS). So a loaded
// machine slows the replay down instead of reordering or dropping messages, and a and b see the
// same sequence: their answers must agree to rounding.
#include <diagnostic_msgs/DiagnosticArray.h>
#include <geometry_msgs/QuaternionStamped.h>
#include <geometry_msgs/TwistStamped.h>
#include <gtest/gtest.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/NavSatFix.h>
#include <std_msgs/String.h>
#include <tf2_msgs/TFMessage.h>
#include <tf2_ros/static_transform_broadcaster.h>

#include <GeographicLib/UTMUPS.hpp>

#include <Eigen/Geometry>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <algorithm>
#include <map>
#include <set>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <usv_fusion/engine/config/engine_config.hpp>
#include <usv_fusion/core/geodesy.hpp>

#include "replay_scenario.hpp"

namespace uf = usv_fusion;
using usv_fusion_ros::test::ReplayRecord;

namespace {

constexpr double kT0 = 1000.0;        // sim clock at the start of the scenario [s]
constexpr double kSettleS = 30.0;     // errors are scored from this long after the first output
constexpr double kMaxSpeedup = 20.0;  // never replay faster than this (not absurdly fast)
constexpr double kLockstepTimeoutS = 20.0;
constexpr double kDLagS = 0.021;      // d (receive-clock stamps) is kept this close to the clock
constexpr double kHeadingDelayS = 0.003;  // heading stamps trail the measurement (own stamps, no ties)
constexpr double kVelDelayS = 0.001;      // the velocity (RMC) arrives after the fix (GGA)
const char* const kNodes[] = {"a", "b", "c", "d", "e"};
// e's GPS outage: no fix message in [kOutageStartS, kOutageEndS) of scenario time.
constexpr double kOutageStartS = 100.0;
constexpr double kOutageEndS = 130.0;
constexpr int kGhostImu = 5;  // IMU messages sent to d in a frame without tf
bool in_outage(double t) { return t >= kOutageStartS && t < kOutageEndS; }

ros::Time stamp_of(double t) { return ros::Time(kT0 + t); }
double t_of(const ros::Time& s) { return s.toSec() - kT0; }

// imu_link in base_link: turned 90 deg to port and upside down (lever arm given, not used).
Eigen::Quaterniond q_base_imu() {
  return Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()) *
                            Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()));
}

geometry_msgs::Quaternion msg(const Eigen::Quaterniond& q) {
  geometry_msgs::Quaternion m;
  m.w = q.w(), m.x = q.x(), m.y = q.y(), m.z = q.z();
  return m;
}
geometry_msgs::Vector3 msg(const Eigen::Vector3d& v) {
  geometry_msgs::Vector3 m;
  m.x = v.x(), m.y = v.y(), m.z = v.z();
  return m;
}
void put(boost::array<double, 9>& out, const Eigen::Matrix3d& c) {
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) out[3 * i + j] = c(i, j);
}
double yaw_of(const geometry_msgs::Quaternion& q) {
  return std::atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z));
}

struct NodeOutput {
  std::vector<nav_msgs::Odometry> odom;
  std::vector<sensor_msgs::NavSatFix> fix;
  std::map<std::string, diagnostic_msgs::DiagnosticStatus> diag;  // by status name less "<node>: ", the latest
  ros::Time diag_stamp;
  std::vector<double> diag_times;  // sim time of every diagnostics message of the node
  std::vector<std::string> misnamed;  // statuses of the node (by hardware_id) not named "<node>: ..."
  double last_odom_t = -1e9;
};

double value(const diagnostic_msgs::DiagnosticStatus& s, const std::string& key) {
  for (const auto& kv : s.values)
    if (kv.key == key) return std::stod(kv.value);
  ADD_FAILURE() << "diagnostics '" << s.name << "' has no key '" << key << "'";
  return std::nan("");
}

/// What the test sent, per topic.
struct Sent {
  std::uint64_t imu = 0, fix = 0, good_fix = 0, no_fix = 0, vel = 0, heading = 0, sentences = 0;
  std::vector<std::pair<double, double>> good_fixes;  // lat, lon of every fix with a position, in order
  double end_t = 0;
  double wall_s = 0;
  std::uint64_t lockstep_timeouts = 0;
};

/// The whole replay, run once for all the tests below.
class Replay {
 public:
  Replay() : sim_(usv_fusion_ros::test::replay_scenario(), usv_fusion_ros::test::replay_sim_config(), 0) {}

  void run() {
    ros::NodeHandle nh, pnh("~");
    pnh.param("datum_latitude", datum_lat_, 0.0);
    pnh.param("datum_longitude", datum_lon_, 0.0);
    clock_pub_ = nh.advertise<rosgraph_msgs::Clock>("/clock", 1000);
    imu_pub_ = nh.advertise<sensor_msgs::Imu>("/sim/imu", 1000);
    imu_rot_pub_ = nh.advertise<sensor_msgs::Imu>("/sim/imu_rotated", 1000);
    fix_pub_ = nh.advertise<sensor_msgs::NavSatFix>("/sim/fix", 100);
    vel_pub_ = nh.advertise<geometry_msgs::TwistStamped>("/sim/vel", 100);
    heading_pub_ = nh.advertise<geometry_msgs::QuaternionStamped>("/sim/heading", 100);
    heading_compass_pub_ = nh.advertise<geometry_msgs::QuaternionStamped>("/sim/heading_compass", 100);
    nmea_pub_ = nh.advertise<std_msgs::String>("/sim/nmea", 1000);
    imu_zero_q_pub_ = nh.advertise<sensor_msgs::Imu>("/sim/imu_zero_q", 1000);
    fix_outage_pub_ = nh.advertise<sensor_msgs::NavSatFix>("/sim/fix_outage", 100);
    ghost_imu_pub_ = nh.advertise<sensor_msgs::Imu>("/d/unused/imu", 100);
    const auto hints = ros::TransportHints().tcpNoDelay();
    for (const char* n : kNodes) {
      const std::string k = n;
      subs_.push_back(nh.subscribe<nav_msgs::Odometry>(
          "/" + k + "/odometry/filtered", 100000, [this, k](const nav_msgs::OdometryConstPtr& m) { on_odom(k, m); },
          ros::VoidConstPtr(), hints));
      subs_.push_back(nh.subscribe<sensor_msgs::NavSatFix>(
          "/" + k + "/fix/filtered", 100000, [this, k](const sensor_msgs::NavSatFixConstPtr& m) { on_fix(k, m); },
          ros::VoidConstPtr(), hints));
    }
    subs_.push_back(nh.subscribe("/diagnostics", 1000, &Replay::on_diag, this, hints));
    subs_.push_back(nh.subscribe("/tf", 100000, &Replay::on_tf, this, hints));
    subs_.push_back(nh.subscribe("/tf_static", 100, &Replay::on_tf_static, this, hints));

    ros::AsyncSpinner spinner(1);
    spinner.start();
    publish_clock(0.0);

    // The IMU's mounting, for node b.
    tf2_ros::StaticTransformBroadcaster static_tf;
    geometry_msgs::TransformStamped mount;
    mount.header.stamp = stamp_of(0.0);
    mount.header.frame_id = "base_link";
    mount.child_frame_id = "imu_link";
    mount.transform.translation.x = 0.3;
    mount.transform.translation.y = -0.1;
    mount.transform.translation.z = 0.4;
    mount.transform.rotation = msg(q_base_imu());
    static_tf.sendTransform(mount);

    wait_for_connections();
    replay();
    finish();
    spinner.stop();
  }

  // ---- results, read by the tests ----
  const uf::sim::Simulator& sim() const { return sim_; }
  const NodeOutput& out(const std::string& k) const { return out_.at(k); }
  const Sent& sent() const { return sent_; }
  const std::vector<geometry_msgs::TransformStamped>& tf() const { return tf_; }
  const std::vector<geometry_msgs::TransformStamped>& tf_static() const { return tf_static_; }
  double datum_lat() const { return datum_lat_; }
  double datum_lon() const { return datum_lon_; }

 private:
  void on_odom(const std::string& k, const nav_msgs::OdometryConstPtr& m) {
    std::lock_guard<std::mutex> l(mu_);
    auto& o = out_[k];
    o.odom.push_back(*m);
    o.last_odom_t = t_of(m->header.stamp);
    cv_.notify_all();
  }
  void on_fix(const std::string& k, const sensor_msgs::NavSatFixConstPtr& m) {
    std::lock_guard<std::mutex> l(mu_);
    out_[k].fix.push_back(*m);
  }
  void on_diag(const diagnostic_msgs::DiagnosticArrayConstPtr& m) {
    std::lock_guard<std::mutex> l(mu_);
    for (const char* n : kNodes) {
      const std::string prefix = std::string(n) + "/fusion: ";  // diagnostic_updater's "<node>: <task>"
      bool any = false;
      for (const auto& s : m->status) {
        const bool named = s.name.compare(0, prefix.size(), prefix) == 0;
        if (s.hardware_id == std::string("/") + n + "/fusion" && !named) out_[n].misnamed.push_back(s.name);
        if (!named) continue;
        out_[n].diag[s.name.substr(prefix.size())] = s;
        any = true;
      }
      if (any) {
        out_[n].diag_stamp = m->header.stamp;
        out_[n].diag_times.push_back(t_of(m->header.stamp));
      }
    }
    cv_.notify_all();
  }
  void on_tf(const tf2_msgs::TFMessageConstPtr& m) {
    std::lock_guard<std::mutex> l(mu_);
    for (const auto& t : m->transforms) tf_.push_back(t);
  }
  void on_tf_static(const tf2_msgs::TFMessageConstPtr& m) {
    std::lock_guard<std::mutex> l(mu_);
    for (const auto& t : m->transforms) tf_static_.push_back(t);
  }

  void publish_clock(double t) {
    last_clock_.clock = stamp_of(t);
    clock_pub_.publish(last_clock_);
  }

  void wait_for_connections() {
    struct Need {
      ros::Publisher* pub;
      std::uint32_t n;
    };
    // subscribers per topic: a, c (imu); b (imu_rotated); a, b, c (fix, vel); a, c (heading) ...
    const Need needs[] = {{&imu_pub_, 2}, {&imu_rot_pub_, 1}, {&fix_pub_, 3}, {&vel_pub_, 4},
                          {&heading_pub_, 3}, {&heading_compass_pub_, 1}, {&nmea_pub_, 1},
                          {&imu_zero_q_pub_, 1}, {&fix_outage_pub_, 1}, {&ghost_imu_pub_, 1}};
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(120);
    for (;;) {
      bool ok = true;
      for (const auto& n : needs) ok = ok && n.pub->getNumSubscribers() >= n.n;
      for (const auto& s : subs_) ok = ok && s.getNumPublishers() >= 1;
      if (ok) break;
      if (std::chrono::steady_clock::now() > until) {
        ADD_FAILURE() << "the nodes did not connect within 120 s";
        break;
      }
      publish_clock(0.0);
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    // Let the latched static tf reach every node's listener before the first IMU message.
    for (int i = 0; i < 40; ++i) {
      publish_clock(0.0);
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
  }

  sensor_msgs::Imu imu_msg(const uf::ImuSample& s, double t, const std::string& frame, const Eigen::Quaterniond& q_frame_base) {
    // q_frame_base rotates base vectors into `frame` (identity for base_link).
    const Eigen::Matrix3d r = q_frame_base.toRotationMatrix();
    sensor_msgs::Imu m;
    m.header.stamp = stamp_of(t);
    m.header.frame_id = frame;
    m.linear_acceleration = msg(Eigen::Vector3d(r * s.accel_mps2));
    m.angular_velocity = msg(Eigen::Vector3d(r * s.gyro_rps));
    m.orientation = msg(*s.orientation * q_frame_base.conjugate());  // R_enu_frame = R_enu_base R_base_frame
    const auto& ip = usv_fusion_ros::test::replay_sim_config().imu;
    put(m.linear_acceleration_covariance,
        r * Eigen::Matrix3d::Identity() * (ip.accel_sigma_mps2 * ip.accel_sigma_mps2) * r.transpose());
    put(m.angular_velocity_covariance,
        r * Eigen::Matrix3d::Identity() * (ip.gyro_sigma_rps * ip.gyro_sigma_rps) * r.transpose());
    const double pr = uf::deg2rad(ip.pitch_roll_sigma_deg), yw = uf::deg2rad(ip.yaw_sigma_deg);
    put(m.orientation_covariance, Eigen::Vector3d(pr * pr, pr * pr, yw * yw).asDiagonal());
    return m;
  }

  void publish_samples(const ReplayRecord& r) {
    for (const auto& sample : r.samples) {
      if (const auto* i = std::get_if<uf::ImuSample>(&sample)) {
        imu_pub_.publish(imu_msg(*i, r.t, "base_link", Eigen::Quaterniond::Identity()));
        {
          // What some drivers send without an orientation filter: zeros, the covariance not -1.
          auto z = imu_msg(*i, r.t, "base_link", Eigen::Quaterniond::Identity());
          z.orientation.w = z.orientation.x = z.orientation.y = z.orientation.z = 0.0;
          imu_zero_q_pub_.publish(z);
        }
        imu_rot_pub_.publish(imu_msg(*i, r.t, "imu_link", q_base_imu().conjugate()));
        ++sent_.imu;
        lockstep({"a", "b"}, r.t);
      } else if (const auto* f = std::get_if<uf::GpsFix>(&sample)) {
        if (f->origin != uf::Origin::gga) continue;  // one NavSatFix per epoch, from GGA (nmea_navsat_driver)
        sensor_msgs::NavSatFix m;
        m.header.stamp = stamp_of(r.t);
        m.header.frame_id = "gps";
        m.status.status = f->has_position() ? sensor_msgs::NavSatStatus::STATUS_FIX : sensor_msgs::NavSatStatus::STATUS_NO_FIX;
        m.status.service = sensor_msgs::NavSatStatus::SERVICE_GPS;
        m.latitude = f->lat_deg;
        m.longitude = f->lon_deg;
        m.altitude = f->alt_m.value_or(0.0);
        const double sd = usv_fusion_ros::test::replay_sim_config().gps.sigma_per_axis_m * f->hdop.value_or(1.0);
        m.position_covariance = {sd * sd, 0, 0, 0, sd * sd, 0, 0, 0, 16.0};
        m.position_covariance_type = sensor_msgs::NavSatFix::COVARIANCE_TYPE_APPROXIMATED;
        fix_pub_.publish(m);
        if (!in_outage(r.t)) fix_outage_pub_.publish(m);
        ++sent_.fix;
        if (f->has_position()) {
          ++sent_.good_fix;
          sent_.good_fixes.emplace_back(f->lat_deg, f->lon_deg);
        }
        lockstep({"a", "b"}, r.t);
      } else if (const auto* v = std::get_if<uf::GpsVelocity>(&sample)) {
        geometry_msgs::TwistStamped m;  // nmea_navsat_driver: linear.x East, linear.y North
        m.header.stamp = stamp_of(r.t + kVelDelayS);
        m.header.frame_id = "gps";
        const double c = uf::deg2rad(v->course_true_deg.value_or(0.0));
        m.twist.linear.x = v->speed_mps * std::sin(c);
        m.twist.linear.y = v->speed_mps * std::cos(c);
        vel_pub_.publish(m);
        ++sent_.vel;
        lockstep({"a", "b"}, r.t + kVelDelayS);
      } else if (const auto* h = std::get_if<uf::CompassHeading>(&sample)) {
        const double true_deg = uf::true_heading_deg(*h, 0.0);
        geometry_msgs::QuaternionStamped m;
        m.header.stamp = stamp_of(r.t + kHeadingDelayS);
        m.header.frame_id = "gps";  // no tf for it: the node takes it as aligned with base_link
        m.quaternion = msg(Eigen::Quaterniond(Eigen::AngleAxisd(uf::heading_deg_to_yaw(true_deg), Eigen::Vector3d::UnitZ())));
        heading_pub_.publish(m);
        // nmea_navsat_driver: quaternion_from_euler(0, 0, radians(heading))
        m.quaternion = msg(Eigen::Quaterniond(Eigen::AngleAxisd(uf::deg2rad(true_deg), Eigen::Vector3d::UnitZ())));
        heading_compass_pub_.publish(m);
        ++sent_.heading;
        lockstep({"a", "b"}, r.t + kHeadingDelayS);
      }
    }
    std_msgs::String s;
    s.data = r.sentence;
    nmea_pub_.publish(s);
    ++sent_.sentences;
  }

  void publish_no_fix(double t, double lat, double lon) {
    sensor_msgs::NavSatFix m;
    m.header.stamp = stamp_of(t);
    m.header.frame_id = "gps";
    m.status.status = sensor_msgs::NavSatStatus::STATUS_NO_FIX;
    m.latitude = lat;  // what a receiver without a fix may leave in the message
    m.longitude = lon;
    m.position_covariance_type = sensor_msgs::NavSatFix::COVARIANCE_TYPE_UNKNOWN;
    fix_pub_.publish(m);
    if (!in_outage(t)) fix_outage_pub_.publish(m);
    ++sent_.fix;
    ++sent_.no_fix;
    lockstep({"a", "b"}, t);
  }

  /// Waits until each of `nodes` that has begun publishing has published odometry stamped t or
  /// later. Before they all have (initialisation), it paces the messages 20 ms apart instead.
  void lockstep(std::initializer_list<const char*> nodes, double t) {
    std::unique_lock<std::mutex> l(mu_);
    bool all_started = true;
    for (const char* n : kNodes) all_started = all_started && out_.count(n) && !out_[n].odom.empty();
    if (!all_started) {
      l.unlock();
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      return;
    }
    auto done = [&] {
      for (const char* n : nodes)
        if (out_[n].last_odom_t < t - 1e-6) return false;
      return true;
    };
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(kLockstepTimeoutS);
    bool ok = done();
    while (!ok && std::chrono::steady_clock::now() < until) {
      ok = cv_.wait_for(l, std::chrono::milliseconds(50), done);
    }
    if (!ok) {
      ++sent_.lockstep_timeouts;
      for (const char* n : nodes)
        std::printf("  lockstep timeout at t = %.3f: node %s last published %.3f\n", t, n, out_[n].last_odom_t);
    }
  }

  /// d stamps the sentences with its receive clock, so its outputs need not reach t; but every
  /// 20 ms it falls behind the clock is 20 ms of error in its stamps (5 cm at 2.5 m/s), so it is
  /// kept within one 50 Hz step: a loaded machine slows the replay instead (a fresh-machine run
  /// under load, kept within 0.5 s, gave d a position RMSE of 1.74 m). Waits at most a second,
  /// never fails.
  void keep_up_d(double t) {
    std::unique_lock<std::mutex> l(mu_);
    auto& d = out_["d"];
    if (d.odom.empty()) return;
    cv_.wait_for(l, std::chrono::seconds(1), [&] { return d.last_odom_t >= t - kDLagS; });
  }

  void replay() {
    const auto records = usv_fusion_ros::test::replay_records(sim_);
    const auto wall0 = std::chrono::steady_clock::now();
    for (int i = 0; i < kGhostImu; ++i) {  // d has no tf for ghost_imu
      uf::ImuSample g;
      g.orientation = Eigen::Quaterniond::Identity();
      auto m = imu_msg(g, 0.001 * i, "ghost_imu", Eigen::Quaterniond::Identity());
      m.orientation_covariance[0] = -1.0;
      ghost_imu_pub_.publish(m);
    }
    publish_no_fix(0.0, 0.0, 0.0);  // before any fix: must not become the origin
    double clock_t = -1.0;
    int next_no_fix_epoch = 2;
    for (const auto& r : records) {
      // A NO_FIX message half a second after every fifth epoch, 1 km away from the truth.
      if (r.t >= next_no_fix_epoch + 0.505) {
        const auto tr = sim_.trajectory().at(next_no_fix_epoch + 0.505);
        const auto ll = sim_.trajectory().lat_lon(tr.pos_en + Eigen::Vector2d(700.0, 700.0));
        publish_no_fix(next_no_fix_epoch + 0.505, ll.lat_deg, ll.lon_deg);
        next_no_fix_epoch += 5;
      }
      if (r.t != clock_t) {
        publish_clock(r.t);
        clock_t = r.t;
      }
      publish_samples(r);
      const bool grid = r.source == uf::sim::kSourceImu && std::abs(r.t * 50.0 - std::round(r.t * 50.0)) < 1e-6;
      if (grid) {
        lockstep({"c"}, r.t);
        keep_up_d(r.t);
        const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
        const double ahead = r.t / kMaxSpeedup - wall;
        if (ahead > 0) std::this_thread::sleep_for(std::chrono::duration<double>(ahead));
      }
      sent_.end_t = r.t;
    }
    sent_.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  }

  /// Runs the clock on after the data, so that every node reports its final counters.
  void finish() {
    const double t_end = sent_.end_t;
    for (double t = t_end + 0.01; t < t_end + 3.05; t += 0.01) {
      publish_clock(t);
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    std::unique_lock<std::mutex> l(mu_);
    cv_.wait_for(l, std::chrono::seconds(30), [&] {
      for (const char* n : kNodes) {
        const auto it = out_.find(n);
        if (it == out_.end() || t_of(it->second.diag_stamp) < t_end + 1.5) return false;
      }
      return true;
    });
  }

  uf::sim::Simulator sim_;
  double datum_lat_ = 0, datum_lon_ = 0;
  ros::Publisher clock_pub_, imu_pub_, imu_rot_pub_, fix_pub_, vel_pub_, heading_pub_,
      heading_compass_pub_, nmea_pub_, imu_zero_q_pub_, fix_outage_pub_, ghost_imu_pub_;
  std::vector<ros::Subscriber> subs_;
  rosgraph_msgs::Clock last_clock_;
  std::mutex mu_;
  std::condition_variable cv_;
  std::map<std::string, NodeOutput> out_;
  std::vector<geometry_msgs::TransformStamped> tf_, tf_static_;
  Sent sent_;
};

Replay* g_replay = nullptr;

struct Errors {
  double pos_rmse = 0, heading_rmse_deg = 0, vel_rmse = 0, nees_pose = 0, nees_twist = 0;
  std::size_t n = 0;
};

/// Errors of a node's odometry against the truth, from kSettleS after its first output; on the
/// 50 Hz grid of stamps when `grid` (a publishes at every sample).
Errors score(const NodeOutput& o, const uf::sim::Simulator& sim, bool grid = true) {
  Errors e;
  if (o.odom.empty()) return e;
  const double t_first = t_of(o.odom.front().header.stamp);
  double sp = 0, sh = 0, sv = 0, np = 0, nt = 0;
  for (const auto& m : o.odom) {
    const double t = t_of(m.header.stamp);
    if (t < t_first + kSettleS) continue;
    if (grid && std::abs(t * 50.0 - std::round(t * 50.0)) > 1e-6) continue;
    const auto tr = sim.trajectory().at(t);
    const double yaw = yaw_of(m.pose.pose.orientation);
    const Eigen::Vector3d err(m.pose.pose.position.x - tr.pos_en.x(), m.pose.pose.position.y - tr.pos_en.y(),
                              uf::wrap_pi(yaw - tr.yaw_rad));
    Eigen::Matrix3d P;
    const int idx[3] = {0, 1, 5};
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) P(i, j) = m.pose.covariance[6 * idx[i] + idx[j]];
    np += err.dot(P.ldlt().solve(err));
    // The twist is in base_link: the truth's velocity in the true body frame.
    const double c = std::cos(tr.yaw_rad), s = std::sin(tr.yaw_rad);
    const Eigen::Vector2d vb_true(c * tr.vel_en.x() + s * tr.vel_en.y(), -s * tr.vel_en.x() + c * tr.vel_en.y());
    const Eigen::Vector2d ev(m.twist.twist.linear.x - vb_true.x(), m.twist.twist.linear.y - vb_true.y());
    Eigen::Matrix2d C;
    C << m.twist.covariance[0], m.twist.covariance[1], m.twist.covariance[6], m.twist.covariance[7];
    nt += ev.dot(C.ldlt().solve(ev));
    sp += err.head<2>().squaredNorm();
    sh += err[2] * err[2];
    sv += ev.squaredNorm();
    ++e.n;
  }
  if (e.n == 0) return e;
  const double n = static_cast<double>(e.n);
  e.pos_rmse = std::sqrt(sp / n);
  e.heading_rmse_deg = uf::rad2deg(std::sqrt(sh / n));
  e.vel_rmse = std::sqrt(sv / n);
  e.nees_pose = np / n;
  e.nees_twist = nt / n;
  std::printf("  scored %zu outputs: position RMSE %.3f m, heading RMSE %.3f deg, velocity RMSE %.4f m/s, "
              "NEES pose %.2f (dim 3), twist %.2f (dim 2)\n",
              e.n, e.pos_rmse, e.heading_rmse_deg, e.vel_rmse, e.nees_pose, e.nees_twist);
  return e;
}

/// RMS error of the raw GPS fixes that were sent (the baseline the fusion must beat).
double raw_gps_rmse(const uf::sim::Simulator& sim) {
  uf::LocalTangentPlane plane(sim.trajectory().lat_lon(Eigen::Vector2d::Zero()).lat_deg,
                              sim.trajectory().lat_lon(Eigen::Vector2d::Zero()).lon_deg, 0.0);
  double s = 0;
  int n = 0;
  for (const auto& r : usv_fusion_ros::test::replay_records(sim)) {
    for (const auto& sample : r.samples) {
      const auto* f = std::get_if<uf::GpsFix>(&sample);
      if (!f || f->origin != uf::Origin::gga || !f->has_position()) continue;
      const double t_fix = r.t - usv_fusion_ros::test::replay_sim_config().gps.latency_s;
      s += (plane.to_en(f->lat_deg, f->lon_deg) - sim.trajectory().at(t_fix).pos_en).squaredNorm();
      ++n;
    }
  }
  return std::sqrt(s / n);
}

const diagnostic_msgs::DiagnosticStatus& status(const NodeOutput& o, const std::string& name) {
  static const diagnostic_msgs::DiagnosticStatus empty;
  const auto it = o.diag.find(name);
  if (it == o.diag.end()) {
    ADD_FAILURE() << "no diagnostics status '" << name << "'";
    return empty;
  }
  return it->second;
}

}  // namespace

TEST(Replay, RanFasterThanRealTimeWithoutStalling) {
  const Sent& s = g_replay->sent();
  std::printf("  replayed %.1f s of sim time in %.1f s of wall time (%.1fx)\n", s.end_t, s.wall_s, s.end_t / s.wall_s);
  EXPECT_GT(s.end_t, 200.0);
  EXPECT_LT(s.wall_s, s.end_t) << "not faster than real time";
  EXPECT_EQ(s.lockstep_timeouts, 0u) << "a node stopped publishing during the replay";
}

// Bounds: over seeds 0..19 (`replay_seeds 20`) position RMSE 0.50..0.87 m against 3.4..3.8 m raw,
// heading 0.13..0.19 deg, body velocity 0.036..0.048 m/s.
TEST(Replay, OdometryIsAccurate) {
  const double raw = raw_gps_rmse(g_replay->sim());
  std::printf("  raw GPS RMSE %.3f m\n", raw);
  for (const char* n : {"a", "d"}) {
    SCOPED_TRACE(n);
    // d's stamps are its receive clock (std_msgs/String has no header): all its outputs count.
    const Errors e = score(g_replay->out(n), g_replay->sim(), std::string(n) == "a");
    ASSERT_GT(e.n, 8000u);
    EXPECT_LT(e.pos_rmse, 1.2);
    EXPECT_LT(e.pos_rmse, 0.4 * raw);
    EXPECT_LT(e.heading_rmse_deg, 0.4);
    EXPECT_LT(e.vel_rmse, 0.08);
  }
}

TEST(Replay, CovariancesAgreeWithTheErrors) {
  // Mean NEES over the run; a consistent filter gives the dimension. Over seeds 0..19 this run
  // gives 1.07..2.66 for the pose (the library is somewhat conservative) and 0.50..0.92 for the
  // twist (`replay_seeds 20`); a covariance 4x too small or too large fails.
  const Errors e = score(g_replay->out("a"), g_replay->sim());
  EXPECT_GT(e.nees_pose, 0.6);
  EXPECT_LT(e.nees_pose, 6.0);
  EXPECT_GT(e.nees_twist, 0.25);
  EXPECT_LT(e.nees_twist, 4.0);
}

TEST(Replay, OdometryFramesAndTf) {
  const auto& o = g_replay->out("a");
  ASSERT_FALSE(o.odom.empty());
  std::map<std::uint64_t, const geometry_msgs::TransformStamped*> tf_by_stamp;
  std::size_t base_tfs = 0;
  for (const auto& t : g_replay->tf()) {
    if (t.child_frame_id != "base_link") continue;
    ++base_tfs;
    EXPECT_EQ(t.header.frame_id, "odom");
    tf_by_stamp[t.header.stamp.toNSec()] = &t;
  }
  // Only a publishes tf (b, c, d have ~publish_tf false), once per odometry message.
  EXPECT_EQ(base_tfs, o.odom.size());
  std::size_t matched = 0;
  for (const auto& m : o.odom) {
    EXPECT_EQ(m.header.frame_id, "odom");
    EXPECT_EQ(m.child_frame_id, "base_link");
    const auto it = tf_by_stamp.find(m.header.stamp.toNSec());
    if (it == tf_by_stamp.end()) continue;
    ++matched;
    const auto& tr = it->second->transform;
    EXPECT_DOUBLE_EQ(tr.translation.x, m.pose.pose.position.x);
    EXPECT_DOUBLE_EQ(tr.translation.y, m.pose.pose.position.y);
    EXPECT_DOUBLE_EQ(tr.rotation.z, m.pose.pose.orientation.z);
    EXPECT_DOUBLE_EQ(tr.rotation.w, m.pose.pose.orientation.w);
  }
  EXPECT_EQ(matched, o.odom.size());
}

TEST(Replay, PublishesAtFiftyHertz) {
  {
    const auto& o = g_replay->out("c");  // ~frequency at its default
    ASSERT_GT(o.odom.size(), 2u);
    const double span = t_of(o.odom.back().header.stamp) - t_of(o.odom.front().header.stamp);
    EXPECT_NEAR(static_cast<double>(o.odom.size() - 1), span * 50.0, 1.0);
    std::printf("  c: %zu odometry messages over %.2f s of sim time\n", o.odom.size(), span);
    for (std::size_t i = 2; i < o.odom.size(); ++i) {  // the first output is at initialisation, off the grid
      const double dt = t_of(o.odom[i].header.stamp) - t_of(o.odom[i - 1].header.stamp);
      EXPECT_NEAR(dt, 0.02, 1e-6) << "at " << t_of(o.odom[i].header.stamp);
    }
    EXPECT_EQ(o.fix.size(), o.odom.size());
  }
}

TEST(Replay, NoFixIsIgnoredAndCounted) {
  // 48 NO_FIX messages, 1 km from the truth, plus one at (0, 0) before the first fix.
  const Sent& s = g_replay->sent();
  ASSERT_GT(s.no_fix, 40u);
  const auto& a = g_replay->out("a");
  const auto& filter = status(a, "filter");
  EXPECT_EQ(value(filter, "gps_no_fix"), static_cast<double>(s.no_fix));
  // Had one been used as a fix it would have been gated (1 km off): none was, and every good fix
  // but those that confirmed the initialisation was used (deterministic: the seed is fixed).
  const int confirm = uf::EngineConfig{}.init.confirm_fixes;
  EXPECT_EQ(value(filter, "gps_gated"), 0.0);
  EXPECT_EQ(value(filter, "gps_implausible"), 0.0);
  EXPECT_EQ(value(filter, "gps_resets"), 0.0);
  EXPECT_EQ(value(filter, "gps_used"), static_cast<double>(s.good_fix - static_cast<std::uint64_t>(confirm)));
  // The NO_FIX before the first fix did not become the origin: a's origin is its datum (and c's
  // the first good fix, OriginIsTheFirstGoodFixWithoutADatum).
  EXPECT_NEAR(value(filter, "origin_lat_deg"), g_replay->datum_lat(), 1e-9);
  EXPECT_NEAR(value(filter, "origin_lon_deg"), g_replay->datum_lon(), 1e-9);
  // The accuracy over the whole run (OdometryIsAccurate) includes the seconds after each NO_FIX.
}

TEST(Replay, ImuInAnotherFrameGivesTheSameAnswer) {
  // b: the IMU in imu_link (turned 90 deg, upside down) through a static tf, the heading in
  // nmea_navsat_driver's convention, the datum through ~datum/*. a and b publish at the same stamps.
  const auto& a = g_replay->out("a");
  const auto& b = g_replay->out("b");
  ASSERT_FALSE(b.odom.empty());
  std::map<std::uint64_t, const nav_msgs::Odometry*> by_stamp;
  for (const auto& m : a.odom) by_stamp[m.header.stamp.toNSec()] = &m;
  double max_dp = 0, max_dyaw = 0, max_dv = 0, max_dcov = 0;
  std::size_t matched = 0;
  for (const auto& mb : b.odom) {
    const auto it = by_stamp.find(mb.header.stamp.toNSec());
    if (it == by_stamp.end()) continue;
    const auto& ma = *it->second;
    ++matched;
    max_dp = std::max(max_dp, std::hypot(ma.pose.pose.position.x - mb.pose.pose.position.x,
                                         ma.pose.pose.position.y - mb.pose.pose.position.y));
    max_dyaw = std::max(max_dyaw, std::abs(uf::wrap_pi(yaw_of(ma.pose.pose.orientation) - yaw_of(mb.pose.pose.orientation))));
    max_dv = std::max(max_dv, std::hypot(ma.twist.twist.linear.x - mb.twist.twist.linear.x,
                                         ma.twist.twist.linear.y - mb.twist.twist.linear.y));
    max_dv = std::max(max_dv, std::abs(ma.twist.twist.angular.z - mb.twist.twist.angular.z));
    max_dcov = std::max(max_dcov, std::abs(ma.pose.covariance[0] - mb.pose.covariance[0]) / ma.pose.covariance[0]);
  }
  std::printf("  a vs b over %zu outputs: max |dp| %.2e m, |dyaw| %.2e rad, |dv| %.2e m/s, rel. cov %.2e\n", matched,
              max_dp, max_dyaw, max_dv, max_dcov);
  EXPECT_GT(matched, 0.95 * static_cast<double>(a.odom.size()));
  // Same messages in the same order: the same numbers, to rounding (a wrong rotation of the
  // specific force or the rate would move the track by metres).
  EXPECT_LT(max_dp, 1e-6);
  EXPECT_LT(max_dyaw, 1e-8);
  EXPECT_LT(max_dv, 1e-7);
  EXPECT_LT(max_dcov, 1e-6);
  const auto& imu = status(b, "imu/data");
  EXPECT_EQ(value(imu, "refused"), 0.0);
  EXPECT_EQ(value(imu, "pushed"), static_cast<double>(g_replay->sent().imu));
}

TEST(Replay, OriginIsTheFirstConfirmedFixWithoutADatum) {
  // The library's rule: the origin is the fix that completes init.confirm_fixes consistent fixes
  // (the NO_FIX at (0, 0) before them is not one).
  const Sent& s = g_replay->sent();
  const auto confirm = static_cast<std::size_t>(uf::EngineConfig{}.init.confirm_fixes);
  ASSERT_GE(s.good_fixes.size(), confirm);
  const auto& c = g_replay->out("c");
  const auto& filter = status(c, "filter");
  EXPECT_NEAR(value(filter, "origin_lat_deg"), s.good_fixes[confirm - 1].first, 1e-9);
  EXPECT_NEAR(value(filter, "origin_lon_deg"), s.good_fixes[confirm - 1].second, 1e-9);
  // Different origins, one position: c's fused NavSatFix is a's.
  const auto& a = g_replay->out("a");
  std::map<std::uint64_t, const sensor_msgs::NavSatFix*> by_stamp;
  for (const auto& m : a.fix) by_stamp[m.header.stamp.toNSec()] = &m;
  const uf::LocalTangentPlane plane(g_replay->datum_lat(), g_replay->datum_lon(), 0.0);
  double max_d = 0;
  std::size_t matched = 0;
  for (const auto& mc : c.fix) {
    const auto it = by_stamp.find(mc.header.stamp.toNSec());
    if (it == by_stamp.end()) continue;
    ++matched;
    max_d = std::max(max_d, (plane.to_en(mc.latitude, mc.longitude) - plane.to_en(it->second->latitude, it->second->longitude)).norm());
  }
  std::printf("  c vs a fused NavSatFix over %zu outputs: max distance %.3f m\n", matched, max_d);
  EXPECT_GT(matched, 0.95 * static_cast<double>(c.fix.size()));
  EXPECT_LT(max_d, 0.05);
}

TEST(Replay, Rep105UtmAndMapFrames) {
  const geometry_msgs::TransformStamped* utm_map = nullptr;
  const geometry_msgs::TransformStamped* map_odom = nullptr;
  for (const auto& t : g_replay->tf_static()) {
    if (t.header.frame_id == "utm" && t.child_frame_id == "map") utm_map = &t;
    if (t.header.frame_id == "map" && t.child_frame_id == "odom") map_odom = &t;
  }
  ASSERT_NE(utm_map, nullptr);
  ASSERT_NE(map_odom, nullptr);
  EXPECT_DOUBLE_EQ(map_odom->transform.rotation.w, 1.0);
  EXPECT_DOUBLE_EQ(map_odom->transform.translation.x, 0.0);
  // A fused position through utm -> map -> odom equals its own UTM coordinates, up to the UTM
  // scale factor (|k - 1| < 4e-4) over the distance from the origin.
  const auto& a = g_replay->out("a");
  const Eigen::Quaterniond q(utm_map->transform.rotation.w, utm_map->transform.rotation.x, utm_map->transform.rotation.y,
                             utm_map->transform.rotation.z);
  const Eigen::Vector3d tr(utm_map->transform.translation.x, utm_map->transform.translation.y, 0.0);
  std::size_t checked = 0;
  for (std::size_t i = 0; i < a.odom.size() && i < a.fix.size(); i += 500) {
    const auto& p = a.odom[i].pose.pose.position;
    const Eigen::Vector3d in_utm = q * Eigen::Vector3d(p.x, p.y, 0.0) + tr;
    int zone;
    bool north;
    double x, y;
    GeographicLib::UTMUPS::Forward(a.fix[i].latitude, a.fix[i].longitude, zone, north, x, y);
    const double d = std::hypot(p.x, p.y);
    EXPECT_EQ(zone, 30);
    EXPECT_NEAR(in_utm.x(), x, 0.05 + 4e-4 * d);
    EXPECT_NEAR(in_utm.y(), y, 0.05 + 4e-4 * d);
    ++checked;
  }
  EXPECT_GT(checked, 10u);
}

TEST(Replay, RawNmeaSentencesGoThroughTheLibrarysParser) {
  const auto& d = g_replay->out("d");
  const auto& nmea = status(d, "nmea_sentence");
  EXPECT_EQ(value(nmea, "received"), static_cast<double>(g_replay->sent().sentences));
  EXPECT_EQ(value(nmea, "sentences_accepted"), static_cast<double>(g_replay->sent().sentences));
  EXPECT_EQ(value(nmea, "sentences_rejected"), 0.0);
  // d's accuracy is checked in OdometryIsAccurate.
}

TEST(Replay, EveryMessageIsAccountedFor) {
  const Sent& s = g_replay->sent();
  struct Expect {
    const char* node;
    const char* topic;
    std::uint64_t n;
  };
  const Expect expects[] = {
      {"a", "fix", s.fix},          {"a", "vel", s.vel}, {"a", "heading", s.heading}, {"a", "imu/data", s.imu},
      {"b", "fix", s.fix},          {"b", "vel", s.vel}, {"b", "heading", s.heading}, {"b", "imu/data", s.imu},
      {"c", "fix", s.fix},          {"c", "vel", s.vel}, {"c", "heading", s.heading}, {"c", "imu/data", s.imu},
      {"d", "nmea_sentence", s.sentences}};
  for (const auto& e : expects) {
    SCOPED_TRACE(std::string(e.node) + " " + e.topic);
    const auto& st = status(g_replay->out(e.node), e.topic);
    EXPECT_EQ(value(st, "received"), static_cast<double>(e.n)) << "messages lost before the node";
    EXPECT_EQ(value(st, "refused"), 0.0);
  }
  for (const char* n : {"a", "b", "c"}) {
    SCOPED_TRACE(n);
    const auto& out = g_replay->out(n);
    double pushed = 0;
    for (const char* t : {"fix", "vel", "heading", "imu/data"}) pushed += value(status(out, t), "pushed");
    const auto& f = status(out, "filter");
    EXPECT_EQ(value(f, "samples"), pushed) << "the engine accounts for every sample the node pushed";
    EXPECT_EQ(value(f, "out_of_order"), 0.0);
    EXPECT_EQ(value(f, "non_finite"), 0.0);
    EXPECT_EQ(value(f, "filter_faults"), 0.0);
    EXPECT_EQ(value(f, "initialisations"), 1.0);
  }
}

TEST(Replay, EachInstanceNamesItsDiagnostics) {
  // Four instances publish on one /diagnostics: every status is "<node>: <task>", as
  // diagnostic_updater names them, so a and b each have their own "filter" and topics.
  std::set<std::string> names;
  for (const char* n : kNodes) {
    SCOPED_TRACE(n);
    const auto& o = g_replay->out(n);
    EXPECT_TRUE(o.misnamed.empty()) << "e.g. '" << (o.misnamed.empty() ? "" : o.misnamed.front()) << "'";
    EXPECT_EQ(o.diag.count("filter"), 1u);
    for (const auto& kv : o.diag) names.insert(std::string(n) + "/fusion: " + kv.first);
  }
  std::size_t total = 0;
  for (const char* n : kNodes) total += g_replay->out(n).diag.size();
  const auto& a = g_replay->out("a");
  const auto& b = g_replay->out("b");
  ASSERT_TRUE(a.diag.count("filter") && b.diag.count("filter"));
  EXPECT_EQ(a.diag.at("filter").name, "a/fusion: filter");
  EXPECT_EQ(b.diag.at("filter").name, "b/fusion: filter");
  EXPECT_EQ(names.size(), total);
}

double median_interval(const std::vector<double>& t) {
  std::vector<double> d;
  for (std::size_t i = 1; i < t.size(); ++i) d.push_back(t[i] - t[i - 1]);
  if (d.empty()) return std::nan("");
  std::sort(d.begin(), d.end());
  return d[d.size() / 2];
}

TEST(Replay, DiagnosticPeriodParameter) {
  // c has ~diagnostic_period 0.5, a the default 1 s (sim time).
  const double a = median_interval(g_replay->out("a").diag_times), c = median_interval(g_replay->out("c").diag_times);
  std::printf("  diagnostics every %.3f s (a), %.3f s (c)\n", a, c);
  EXPECT_NEAR(a, 1.0, 0.02);
  EXPECT_NEAR(c, 0.5, 0.02);
}

TEST(Replay, TopicThatNeverArrivesIsWarnAfterItsTimeout) {
  // d reads the sentences only: its vel topic never has a message.
  const auto& vel = status(g_replay->out("d"), "vel");
  EXPECT_EQ(vel.level, diagnostic_msgs::DiagnosticStatus::WARN) << vel.message;
  EXPECT_NE(vel.message.find("no message since the node started"), std::string::npos) << vel.message;
  EXPECT_EQ(value(vel, "received"), 0.0);
  // a's IMU did arrive (it has timed out since the replay ended: that is another message).
  const auto& imu = status(g_replay->out("a"), "imu/data");
  EXPECT_GT(value(imu, "received"), 0.0);
  EXPECT_EQ(imu.message.find("since the node started"), std::string::npos) << imu.message;
}

TEST(Replay, ImuWithAZeroQuaternionStillGivesItsRatesAndAcceleration) {
  const auto& e = g_replay->out("e");
  const auto& imu = status(e, "imu/data");
  const double n = static_cast<double>(g_replay->sent().imu);
  EXPECT_EQ(value(imu, "received"), n);
  EXPECT_EQ(value(imu, "pushed"), n) << "no message refused whole";
  EXPECT_EQ(value(imu, "refused"), 0.0);
  EXPECT_EQ(value(imu, "orientation_invalid"), n);
  EXPECT_NE(imu.message.find("orientations not a unit quaternion"), std::string::npos) << imu.message;
  // The rates drive the filter: e's heading agrees with a's outside the outage.
  const auto& a = g_replay->out("a");
  std::map<std::uint64_t, const nav_msgs::Odometry*> by_stamp;
  for (const auto& m : a.odom) by_stamp[m.header.stamp.toNSec()] = &m;
  double max_dyaw = 0;
  std::size_t matched = 0;
  for (const auto& m : e.odom) {
    const double t = t_of(m.header.stamp);
    if (t < t_of(e.odom.front().header.stamp) + kSettleS || (t > kOutageStartS && t < kOutageEndS + 20.0)) continue;
    const auto it = by_stamp.find(m.header.stamp.toNSec());
    if (it == by_stamp.end()) continue;
    ++matched;
    max_dyaw = std::max(max_dyaw, std::abs(uf::wrap_pi(yaw_of(m.pose.pose.orientation) - yaw_of(it->second->pose.pose.orientation))));
  }
  std::printf("  e vs a (zero quaternions) over %zu outputs: max |dyaw| %.3f deg\n", matched, uf::rad2deg(max_dyaw));
  EXPECT_GT(matched, 1000u);
  EXPECT_LT(uf::rad2deg(max_dyaw), 2.0);
}

TEST(Replay, ImuFrameWithoutTfIsNamedInDiagnostics) {
  const auto& imu = status(g_replay->out("d"), "imu/data");
  EXPECT_EQ(imu.level, diagnostic_msgs::DiagnosticStatus::WARN);
  EXPECT_NE(imu.message.find("no transform base_link <- ghost_imu"), std::string::npos) << imu.message;
  EXPECT_EQ(value(imu, "refused_no_transform"), static_cast<double>(kGhostImu));
  bool named = false;
  for (const auto& kv : imu.values) named = named || (kv.key == "missing_transform" && kv.value == "base_link <- ghost_imu");
  EXPECT_TRUE(named);
}

TEST(Replay, FusedFixTellsDeadReckoningFromAGpsAidedFix) {
  // e: no fix in [100, 130) s. After gps.timeout_s without one its fix/filtered is NO_FIX (the
  // prediction, its covariance growing); with fixes it is STATUS_FIX.
  const auto& e = g_replay->out("e");
  ASSERT_FALSE(e.fix.empty());
  const double timeout = uf::EngineConfig{}.gps.timeout_s, t0 = t_of(e.fix.front().header.stamp);
  std::size_t fix_before = 0, no_fix_in = 0, wrong = 0;
  double var_start = 0, var_end = 0;
  for (const auto& m : e.fix) {
    const double t = t_of(m.header.stamp);
    // 1 Hz fixes: the last before the outage is within a second of its start.
    const bool aided = t < kOutageStartS + timeout - 1.05 || t > kOutageEndS + 10.0;
    const bool dr = t > kOutageStartS + timeout + 0.05 && t < kOutageEndS - 0.05;
    if (t < t0 + 5.0 || (!aided && !dr)) continue;
    const auto want = aided ? sensor_msgs::NavSatStatus::STATUS_FIX : sensor_msgs::NavSatStatus::STATUS_NO_FIX;
    if (m.status.status != want) ++wrong;
    if (aided && t < kOutageStartS) ++fix_before, var_start = m.position_covariance[0];
    if (dr) ++no_fix_in, var_end = m.position_covariance[0];
  }
  std::printf("  e: %zu GPS-aided outputs before the outage, %zu dead reckoning; east variance %.3f -> %.3f m^2\n",
              fix_before, no_fix_in, var_start, var_end);
  EXPECT_EQ(wrong, 0u);
  EXPECT_GT(fix_before, 1000u);
  EXPECT_GT(no_fix_in, 1000u);
  EXPECT_GT(var_end, 2.0 * var_start) << "dead reckoning: the covariance grows";
  const auto& filter = status(e, "filter");
  EXPECT_GT(value(filter, "gps_used"), 100.0);
}

TEST(Replay, DatumAsRobotLocalizationsList) {
  // e's datum is robot_localization's form, datum: [lat, lon, yaw].
  const auto& filter = status(g_replay->out("e"), "filter");
  EXPECT_NEAR(value(filter, "origin_lat_deg"), g_replay->datum_lat(), 1e-9);
  EXPECT_NEAR(value(filter, "origin_lon_deg"), g_replay->datum_lon(), 1e-9);
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "replay_test");
  Replay replay;
  g_replay = &replay;
  replay.run();
  return RUN_ALL_TESTS();
}
