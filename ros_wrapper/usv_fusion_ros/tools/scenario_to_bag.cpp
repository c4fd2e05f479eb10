// scenario_to_bag: the rostest's simulated run (test/replay_scenario.hpp) as a rosbag, with the
// truth beside the sensor messages, for trying the node with `rosbag play --clock` and for
// scoring any localisation node against the truth (score_bag.py).
//   scenario_to_bag OUT.bag [--seed N] [--imu-hz N]
// Topics (stamps from 2024-06-03 10:00:00 UTC, the simulator's epoch):
//   /fix           sensor_msgs/NavSatFix       GGA, 1 Hz; covariance 2.5^2 m^2 per axis (APPROXIMATED)
//   /vel           geometry_msgs/TwistStamped  RMC speed and course as ENU (nmea_navsat_driver's form)
//   /heading       geometry_msgs/QuaternionStamped  compass (HDG, 10 Hz) as REP-103 ENU yaw, true
//   /imu/data      sensor_msgs/Imu             VN-100 (VNYMR) in base_link; orientation with the true
//                                              heading (the device's magnetic yaw plus the variation)
//   /nmea_sentence std_msgs/String             every raw sentence
//   /truth         nav_msgs/Odometry           ENU at the scenario's datum (pose; twist in the body frame)
//   /truth/fix     sensor_msgs/NavSatFix       the true position
#include <geometry_msgs/QuaternionStamped.h>
#include <geometry_msgs/TwistStamped.h>
#include <nav_msgs/Odometry.h>
#include <rosbag/bag.h>
#include <ros/time.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/NavSatFix.h>
#include <std_msgs/String.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "../test/replay_scenario.hpp"

namespace uf = usv_fusion;

