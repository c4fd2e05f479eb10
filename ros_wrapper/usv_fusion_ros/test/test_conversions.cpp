// The node's translations, without a ROS master: messages -> samples, NavState -> messages,
// stamps <-> engine seconds, parameters -> the library's configuration.
#include <gtest/gtest.h>

#include <cmath>

#include <usv_fusion/engine.hpp>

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
  m.orientation_covariance[0] = 0.0;
  m.orientation.w = 0.0, m.orientation.x = 0.0, m.orientation.y = 0.0, m.orientation.z = 0.0;
  EXPECT_EQ(to_imu(m, 3.0, q_base_imu, s), Refusal::bad_orientation);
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
  to_navsatfix(s, ros::Time(7, 0), "base_link", m);
  EXPECT_EQ(m.status.status, sensor_msgs::NavSatStatus::STATUS_FIX);
  EXPECT_DOUBLE_EQ(m.latitude, 50.77);
  EXPECT_DOUBLE_EQ(m.longitude, -1.29);
  EXPECT_TRUE(std::isnan(m.altitude));
  EXPECT_DOUBLE_EQ(m.position_covariance[0], 0.5);
  EXPECT_DOUBLE_EQ(m.position_covariance[1], 0.1);
  EXPECT_DOUBLE_EQ(m.position_covariance[4], 0.6);
  EXPECT_EQ(m.position_covariance_type, sensor_msgs::NavSatFix::COVARIANCE_TYPE_KNOWN);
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

TEST(Params, ParameterServerValuesGoThroughTheLibraryLoader) {
  XmlRpc::XmlRpcValue gps;
  gps["std_m_at_hdop1"] = 1.5;
  gps["min_sats"] = 6;
  gps["use_velocity"] = false;
  XmlRpc::XmlRpcValue compass;
  compass["std_deg"] = 2;  // an int where the library wants a double
  YAML::Node root(YAML::NodeType::Map);
  root["gps"] = to_yaml(gps);
  root["compass"] = to_yaml(compass);
  const uf::EngineConfig c = uf::config_from_yaml(root);
  EXPECT_DOUBLE_EQ(c.gps.std_m_at_hdop1, 1.5);
  EXPECT_EQ(c.gps.min_sats, 6);
  EXPECT_FALSE(c.gps.use_velocity);
  EXPECT_DOUBLE_EQ(c.compass.std_deg, 2.0);
  EXPECT_DOUBLE_EQ(c.gps.timeout_s, uf::EngineConfig{}.gps.timeout_s);  // untouched: the library's default

  XmlRpc::XmlRpcValue bad;
  bad["std_deg"] = std::string("two");
  YAML::Node r2(YAML::NodeType::Map);
  r2["compass"] = to_yaml(bad);
  EXPECT_THROW(uf::config_from_yaml(r2), uf::ConfigError);
  XmlRpc::XmlRpcValue typo;
  typo["std_m_at_hdop"] = 1.0;
  YAML::Node r3(YAML::NodeType::Map);
  r3["gps"] = to_yaml(typo);
  EXPECT_THROW(uf::config_from_yaml(r3), uf::ConfigError);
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
