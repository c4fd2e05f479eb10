// The node's translations, without a ROS master: messages -> samples, NavState -> messages,
// stamps <-> engine seconds, parameters -> the library's configuration.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iterator>
#include <map>
#include <type_traits>

#include <usv_fusion/engine.hpp>
#include <usv_fusion/engine/config/presets.hpp>

#include "usv_fusion_ros/conversions.hpp"
#include "usv_fusion_ros/params.hpp"
#include "usv_fusion_ros/time_base.hpp"

using namespace usv_fusion_ros;
namespace uf = usv_fusion;

namespace {

sensor_msgs::NavSatFix navsatfix(std::int8_t status, double lat = 50.8, double lon = -1.3) {
  sensor_msgs::NavSatFix m;
  m.header.stamp = ros::Time(100, 0);
  m.status.status = status;
  m.latitude = lat;
  m.longitude = lon;
  m.altitude = 47.0;
  return m;
}

geometry_msgs::Quaternion quat(const Eigen::Quaterniond& q) {
  geometry_msgs::Quaternion m;
  m.w = q.w();
  m.x = q.x();
  m.y = q.y();
  m.z = q.z();
  return m;
}

Eigen::Quaterniond yaw_q(double yaw) { return Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ())); }

}  // namespace

TEST(NavSatFix, NoFixHasNoPosition) {
  uf::GpsFix f;
  ASSERT_EQ(to_fix(navsatfix(sensor_msgs::NavSatStatus::STATUS_NO_FIX), 1.5, f), Refusal::none);
  EXPECT_FALSE(f.has_position());
  EXPECT_EQ(f.quality, uf::FixQuality::invalid);
  EXPECT_EQ(f.origin, uf::Origin::other);
  EXPECT_DOUBLE_EQ(f.t, 1.5);
}

TEST(NavSatFix, StatusMapsToQuality) {
  uf::GpsFix f;
  ASSERT_EQ(to_fix(navsatfix(sensor_msgs::NavSatStatus::STATUS_FIX), 0, f), Refusal::none);
  EXPECT_TRUE(f.has_position());
  EXPECT_EQ(f.quality, uf::FixQuality::gps);
  EXPECT_DOUBLE_EQ(f.lat_deg, 50.8);
  EXPECT_DOUBLE_EQ(f.lon_deg, -1.3);
  EXPECT_DOUBLE_EQ(*f.alt_m, 47.0);
  ASSERT_EQ(to_fix(navsatfix(sensor_msgs::NavSatStatus::STATUS_SBAS_FIX), 0, f), Refusal::none);
  EXPECT_EQ(f.quality, uf::FixQuality::dgps);
  ASSERT_EQ(to_fix(navsatfix(sensor_msgs::NavSatStatus::STATUS_GBAS_FIX), 0, f), Refusal::none);
  EXPECT_EQ(f.quality, uf::FixQuality::rtk_float);
}

TEST(NavSatFix, CovarianceBecomesReceiverStd) {
  auto m = navsatfix(sensor_msgs::NavSatStatus::STATUS_FIX);
  uf::GpsFix f;
  m.position_covariance_type = sensor_msgs::NavSatFix::COVARIANCE_TYPE_UNKNOWN;
  m.position_covariance[0] = 4.0;
  ASSERT_EQ(to_fix(m, 0, f), Refusal::none);
  EXPECT_FALSE(f.std_en_m.has_value());

  m.position_covariance_type = sensor_msgs::NavSatFix::COVARIANCE_TYPE_APPROXIMATED;
  m.position_covariance[0] = 4.0;   // east
  m.position_covariance[4] = 9.0;   // north
  ASSERT_EQ(to_fix(m, 0, f), Refusal::none);
  ASSERT_TRUE(f.std_en_m.has_value());
  EXPECT_DOUBLE_EQ(f.std_en_m->x(), 2.0);
  EXPECT_DOUBLE_EQ(f.std_en_m->y(), 3.0);

  m.position_covariance[4] = -1.0;
  EXPECT_EQ(to_fix(m, 0, f), Refusal::bad_covariance);
  m.position_covariance[4] = std::nan("");
  EXPECT_EQ(to_fix(m, 0, f), Refusal::bad_covariance);
}