namespace {
constexpr double kEpoch = 1717408800.0;  // 2024-06-03 10:00:00 UTC (SimConfig's start)

geometry_msgs::Quaternion yaw_q(double yaw) {
  geometry_msgs::Quaternion q;
  q.z = std::sin(0.5 * yaw);
  q.w = std::cos(0.5 * yaw);
  return q;
}
}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: scenario_to_bag OUT.bag [--seed N] [--imu-hz N]\n");
    return 2;
  }
  const std::string out = argv[1];
  std::uint64_t seed = 0;
  auto cfg = usv_fusion_ros::test::replay_sim_config();
  for (int i = 2; i + 1 < argc; i += 2) {
    const std::string k = argv[i];
    if (k == "--seed") seed = std::strtoull(argv[i + 1], nullptr, 10);
    else if (k == "--imu-hz") cfg.imu.rate_hz = std::atof(argv[i + 1]);
    else {
      std::fprintf(stderr, "scenario_to_bag: unknown option %s\n", k.c_str());
      return 2;
    }
  }
  ros::Time::init();
  const uf::sim::Simulator sim(usv_fusion_ros::test::replay_scenario(), cfg, seed);
  const double variation_rad = uf::deg2rad(cfg.compass.variation_deg);
  rosbag::Bag bag(out, rosbag::bagmode::Write);
  std::size_t n = 0;
  uf::nmea::SampleDecoder decoder;
  sim.run(
      [&](const uf::sim::TruthSample& s) {
        const ros::Time stamp(kEpoch + s.t);
        nav_msgs::Odometry o;
        o.header.stamp = stamp;
        o.header.frame_id = "enu";
        o.child_frame_id = "truth";
        o.pose.pose.position.x = s.east_m;
        o.pose.pose.position.y = s.north_m;
        o.pose.pose.orientation = yaw_q(s.yaw_rad);
        o.twist.twist.linear.x = s.speed_mps;
        o.twist.twist.angular.z = s.yaw_rate_rps;
        bag.write("/truth", stamp, o);
        sensor_msgs::NavSatFix f;
        f.header = o.header;
        f.latitude = s.lat_deg;
        f.longitude = s.lon_deg;
        f.altitude = std::nan("");
        bag.write("/truth/fix", stamp, f);
      },
      [&](double t, const char*, std::string_view sentence) {
        const ros::Time stamp(kEpoch + t);
        std_msgs::String raw;
        raw.data = std::string(sentence);
        bag.write("/nmea_sentence", stamp, raw);
        const auto r = decoder.decode(sentence, t);
        for (int i = 0; i < r.count; ++i) {
          const auto& sample = r.samples[static_cast<std::size_t>(i)];
          if (const auto* f = std::get_if<uf::GpsFix>(&sample)) {
            if (f->origin != uf::Origin::gga) continue;
            sensor_msgs::NavSatFix m;
            m.header.stamp = stamp;
            m.header.frame_id = "gps";
            m.status.status = f->has_position() ? sensor_msgs::NavSatStatus::STATUS_FIX : sensor_msgs::NavSatStatus::STATUS_NO_FIX;
            m.status.service = sensor_msgs::NavSatStatus::SERVICE_GPS;
            m.latitude = f->lat_deg;
            m.longitude = f->lon_deg;
            m.altitude = f->alt_m.value_or(0.0);
            const double sd = cfg.gps.sigma_per_axis_m * f->hdop.value_or(1.0);
            m.position_covariance = {sd * sd, 0, 0, 0, sd * sd, 0, 0, 0, 16.0};
            m.position_covariance_type = sensor_msgs::NavSatFix::COVARIANCE_TYPE_APPROXIMATED;
            bag.write("/fix", stamp, m);
          } else if (const auto* v = std::get_if<uf::GpsVelocity>(&sample)) {
            geometry_msgs::TwistStamped m;
            m.header.stamp = stamp;
            m.header.frame_id = "gps";
            const double c = uf::deg2rad(v->course_true_deg.value_or(0.0));
            m.twist.linear.x = v->speed_mps * std::sin(c);
            m.twist.linear.y = v->speed_mps * std::cos(c);
            bag.write("/vel", stamp, m);
          } else if (const auto* h = std::get_if<uf::CompassHeading>(&sample)) {
            geometry_msgs::QuaternionStamped m;
            m.header.stamp = stamp;
            m.header.frame_id = "base_link";
            m.quaternion = yaw_q(uf::heading_deg_to_yaw(uf::true_heading_deg(*h, 0.0)));
            bag.write("/heading", stamp, m);
          } else if (const auto* s = std::get_if<uf::ImuSample>(&sample)) {
            sensor_msgs::Imu m;
            m.header.stamp = stamp;
            m.header.frame_id = "base_link";
            m.linear_acceleration.x = s->accel_mps2.x();
            m.linear_acceleration.y = s->accel_mps2.y();
            m.linear_acceleration.z = s->accel_mps2.z();
            m.angular_velocity.x = s->gyro_rps.x();
            m.angular_velocity.y = s->gyro_rps.y();
            m.angular_velocity.z = s->gyro_rps.z();
            // true heading: ENU yaw_true = yaw_magnetic - variation (East positive)
            const Eigen::Quaterniond q =
                Eigen::Quaterniond(Eigen::AngleAxisd(-variation_rad, Eigen::Vector3d::UnitZ())) * *s->orientation;
            m.orientation.w = q.w(), m.orientation.x = q.x(), m.orientation.y = q.y(), m.orientation.z = q.z();
            const double a = cfg.imu.accel_sigma_mps2, g = cfg.imu.gyro_sigma_rps;
            const double pr = uf::deg2rad(cfg.imu.pitch_roll_sigma_deg), yw = uf::deg2rad(cfg.imu.yaw_sigma_deg);
            m.linear_acceleration_covariance = {a * a, 0, 0, 0, a * a, 0, 0, 0, a * a};
            m.angular_velocity_covariance = {g * g, 0, 0, 0, g * g, 0, 0, 0, g * g};
            m.orientation_covariance = {pr * pr, 0, 0, 0, pr * pr, 0, 0, 0, yw * yw};
            bag.write("/imu/data", stamp, m);
          }
        }
        ++n;
      });
  bag.close();
  std::printf("scenario_to_bag: %s: %.1f s, %zu sentences, seed %llu, IMU %.0f Hz\n", out.c_str(), sim.duration(), n,
              static_cast<unsigned long long>(seed), cfg.imu.rate_hz);
  return 0;
}
