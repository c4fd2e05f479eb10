// replay_seeds: the rostest's scenario (test/replay_scenario.hpp) over many seeds, without ROS
// transport: the same message conversions (conversions.hpp) straight into FusionEngine, scored as
// the rostest scores node a (50 Hz grid, from 30 s after the first output). It shows the spread
// that the rostest's bounds (accuracy, NEES) must hold for any seed, not only seed 0.
//   replay_seeds [SEEDS]
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include <usv_fusion/engine.hpp>

#include "../test/replay_scenario.hpp"
#include "usv_fusion_ros/conversions.hpp"

using namespace usv_fusion;
using namespace usv_fusion_ros;

int main(int argc, char** argv) {
  const int seeds = argc > 1 ? std::atoi(argv[1]) : 20;
  const auto cfg_sim = test::replay_sim_config();
  std::printf("seed  pos_rmse_m  raw_gps_rmse_m  heading_rmse_deg  vel_rmse_mps  nees_pose(3)  nees_twist(2)\n");
  for (int seed = 0; seed < seeds; ++seed) {
    const sim::Simulator sim(test::replay_scenario(), cfg_sim, static_cast<std::uint64_t>(seed));
    EngineConfig cfg;
    cfg.datum.use_configured = true;
    cfg.datum.lat_deg = test::replay_scenario().datum.lat_deg;
    cfg.datum.lon_deg = test::replay_scenario().datum.lon_deg;
    FusionEngine e(cfg);
    const LocalTangentPlane plane(cfg.datum.lat_deg, cfg.datum.lon_deg, 0.0);
    double next = -1, t_first = -1, sp = 0, sh = 0, sv = 0, np = 0, nt = 0, raw = 0;
    long n = 0, nraw = 0;
    for (const auto& r : test::replay_records(sim)) {
      for (const auto& s : r.samples) {
        if (const auto* f = std::get_if<GpsFix>(&s)) {
          if (f->origin != Origin::gga) continue;
          sensor_msgs::NavSatFix m;
          m.status.status = f->has_position() ? 0 : -1;
          m.latitude = f->lat_deg, m.longitude = f->lon_deg;
          const double sd = cfg_sim.gps.sigma_per_axis_m * f->hdop.value_or(1.0);
          m.position_covariance = {sd * sd, 0, 0, 0, sd * sd, 0, 0, 0, 16.0};
          m.position_covariance_type = sensor_msgs::NavSatFix::COVARIANCE_TYPE_APPROXIMATED;
          GpsFix g;
          to_fix(m, r.t, g);
          e.push(g);
          raw += (plane.to_en(f->lat_deg, f->lon_deg) - sim.trajectory().at(r.t - cfg_sim.gps.latency_s).pos_en).squaredNorm();
          ++nraw;
        } else if (const auto* v = std::get_if<GpsVelocity>(&s)) {
          const double c = deg2rad(v->course_true_deg.value_or(0.0));
          geometry_msgs::TwistStamped m;
          m.twist.linear.x = v->speed_mps * std::sin(c), m.twist.linear.y = v->speed_mps * std::cos(c);
          GpsVelocity g;
          to_velocity(m, r.t, g);
          e.push(g);
        } else if (const auto* h = std::get_if<CompassHeading>(&s)) {
          geometry_msgs::QuaternionStamped m;
          m.quaternion = yaw_quaternion(heading_deg_to_yaw(true_heading_deg(*h, 0.0)));
          CompassHeading g;
          to_heading(m, r.t, HeadingConvention::enu, 0.0, g);
          e.push(g);
        } else if (const auto* i = std::get_if<ImuSample>(&s)) {
          sensor_msgs::Imu m;
          m.linear_acceleration.x = i->accel_mps2.x(), m.linear_acceleration.y = i->accel_mps2.y();
          m.linear_acceleration.z = i->accel_mps2.z();
          m.angular_velocity.x = i->gyro_rps.x(), m.angular_velocity.y = i->gyro_rps.y(), m.angular_velocity.z = i->gyro_rps.z();
          const auto& q = *i->orientation;
          m.orientation.w = q.w(), m.orientation.x = q.x(), m.orientation.y = q.y(), m.orientation.z = q.z();
          ImuSample g;
          to_imu(m, r.t, Eigen::Quaterniond::Identity(), g);
          e.push(g);
          if (!e.initialised() || r.t + 1e-9 < next || std::abs(r.t * 50 - std::round(r.t * 50)) > 1e-6) continue;
          next = std::floor(r.t * 50 + 1e-6 + 1) / 50;
          if (t_first < 0) t_first = r.t;
          if (r.t < t_first + 30.0) continue;
          const NavState st = e.state();
          const auto tr = sim.trajectory().at(r.t);
          nav_msgs::Odometry o;
          to_odometry(st, ros::Time(1000), Frames{}, 0, 0, o);
          const Eigen::Vector3d err(st.east_m - tr.pos_en.x(), st.north_m - tr.pos_en.y(), wrap_pi(st.yaw_rad - tr.yaw_rad));
          Eigen::Matrix3d P;
          const int id[3] = {0, 1, 5};
          for (int a = 0; a < 3; ++a)
            for (int b = 0; b < 3; ++b) P(a, b) = o.pose.covariance[6 * id[a] + id[b]];
          np += err.dot(P.ldlt().solve(err));
          const double cy = std::cos(tr.yaw_rad), sy = std::sin(tr.yaw_rad);
          const Eigen::Vector2d vbt(cy * tr.vel_en.x() + sy * tr.vel_en.y(), -sy * tr.vel_en.x() + cy * tr.vel_en.y());
          const Eigen::Vector2d ev(o.twist.twist.linear.x - vbt.x(), o.twist.twist.linear.y - vbt.y());
          Eigen::Matrix2d C;
          C << o.twist.covariance[0], o.twist.covariance[1], o.twist.covariance[6], o.twist.covariance[7];
          nt += ev.dot(C.ldlt().solve(ev));
          sp += err.head<2>().squaredNorm(), sh += err[2] * err[2], sv += ev.squaredNorm();
          ++n;
        }
      }
    }
    const double dn = static_cast<double>(n), dnraw = static_cast<double>(nraw);
    std::printf("%4d  %10.3f  %14.3f  %16.3f  %12.4f  %12.2f  %13.2f\n", seed, std::sqrt(sp / dn), std::sqrt(raw / dnraw),
                rad2deg(std::sqrt(sh / dn)), std::sqrt(sv / dn), np / dn, nt / dn);
  }
  return 0;
}