TEST(Velocity, EnuTwistIsVelocityWithConsistentCourse) {
  geometry_msgs::TwistStamped m;
  m.twist.linear.x = 3.0;  // East
  m.twist.linear.y = 4.0;  // North
  uf::GpsVelocity v;
  ASSERT_EQ(to_velocity(m, 2.0, v), Refusal::none);
  ASSERT_TRUE(v.vel_en_mps.has_value());
  EXPECT_DOUBLE_EQ(v.vel_en_mps->x(), 3.0);
  EXPECT_DOUBLE_EQ(v.vel_en_mps->y(), 4.0);
  EXPECT_DOUBLE_EQ(v.speed_mps, 5.0);
  const double c = uf::deg2rad(*v.course_true_deg);
  EXPECT_NEAR(v.speed_mps * std::sin(c), 3.0, 1e-12);
  EXPECT_NEAR(v.speed_mps * std::cos(c), 4.0, 1e-12);
  m.twist.linear.x = 1.0;
  m.twist.linear.y = 0.0;
  ASSERT_EQ(to_velocity(m, 2.0, v), Refusal::none);
  EXPECT_NEAR(*v.course_true_deg, 90.0, 1e-12);
}

TEST(Heading, EnuYawIsTrueHeading) {
  geometry_msgs::QuaternionStamped m;
  uf::CompassHeading h;
  m.quaternion = quat(yaw_q(0.0));  // facing East
  ASSERT_EQ(to_heading(m, 0, HeadingConvention::enu, 0.0, h), Refusal::none);
  EXPECT_TRUE(h.is_true);
  EXPECT_NEAR(h.heading_deg, 90.0, 1e-9);
  m.quaternion = quat(yaw_q(M_PI / 2));  // facing North
  ASSERT_EQ(to_heading(m, 0, HeadingConvention::enu, 0.0, h), Refusal::none);
  EXPECT_NEAR(std::fmod(h.heading_deg + 180.0, 360.0) - 180.0, 0.0, 1e-9);
  m.quaternion = quat(yaw_q(-M_PI / 4));  // South-East
  ASSERT_EQ(to_heading(m, 0, HeadingConvention::enu, 0.0, h), Refusal::none);
  EXPECT_NEAR(h.heading_deg, 135.0, 1e-9);
  // Rolled and pitched: only the yaw of the x axis counts.
  m.quaternion = quat(yaw_q(0.3) * Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitY()) *
                      Eigen::AngleAxisd(-0.2, Eigen::Vector3d::UnitX()));
  ASSERT_EQ(to_heading(m, 0, HeadingConvention::enu, 0.0, h), Refusal::none);
  EXPECT_NEAR(h.heading_deg, uf::yaw_to_heading_deg(0.3), 1e-9);
}

TEST(Heading, CompassConventionIsDegreesInTheYaw) {
  // nmea_navsat_driver: quaternion_from_euler(0, 0, radians(heading)) with heading CW from North.
  geometry_msgs::QuaternionStamped m;
  uf::CompassHeading h;
  for (double hdg : {0.0, 30.0, 135.0, 270.0, 359.5}) {
    m.quaternion = quat(yaw_q(uf::deg2rad(hdg)));
    ASSERT_EQ(to_heading(m, 0, HeadingConvention::compass, 0.0, h), Refusal::none);
    EXPECT_NEAR(std::remainder(h.heading_deg - hdg, 360.0), 0.0, 1e-9) << hdg;
  }
}

TEST(Heading, MountYawIsRemovedAndBadQuaternionsRefused) {
  // A dual-antenna baseline mounted across the hull (sensor x = base y): the sensor reads the
  // base's yaw + 90 deg.
  geometry_msgs::QuaternionStamped m;
  uf::CompassHeading h;
  m.quaternion = quat(yaw_q(0.2 + M_PI / 2));
  ASSERT_EQ(to_heading(m, 0, HeadingConvention::enu, M_PI / 2, h), Refusal::none);
  EXPECT_NEAR(h.heading_deg, uf::yaw_to_heading_deg(0.2), 1e-9);
  m.quaternion.w = m.quaternion.x = m.quaternion.y = m.quaternion.z = 0.0;
  EXPECT_EQ(to_heading(m, 0, HeadingConvention::enu, 0.0, h), Refusal::bad_orientation);
  m.quaternion.w = std::nan("");
  EXPECT_EQ(to_heading(m, 0, HeadingConvention::enu, 0.0, h), Refusal::bad_orientation);
}

