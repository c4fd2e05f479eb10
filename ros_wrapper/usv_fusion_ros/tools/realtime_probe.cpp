// realtime_probe: measures a running usv_fusion_node in real time (README, "Real time and CPU").
// It publishes a simulated run as a driver set would: sensor_msgs/Imu at 1 kHz, NavSatFix and
// TwistStamped at 10 Hz, QuaternionStamped heading at 20 Hz, each stamped with the wall clock at
// the moment it is sent, on an absolute-deadline schedule. It subscribes to odometry/filtered and
// reports:
//   - latency: for every odometry message, its receipt time minus the send time of the message
//     whose stamp it carries (the newest sample it includes; with a 1 kHz IMU that is an Imu),
//     median / p99 / max over the measurement window;
//   - drops: messages sent per topic against the node's own received / pushed counters and the
//     engine's sample count (from /diagnostics);
//   - CPU: the node's utime + stime from /proc/<pid>/stat over the window, in % of one core.
// Usage: realtime_probe [--duration S] [--warmup S] [--pid PID] [--imu-hz N] [--gps-hz N] [--heading-hz N]
#include <diagnostic_msgs/DiagnosticArray.h>
#include <geometry_msgs/QuaternionStamped.h>
#include <geometry_msgs/TwistStamped.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/NavSatFix.h>

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>
#include <string>
#include <unordered_map>
#include <vector>

#include <usv_fusion/nmea/decoder.hpp>
#include <usv_fusion/sim/scenarios.hpp>
#include <usv_fusion/sim/simulator.hpp>

namespace uf = usv_fusion;