TEST(Imu, RotatedIntoTheBaseFrame) {
  // imu_link turned 90 deg about z in base_link and upside down (180 deg about its x).
  const Eigen::Quaterniond q_base_imu = yaw_q(M_PI / 2) * Eigen::Quaterniond(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()));
  const Eigen::Vector3d a_base(0.3, -0.1, 9.81), w_base(0.01, -0.02, 0.05);
  const Eigen::Quaterniond q_enu_base = yaw_q(1.0) * Eigen::AngleAxisd(0.05, Eigen::Vector3d::UnitX());
  const Eigen::Matrix3d r_ib = q_base_imu.conjugate().toRotationMatrix();
  const Eigen::Vector3d a_imu = r_ib * a_base, w_imu = r_ib * w_base;
  sensor_msgs::Imu m;
  m.linear_acceleration.x = a_imu.x();
  m.linear_acceleration.y = a_imu.y();
  m.linear_acceleration.z = a_imu.z();
  m.angular_velocity.x = w_imu.x();
  m.angular_velocity.y = w_imu.y();
  m.angular_velocity.z = w_imu.z();
  m.orientation = quat(q_enu_base * q_base_imu);  // the IMU's own orientation in ENU
  uf::ImuSample s;
  ASSERT_EQ(to_imu(m, 3.0, q_base_imu, s), Refusal::none);
  EXPECT_LT((s.accel_mps2 - a_base).norm(), 1e-12);
  EXPECT_LT((s.gyro_rps - w_base).norm(), 1e-12);
  ASSERT_TRUE(s.orientation.has_value());
  EXPECT_LT(s.orientation->angularDistance(q_enu_base), 1e-12);
  EXPECT_EQ(s.origin, uf::Origin::other);

  m.orientation_covariance[0] = -1.0;  // no orientation
  ASSERT_EQ(to_imu(m, 3.0, q_base_imu, s), Refusal::none);
  EXPECT_FALSE(s.orientation.has_value());
  bool orientation_invalid = true;
  ASSERT_EQ(to_imu(m, 3.0, q_base_imu, s, &orientation_invalid), Refusal::none);
  EXPECT_FALSE(orientation_invalid);
  m.orientation_covariance[0] = 0.0;
  m.orientation.w = 0.0, m.orientation.x = 0.0, m.orientation.y = 0.0, m.orientation.z = 0.0;
  // A zero quaternion whose covariance says it is given (drivers do send it): the rates and the
  // acceleration still count, the orientation is left out and flagged.
  ASSERT_EQ(to_imu(m, 3.0, q_base_imu, s, &orientation_invalid), Refusal::none);
  EXPECT_TRUE(orientation_invalid);
  EXPECT_FALSE(s.orientation.has_value());
  EXPECT_LT((s.accel_mps2 - a_base).norm(), 1e-12);
  EXPECT_LT((s.gyro_rps - w_base).norm(), 1e-12);
  m.orientation.w = std::nan("");
  ASSERT_EQ(to_imu(m, 3.0, q_base_imu, s, &orientation_invalid), Refusal::none);
  EXPECT_TRUE(orientation_invalid);
  EXPECT_FALSE(s.orientation.has_value());
  m.orientation_covariance[0] = -1.0;
  m.angular_velocity_covariance[0] = -1.0;  // no rates: nothing the model can use
  EXPECT_EQ(to_imu(m, 3.0, q_base_imu, s), Refusal::missing_field);
}

TEST(Odometry, PoseInOdomTwistInBase) {
  uf::NavState s;
  s.flags = uf::kNavInitialised;
  s.east_m = 10.0;
  s.north_m = -5.0;
  s.yaw_rad = M_PI / 2;  // facing North
  s.ve_mps = 0.0;
  s.vn_mps = 5.0;        // moving North: straight ahead
  s.covariance.setZero();
  s.covariance(0, 0) = 4.0;
  s.covariance(1, 1) = 9.0;
  s.covariance(0, 1) = s.covariance(1, 0) = 1.0;
  s.covariance(2, 2) = 0.01;
  s.covariance(3, 3) = 0.04;
  s.covariance(4, 4) = 1e-4;
  s.covariance(0, 4) = s.covariance(4, 0) = 0.002;
  Frames f;
  f.odom = "odom";
  f.base = "base_link";
  nav_msgs::Odometry o;
  to_odometry(s, ros::Time(5, 0), f, 0.1, 0.0004, o);
  EXPECT_EQ(o.header.frame_id, "odom");
  EXPECT_EQ(o.child_frame_id, "base_link");
  EXPECT_DOUBLE_EQ(o.pose.pose.position.x, 10.0);
  EXPECT_DOUBLE_EQ(o.pose.pose.position.y, -5.0);
  EXPECT_NEAR(yaw_of(to_eigen(o.pose.pose.orientation)), M_PI / 2, 1e-12);
  EXPECT_NEAR(o.twist.twist.linear.x, 5.0, 1e-12);  // forward
  EXPECT_NEAR(o.twist.twist.linear.y, 0.0, 1e-12);  // no sideways motion
  EXPECT_DOUBLE_EQ(o.twist.twist.angular.z, 0.1);
  // pose covariance: (x, y, z, roll, pitch, yaw), row-major
  EXPECT_DOUBLE_EQ(o.pose.covariance[0], 4.0);
  EXPECT_DOUBLE_EQ(o.pose.covariance[1], 1.0);
  EXPECT_DOUBLE_EQ(o.pose.covariance[7], 9.0);
  EXPECT_DOUBLE_EQ(o.pose.covariance[35], 1e-4);
  EXPECT_DOUBLE_EQ(o.pose.covariance[5], 0.002);
  EXPECT_DOUBLE_EQ(o.pose.covariance[30], 0.002);
  EXPECT_DOUBLE_EQ(o.pose.covariance[14], kUnknownVariance);
  // twist covariance in base_link: forward = north (var 0.04), left = -east (0.01) plus the
  // yaw error times the speed: 25 * 1e-4.
  EXPECT_NEAR(o.twist.covariance[0], 0.04, 1e-12);
  EXPECT_NEAR(o.twist.covariance[7], 0.01 + 25.0 * 1e-4, 1e-12);
  EXPECT_DOUBLE_EQ(o.twist.covariance[35], 0.0004);
}

TEST(Odometry, BodyVelocityCovarianceIsTheJacobianOfFiniteDifferences) {
  // J from body_velocity against central differences of v_b(ve, vn, yaw).
  uf::NavState s;
  s.ve_mps = 2.0;
  s.vn_mps = -1.0;
  s.yaw_rad = 0.7;
  auto vb = [](double ve, double vn, double yaw) {
    return Eigen::Vector2d(std::cos(yaw) * ve + std::sin(yaw) * vn, -std::sin(yaw) * ve + std::cos(yaw) * vn);
  };
  const double h = 1e-6;
  Eigen::Matrix<double, 2, 3> J;
  J.col(0) = (vb(2.0 + h, -1.0, 0.7) - vb(2.0 - h, -1.0, 0.7)) / (2 * h);
  J.col(1) = (vb(2.0, -1.0 + h, 0.7) - vb(2.0, -1.0 - h, 0.7)) / (2 * h);
  J.col(2) = (vb(2.0, -1.0, 0.7 + h) - vb(2.0, -1.0, 0.7 - h)) / (2 * h);
  Eigen::Matrix3d P;
  P << 0.02, 0.005, 0.001, 0.005, 0.03, -0.002, 0.001, -0.002, 0.004;
  s.covariance.setZero();
  s.covariance.block<3, 3>(2, 2) = P;
  Eigen::Vector2d v;
  Eigen::Matrix2d C;
  body_velocity(s, v, C);
  EXPECT_LT((v - vb(2.0, -1.0, 0.7)).norm(), 1e-12);
  EXPECT_LT((C - J * P * J.transpose()).norm(), 1e-8);
}