namespace {

std::int64_t mono_ns() {
  timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}

void sleep_until_ns(std::int64_t t) {
  timespec ts;
  ts.tv_sec = static_cast<time_t>(t / 1000000000LL);
  ts.tv_nsec = static_cast<long>(t % 1000000000LL);
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

/// utime + stime of a process, in seconds (fields 14 and 15 of /proc/<pid>/stat).
double cpu_seconds(int pid) {
  std::ifstream f("/proc/" + std::to_string(pid) + "/stat");
  std::string s((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  const auto close = s.rfind(')');
  if (close == std::string::npos) return std::nan("");
  std::istringstream in(s.substr(close + 2));
  std::string field;
  double ut = 0, st = 0;
  for (int i = 3; i <= 15 && (in >> field); ++i) {
    if (i == 14) ut = std::stod(field);
    if (i == 15) st = std::stod(field);
  }
  return (ut + st) / static_cast<double>(sysconf(_SC_CLK_TCK));
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const std::size_t i = std::min(v.size() - 1, static_cast<std::size_t>(std::ceil(p * static_cast<double>(v.size()))) - (p > 0 ? 1 : 0));
  return v[i];
}

enum Kind : std::uint8_t { kImu, kFix, kVel, kHeading };
struct Event {
  double t;
  Kind kind;
  uf::SensorSample sample;
};

struct Args {
  double duration = 60.0, warmup = 5.0;
  int pid = 0;
  double imu_hz = 1000.0, gps_hz = 10.0, heading_hz = 20.0;
};

Args parse(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    auto next = [&]() -> double {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "realtime_probe: %s needs a value\n", k.c_str());
        std::exit(2);
      }
      return std::atof(argv[++i]);
    };
    if (k == "--duration") a.duration = next();
    else if (k == "--warmup") a.warmup = next();
    else if (k == "--pid") a.pid = static_cast<int>(next());
    else if (k == "--imu-hz") a.imu_hz = next();
    else if (k == "--gps-hz") a.gps_hz = next();
    else if (k == "--heading-hz") a.heading_hz = next();
    else {
      std::fprintf(stderr, "usage: realtime_probe [--duration S] [--warmup S] [--pid PID] [--imu-hz N] [--gps-hz N] [--heading-hz N]\n");
      std::exit(2);
    }
  }
  return a;
}

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "realtime_probe", ros::init_options::AnonymousName);
  const Args args = parse(argc, argv);
  ros::NodeHandle nh;

  // The simulated run, decoded by the library, cut to warm-up + duration + 2 s.
  uf::sim::SimConfig cfg;
  cfg.imu.rate_hz = args.imu_hz;
  cfg.gps.rate_hz = args.gps_hz;
  cfg.compass.rate_hz = args.heading_hz;
  uf::sim::Scenario scenario = uf::sim::scenario2();  // its first leg: 2.1 km, 350 s at 6 m/s
  scenario.waypoints.resize(2);
  scenario.waypoint_names.resize(2);
  const uf::sim::Simulator sim(scenario, cfg, 1);
  if (args.warmup + args.duration + 2.0 > sim.duration()) {
    std::fprintf(stderr, "realtime_probe: at most %.0f s of warm-up + measurement\n", sim.duration() - 2.0);
    return 2;
  }
  const double horizon = args.warmup + args.duration + 2.0;
  std::vector<Event> events;
  events.reserve(static_cast<std::size_t>(horizon * (args.imu_hz + args.gps_hz * 2 + args.heading_hz)) + 16);
  {
    uf::nmea::SampleDecoder decoder;
    sim.run([](const uf::sim::TruthSample&) {},
            [&](double t, const char*, std::string_view sentence) {
              if (t > horizon) return;
              const auto r = decoder.decode(sentence, t);
              for (int i = 0; i < r.count; ++i) {
                const auto& s = r.samples[static_cast<std::size_t>(i)];
                if (std::holds_alternative<uf::ImuSample>(s)) events.push_back({t, kImu, s});
                else if (const auto* f = std::get_if<uf::GpsFix>(&s); f && f->origin == uf::Origin::gga) events.push_back({t, kFix, s});
                else if (std::holds_alternative<uf::GpsVelocity>(s)) events.push_back({t, kVel, s});
                else if (std::holds_alternative<uf::CompassHeading>(s)) events.push_back({t, kHeading, s});
              }
            });
  }

  auto imu_pub = nh.advertise<sensor_msgs::Imu>("imu/data", 1000);
  auto fix_pub = nh.advertise<sensor_msgs::NavSatFix>("fix", 100);
  auto vel_pub = nh.advertise<geometry_msgs::TwistStamped>("vel", 100);
  auto heading_pub = nh.advertise<geometry_msgs::QuaternionStamped>("heading", 100);

  std::mutex mu;
  std::unordered_map<std::uint64_t, std::pair<std::int64_t, Kind>> sent_at;  // stamp ns -> send time, kind
  sent_at.reserve(events.size() * 2);
  std::atomic<bool> measuring{false};
  std::vector<double> lat_imu, lat_other;
  std::uint64_t odom_in_window = 0, unmatched = 0;
  std::map<std::string, diagnostic_msgs::DiagnosticStatus> diag;

  auto odom_sub = nh.subscribe<nav_msgs::Odometry>(
      "odometry/filtered", 10000,
      [&](const nav_msgs::OdometryConstPtr& m) {
        const std::int64_t now = mono_ns();
        std::lock_guard<std::mutex> l(mu);
        if (!measuring) return;
        ++odom_in_window;
        const auto it = sent_at.find(m->header.stamp.toNSec());
        if (it == sent_at.end()) {
          ++unmatched;
          return;
        }
        const double ms = static_cast<double>(now - it->second.first) * 1e-6;
        (it->second.second == kImu ? lat_imu : lat_other).push_back(ms);
      },
      ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay());
  auto diag_sub = nh.subscribe<diagnostic_msgs::DiagnosticArray>("/diagnostics", 100, [&](const diagnostic_msgs::DiagnosticArrayConstPtr& m) {
    std::lock_guard<std::mutex> l(mu);
    // "<node>: filter", as diagnostic_updater names them: keyed by the part after the node's name.
    for (const auto& s : m->status) {
      const auto colon = s.name.find(": ");
      diag[colon == std::string::npos ? s.name : s.name.substr(colon + 2)] = s;
    }
  });

  ros::AsyncSpinner spinner(1);
  spinner.start();

  // Wait for the node.
  for (int i = 0; i < 200 && (imu_pub.getNumSubscribers() == 0 || fix_pub.getNumSubscribers() == 0 ||
                              heading_pub.getNumSubscribers() == 0 || vel_pub.getNumSubscribers() == 0 ||
                              odom_sub.getNumPublishers() == 0); ++i)
    ros::WallDuration(0.05).sleep();
  if (imu_pub.getNumSubscribers() == 0 || odom_sub.getNumPublishers() == 0) {
    std::fprintf(stderr, "realtime_probe: no usv_fusion_node on imu/data and odometry/filtered\n");
    return 1;
  }
  ros::WallDuration(0.5).sleep();

  std::printf("realtime_probe: %zu messages over %.0f s (IMU %.0f Hz, fix+vel %.0f Hz, heading %.0f Hz); "
              "warm-up %.0f s, measuring %.0f s\n",
              events.size(), horizon, args.imu_hz, args.gps_hz, args.heading_hz, args.warmup, args.duration);
  std::uint64_t sent[4] = {0, 0, 0, 0};
  std::int64_t late_max_ns = 0;
  double cpu0 = 0, cpu1 = 0;
  std::int64_t w0 = 0, w1 = 0;
  const std::int64_t start = mono_ns() + 100000000LL;
  sensor_msgs::Imu imu;
  imu.header.frame_id = "base_link";
  for (int i = 0; i < 9; i += 4) {
    imu.linear_acceleration_covariance[i] = 0.05 * 0.05;
    imu.angular_velocity_covariance[i] = 0.002 * 0.002;
    imu.orientation_covariance[i] = i == 8 ? 3e-4 : 3e-6;
  }
  for (const auto& e : events) {
    const std::int64_t due = start + static_cast<std::int64_t>(e.t * 1e9);
    sleep_until_ns(due);
    if (!ros::ok()) break;
    const std::int64_t now = mono_ns();
    late_max_ns = std::max(late_max_ns, now - due);
    if (w0 == 0 && e.t >= args.warmup) {
      std::lock_guard<std::mutex> l(mu);
      measuring = true;
      cpu0 = args.pid ? cpu_seconds(args.pid) : 0;
      w0 = now;
    }
    if (measuring && w1 == 0 && e.t >= args.warmup + args.duration) {
      cpu1 = args.pid ? cpu_seconds(args.pid) : 0;
      w1 = now;
      std::lock_guard<std::mutex> l(mu);
      measuring = false;
    }
    ros::Time stamp = ros::Time::now();
    {
      std::lock_guard<std::mutex> l(mu);
      // Stamps are unique: a message that would share one with the previous gets the next ns.
      while (sent_at.count(stamp.toNSec())) stamp = stamp + ros::Duration(0, 1);
      sent_at[stamp.toNSec()] = {mono_ns(), e.kind};
    }
    switch (e.kind) {
      case kImu: {
        const auto& s = std::get<uf::ImuSample>(e.sample);
        imu.header.stamp = stamp;
        imu.linear_acceleration.x = s.accel_mps2.x();
        imu.linear_acceleration.y = s.accel_mps2.y();
        imu.linear_acceleration.z = s.accel_mps2.z();
        imu.angular_velocity.x = s.gyro_rps.x();
        imu.angular_velocity.y = s.gyro_rps.y();
        imu.angular_velocity.z = s.gyro_rps.z();
        imu.orientation.w = s.orientation->w();
        imu.orientation.x = s.orientation->x();
        imu.orientation.y = s.orientation->y();
        imu.orientation.z = s.orientation->z();
        imu_pub.publish(imu);
        break;
      }
      case kFix: {
        const auto& f = std::get<uf::GpsFix>(e.sample);
        sensor_msgs::NavSatFix m;
        m.header.stamp = stamp;
        m.header.frame_id = "gps";
        m.status.status = sensor_msgs::NavSatStatus::STATUS_FIX;
        m.latitude = f.lat_deg;
        m.longitude = f.lon_deg;
        m.altitude = f.alt_m.value_or(0.0);
        m.position_covariance = {6.25, 0, 0, 0, 6.25, 0, 0, 0, 16.0};
        m.position_covariance_type = sensor_msgs::NavSatFix::COVARIANCE_TYPE_APPROXIMATED;
        fix_pub.publish(m);
        break;
      }
      case kVel: {
        const auto& v = std::get<uf::GpsVelocity>(e.sample);
        geometry_msgs::TwistStamped m;
        m.header.stamp = stamp;
        m.header.frame_id = "gps";
        const double c = uf::deg2rad(v.course_true_deg.value_or(0.0));
        m.twist.linear.x = v.speed_mps * std::sin(c);
        m.twist.linear.y = v.speed_mps * std::cos(c);
        vel_pub.publish(m);
        break;
      }
      case kHeading: {
        const auto& h = std::get<uf::CompassHeading>(e.sample);
        const double yaw = uf::heading_deg_to_yaw(uf::true_heading_deg(h, 0.0));
        geometry_msgs::QuaternionStamped m;
        m.header.stamp = stamp;
        m.header.frame_id = "base_link";
        m.quaternion.z = std::sin(0.5 * yaw);
        m.quaternion.w = std::cos(0.5 * yaw);
        heading_pub.publish(m);
        break;
      }
    }
    ++sent[e.kind];
  }
  // Let the node report its counters (diagnostics: 1 Hz).
  ros::WallDuration(2.5).sleep();
  spinner.stop();

  std::lock_guard<std::mutex> l(mu);
  const double window_s = static_cast<double>(w1 - w0) * 1e-9;
  std::printf("sent: imu %lu, fix %lu, vel %lu, heading %lu; publisher's worst lateness %.3f ms\n",
              static_cast<unsigned long>(sent[kImu]), static_cast<unsigned long>(sent[kFix]), static_cast<unsigned long>(sent[kVel]),
              static_cast<unsigned long>(sent[kHeading]), static_cast<double>(late_max_ns) * 1e-6);
  std::printf("odometry in the %.1f s window: %lu (%.2f Hz), %lu without a matching stamp\n", window_s,
              static_cast<unsigned long>(odom_in_window), static_cast<double>(odom_in_window) / window_s,
              static_cast<unsigned long>(unmatched));
  std::printf("latency Imu -> odometry [ms]: n %zu  median %.3f  p90 %.3f  p99 %.3f  p99.9 %.3f  max %.3f\n", lat_imu.size(),
              percentile(lat_imu, 0.5), percentile(lat_imu, 0.9), percentile(lat_imu, 0.99), percentile(lat_imu, 0.999),
              percentile(lat_imu, 1.0));
  if (!lat_other.empty())
    std::printf("latency other -> odometry [ms]: n %zu  median %.3f  p99 %.3f\n", lat_other.size(), percentile(lat_other, 0.5),
                percentile(lat_other, 0.99));
  if (args.pid)
    std::printf("node CPU (pid %d): %.2f s of CPU in %.1f s = %.2f %% of one core\n", args.pid, cpu1 - cpu0, window_s,
                100.0 * (cpu1 - cpu0) / window_s);
  auto value = [&](const std::string& status, const std::string& key) -> long long {
    const auto it = diag.find(status);
    if (it == diag.end()) return -1;
    for (const auto& kv : it->second.values)
      if (kv.key == key) return std::atoll(kv.value.c_str());
    return -1;
  };
  const char* topics[4] = {"imu/data", "fix", "vel", "heading"};
  bool lost = false;
  long long pushed = 0;
  for (int k = 0; k < 4; ++k) {
    const std::string st = std::string(topics[k]);
    const long long rx = value(st, "received"), px = value(st, "pushed"), rf = value(st, "refused");
    pushed += px;
    std::printf("node %-9s received %lld of %lu, pushed %lld, refused %lld\n", topics[k], rx,
                static_cast<unsigned long>(sent[k]), px, rf);
    lost = lost || rx != static_cast<long long>(sent[k]) || rf != 0;
  }
  const long long samples = value("filter", "samples");
  const long long late = value("filter", "out_of_order") + value("filter", "time_suspect");
  std::printf("engine: %lld samples accounted for (pushed %lld), dropped for their time (out_of_order + time_suspect) %lld\n",
              samples, pushed, late);
  lost = lost || samples != pushed || late != 0;
  std::printf("%s\n", lost ? "RESULT: messages were lost, refused or dropped" : "RESULT: no message lost, refused or dropped");
  return lost ? 1 : 0;
}