TEST(Odometry, FusedNavSatFix) {
  uf::NavState s;
  s.lat_deg = 50.77;
  s.lon_deg = -1.29;
  s.covariance(0, 0) = 0.5;
  s.covariance(1, 1) = 0.6;
  s.covariance(0, 1) = s.covariance(1, 0) = 0.1;
  sensor_msgs::NavSatFix m;
  s.flags = uf::kNavInitialised | uf::kNavGpsAided | uf::kNavCompassAided | uf::kNavImuOk;
  to_navsatfix(s, ros::Time(7, 0), "base_link", m);
  EXPECT_EQ(m.status.status, sensor_msgs::NavSatStatus::STATUS_FIX);
  EXPECT_DOUBLE_EQ(m.latitude, 50.77);
  EXPECT_DOUBLE_EQ(m.longitude, -1.29);
  EXPECT_TRUE(std::isnan(m.altitude));
  EXPECT_DOUBLE_EQ(m.position_covariance[0], 0.5);
  EXPECT_DOUBLE_EQ(m.position_covariance[1], 0.1);
  EXPECT_DOUBLE_EQ(m.position_covariance[4], 0.6);
  EXPECT_EQ(m.position_covariance_type, sensor_msgs::NavSatFix::COVARIANCE_TYPE_KNOWN);
  // Dead reckoning: no fix used within gps.timeout_s. The prediction is published, not as a fix.
  s.flags = uf::kNavInitialised | uf::kNavDeadReckoning | uf::kNavCompassAided | uf::kNavImuOk;
  to_navsatfix(s, ros::Time(8, 0), "base_link", m);
  EXPECT_EQ(m.status.status, sensor_msgs::NavSatStatus::STATUS_NO_FIX);
  EXPECT_DOUBLE_EQ(m.latitude, 50.77);
  EXPECT_DOUBLE_EQ(m.position_covariance[0], 0.5);
}

TEST(TimeBase, StampsSurviveTheRoundTripExactly) {
  TimeBase tb;
  const ros::Time first(1700000123, 456789123);
  const double t0 = tb.to_engine(first);
  EXPECT_NEAR(t0, 0.456789123, 1e-12);
  EXPECT_EQ(tb.to_ros(t0), first);
  for (std::uint32_t k = 0; k < 100000; k += 7) {
    const ros::Time st = first + ros::Duration(0, 0) + ros::Duration(k * 0.001);
    EXPECT_EQ(tb.to_ros(tb.to_engine(st)), st) << k;
  }
  // Before the origin (a bag played again from an earlier time): negative seconds, still exact.
  const ros::Time earlier(1700000100, 1000);
  EXPECT_LT(tb.to_engine(earlier), 0.0);
  EXPECT_EQ(tb.to_ros(tb.to_engine(earlier)), earlier);
}

namespace {
XmlRpc::XmlRpcValue section(std::initializer_list<std::pair<const char*, XmlRpc::XmlRpcValue>> kv) {
  XmlRpc::XmlRpcValue v;
  v.begin();  // make it a struct even when empty
  for (auto& p : kv) v[p.first] = p.second;
  return v;
}
std::string load_error(XmlRpc::XmlRpcValue all) {
  uf::EngineConfig e;
  NodeParams n;
  try {
    load_params(all, e, n);
  } catch (const uf::ConfigError& err) {
    return err.what();
  }
  return "";
}
}  // namespace

TEST(Params, NoParametersAreTheLibrarysDefaults) {
  uf::EngineConfig e;
  NodeParams n;
  load_params(XmlRpc::XmlRpcValue(), e, n);
  uf::EngineConfig d;
  uf::visit_config(e, [&](const uf::KeyInfo& k, const auto& v) {
    bool same = false;
    uf::visit_config(d, [&](const uf::KeyInfo& k2, const auto& v2) {
      if (std::string(k.section) == k2.section && std::string(k.key) == k2.key) same = static_cast<double>(v) == static_cast<double>(v2);
    });
    EXPECT_TRUE(same) << k.name();
  });
  EXPECT_EQ(n.frames.odom, "odom");
  EXPECT_EQ(n.frames.base, "base_link");
  EXPECT_DOUBLE_EQ(n.frequency, 50.0);
  EXPECT_TRUE(n.publish_tf);
  EXPECT_EQ(n.heading, HeadingConvention::enu);
}

TEST(Params, EverySchemaKeyIsAParameter) {
  // Every key, set to a value other than its default (inside its range), comes back.
  uf::EngineConfig want;
  XmlRpc::XmlRpcValue all;
  uf::visit_config(want, [&](const uf::KeyInfo& k, auto& v) {
    using T = std::decay_t<decltype(v)>;
    if constexpr (std::is_same_v<T, bool>) {
      v = !v;
      all[k.section][k.key] = v;
    } else if constexpr (std::is_same_v<T, int>) {
      v = static_cast<int>(k.range.hi) > v ? v + 1 : v - 1;
      all[k.section][k.key] = v;
    } else {
      const double nv = k.range.contains(v * 1.01) ? v * 1.01 : (k.range.contains(v + 0.01) ? v + 0.01 : v - 0.01);
      v = nv;
      all[k.section][k.key] = v;
    }
  });
  want.timing.jump_s = std::min(want.timing.jump_s, want.timing.max_gap_s);  // keep the cross-key rules
  all["timing"]["jump_s"] = want.timing.jump_s;
  uf::EngineConfig got;
  NodeParams n;
  ASSERT_NO_THROW(load_params(all, got, n));
  std::map<std::string, double> w;
  uf::visit_config(want, [&](const uf::KeyInfo& k, const auto& v) { w[k.name()] = static_cast<double>(v); });
  uf::visit_config(got, [&](const uf::KeyInfo& k, const auto& v) { EXPECT_EQ(static_cast<double>(v), w[k.name()]) << k.name(); });
}

TEST(Params, TypesRangesAndNamesAreChecked) {
  EXPECT_EQ(load_error(section({{"gps", section({{"std_m_at_hdop1", 1.5}, {"min_sats", 6}})}})), "");
  EXPECT_EQ(load_error(section({{"compass", section({{"std_deg", 2}})}})), "") << "an integer where a number is wanted";
  EXPECT_NE(load_error(section({{"compass", section({{"std_deg", std::string("two")}})}})).find("~compass/std_deg"), std::string::npos);
  EXPECT_NE(load_error(section({{"compass", section({{"std_deg", std::string("2x")}})}})).find("~compass/std_deg"), std::string::npos);
  EXPECT_NE(load_error(section({{"gps", section({{"min_sats", 4.5}})}})).find("integer"), std::string::npos);
  EXPECT_NE(load_error(section({{"gps", section({{"use_velocity", 1}})}})).find("true or false"), std::string::npos);
  EXPECT_NE(load_error(section({{"gps", section({{"std_m_at_hdop", 1.0}})}})).find("~gps/std_m_at_hdop"), std::string::npos);
  EXPECT_NE(load_error(section({{"gpss", section({{"std_m_at_hdop1", 1.0}})}})).find("~gpss"), std::string::npos);
  EXPECT_NE(load_error(section({{"publis_tf", false}})).find("~publis_tf"), std::string::npos);
  EXPECT_NE(load_error(section({{"gps", section({{"max_hdop", -1.0}})}})).find("gps.max_hdop"), std::string::npos);
  EXPECT_NE(load_error(section({{"frequency", 0.0}})).find("~frequency"), std::string::npos);
  EXPECT_NE(load_error(section({{"heading_convention", std::string("ned")}})).find("heading_convention"), std::string::npos);
  EXPECT_NE(load_error(section({{"datum_latitude", 50.0}})).find("datum_longitude"), std::string::npos);
  EXPECT_NE(load_error(section({{"odom_frame", std::string("base_link")}})).find("odom_frame"), std::string::npos);
}

TEST(Params, NumbersThatRosparamReadsAsStringsAreNumbers) {
  // config/usv_fusion.yaml writes 1e-3; PyYAML (YAML 1.1) loads that as the string "1e-3".
  uf::EngineConfig e;
  NodeParams n;
  load_params(section({{"imu", section({{"yaw_rate_psd_without_imu", std::string("1e-3")}, {"accel_bias_psd", std::string("2E-7")}})}}), e, n);
  EXPECT_DOUBLE_EQ(e.imu.yaw_rate_psd_without_imu, 1e-3);
  EXPECT_DOUBLE_EQ(e.imu.accel_bias_psd, 2e-7);
  EXPECT_NE(load_error(section({{"gps", section({{"min_sats", std::string("4")}})}})).find("integer"), std::string::npos)
      << "only number keys take numeric strings";
}

TEST(Params, DatumLatitudeLongitudeSetTheOrigin) {
  uf::EngineConfig e;
  NodeParams n;
  load_params(section({{"datum_latitude", 50.77}, {"datum_longitude", -1.29}, {"datum", section({{"alt_m", 3.0}})},
                       {"odom_frame", std::string("/odom_b")}, {"heading_convention", std::string("compass")}}),
              e, n);
  EXPECT_TRUE(e.datum.use_configured);
  EXPECT_DOUBLE_EQ(e.datum.lat_deg, 50.77);
  EXPECT_DOUBLE_EQ(e.datum.lon_deg, -1.29);
  EXPECT_DOUBLE_EQ(e.datum.alt_m, 3.0);
  EXPECT_EQ(n.frames.odom, "odom_b");  // tf2 frame ids have no leading slash
  EXPECT_EQ(n.heading, HeadingConvention::compass);
}

TEST(Params, DiagnosticPeriodIsDiagnosticUpdatersName) {
  uf::EngineConfig e;
  NodeParams n;
  load_params(section({{"diagnostic_period", 0.25}}), e, n);
  EXPECT_DOUBLE_EQ(n.diagnostics_period_s, 0.25);
  load_params(section({{"diagnostics_period", 2.0}}), e, n);  // the node's first name for it
  EXPECT_DOUBLE_EQ(n.diagnostics_period_s, 2.0);
  EXPECT_NE(load_error(section({{"diagnostic_period", 0.0}})).find("~diagnostic_period"), std::string::npos);
  EXPECT_NE(load_error(section({{"diagnostic_period", 1.0}, {"diagnostics_period", 1.0}})).find("~diagnostic_period"),
            std::string::npos);
}

TEST(Params, RobotLocalizationKeysSayWhatToUseInstead) {
  auto err = [](const char* key, XmlRpc::XmlRpcValue v) { return load_error(section({{key, v}})); };
  const std::string two_d = err("two_d_mode", true);
  EXPECT_NE(two_d.find("~two_d_mode"), std::string::npos) << two_d;
  EXPECT_NE(two_d.find("planar"), std::string::npos) << two_d;
  const std::string base = err("base_link_frame", std::string("base_link"));
  EXPECT_NE(base.find("~base_link_frame"), std::string::npos) << base;
  EXPECT_NE(base.find("~base_frame"), std::string::npos) << base;
  EXPECT_NE(err("world_frame", std::string("odom")).find("~odom_frame"), std::string::npos);
  EXPECT_NE(err("broadcast_utm_transform", true).find("~publish_utm_tf"), std::string::npos);
  EXPECT_NE(err("magnetic_declination_radians", 0.1).find("~compass/magnetic_variation_deg"), std::string::npos);
  EXPECT_NE(err("imu0", std::string("imu/data")).find("remap"), std::string::npos);
  // Not robot_localization's: named, with no hint.
  const std::string other = err("two_d_mod", true);
  EXPECT_NE(other.find("~two_d_mod'"), std::string::npos) << other;
  EXPECT_EQ(other.find("robot_localization"), std::string::npos) << other;
}

TEST(Params, DatumAsRobotLocalizationsList) {
  uf::EngineConfig e;
  NodeParams n;
  XmlRpc::XmlRpcValue d;
  d[0] = 50.77;
  d[1] = -1.29;
  d[2] = 0.0;  // robot_localization's yaw: not used
  load_params(section({{"datum", d}}), e, n);
  EXPECT_TRUE(e.datum.use_configured);
  EXPECT_DOUBLE_EQ(e.datum.lat_deg, 50.77);
  EXPECT_DOUBLE_EQ(e.datum.lon_deg, -1.29);
  XmlRpc::XmlRpcValue two;
  two[0] = 50;  // integers are numbers
  two[1] = std::string("-1.5");
  load_params(section({{"datum", two}}), e, n);
  EXPECT_DOUBLE_EQ(e.datum.lat_deg, 50.0);
  EXPECT_DOUBLE_EQ(e.datum.lon_deg, -1.5);
  XmlRpc::XmlRpcValue one;
  one[0] = 50.0;
  EXPECT_NE(load_error(section({{"datum", one}})).find("[lat, lon, yaw]"), std::string::npos);
  XmlRpc::XmlRpcValue bad = d;
  bad[1] = std::string("west");
  EXPECT_NE(load_error(section({{"datum", bad}})).find("~datum"), std::string::npos);
  EXPECT_NE(load_error(section({{"datum", d}, {"datum_latitude", 1.0}, {"datum_longitude", 1.0}})).find("not both"),
            std::string::npos);
  XmlRpc::XmlRpcValue far = d;
  far[0] = 91.0;
  EXPECT_NE(load_error(section({{"datum", far}})), "") << "the library's range check applies";
}

TEST(Launch, AParameterErrorDoesNotEndTheWholeLaunchUnlessAsked) {
  std::ifstream f(USV_FUSION_ROS_LAUNCH_FILE);
  ASSERT_TRUE(f) << USV_FUSION_ROS_LAUNCH_FILE;
  const std::string text((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  EXPECT_EQ(text.find("required=\"true\""), std::string::npos);
  EXPECT_NE(text.find("required=\"$(arg required)\""), std::string::npos);
  EXPECT_NE(text.find("<arg name=\"required\" default=\"false\"/>"), std::string::npos);
}

TEST(Engine, NoFixNavSatFixIsCountedAndNeverUsed) {
  uf::FusionEngine e;
  uf::GpsFix f;
  ASSERT_EQ(to_fix(navsatfix(sensor_msgs::NavSatStatus::STATUS_NO_FIX, 0.0, 0.0), 1.0, f), Refusal::none);
  e.push(f);
  EXPECT_EQ(e.counters().gps_no_fix, 1u);
  EXPECT_EQ(e.counters().samples(), 1u);
  EXPECT_FALSE(e.initialised());
}

TEST(Engine, NavSatFixCovarianceSetsTheFixNoise) {
  // Two engines, the same fixes and headings, the NavSatFix covariance 0.25 m^2 in one and
  // 25 m^2 in the other: the library uses the receiver's own figure (GpsFix::std_en_m) as the
  // fix's white noise. The paper's conditions leave out the embedded defaults' Gauss-Markov part
  // (1.25 m, unobservable in 2 s), which would otherwise dominate both.
  auto run = [](double var) {
    uf::FusionEngine e(uf::paper_conditions());
    for (int i = 0; i < 20; ++i) {
      const double t = 0.1 * i;
      geometry_msgs::QuaternionStamped h;
      h.quaternion = yaw_quaternion(0.3);
      uf::CompassHeading ch;
      to_heading(h, t, HeadingConvention::enu, 0.0, ch);
      e.push(ch);
      auto m = navsatfix(sensor_msgs::NavSatStatus::STATUS_FIX, 50.8, -1.3);
      m.position_covariance_type = sensor_msgs::NavSatFix::COVARIANCE_TYPE_DIAGONAL_KNOWN;
      m.position_covariance[0] = m.position_covariance[4] = var;
      uf::GpsFix f;
      to_fix(m, t + 0.05, f);
      e.push(f);
    }
    EXPECT_TRUE(e.initialised());
    return e.state().std_east_m;
  };
  const double tight = run(0.25), loose = run(25.0);
  std::printf("  fused std after 20 fixes: %.3f m (NavSatFix std 0.5 m), %.3f m (5 m)\n", tight, loose);
  EXPECT_LT(tight, 0.5);
  EXPECT_GT(loose, 3.0 * tight);
}
