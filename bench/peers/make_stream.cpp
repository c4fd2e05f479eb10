// make_stream: the inputs every peer benchmark reads, from the library's own simulator
// (scenario 2, seed 1: GGA + RMC at 1 Hz, HDG at 10 Hz, VNYMR at 50 Hz, receive-time order).
//   make_stream OUT_DIR [SECONDS] [LOG_SEEDS] [UKF_SECONDS]
// writes, in OUT_DIR:
//   mixed.nmea     the first SECONDS (default 600) s of the stream as raw NMEA, CR LF endings
//   common.nmea    the GGA and RMC sentences of the whole run: the types both our decoder and the
//                  Rust nmea crate parse (the crate has no HDG and no VectorNav VNYMR)
//   ukf_steps.csv  the paper's 5-state UKF driven by the first UKF_SECONDS (default 120) s: one line per step,
//                  "p,dt,ax,ay,w" (predict), "g,east,north" (GPS position), "c,yaw" (compass), after
//                  "x0,..." and "P0,..." (initial state and diagonal covariance)
//   fuse_log.log   LOG_SEEDS (default 8) whole runs of scenario 2 (seeds 1..N) as one timestamped log,
//                  each run 100 s after the previous one ends: fuse_log's end-to-end input
#include <cstdio>
#include <fstream>
#include <iostream>
#include <string>

#include <usv_fusion/core/angles.hpp>
#include <usv_fusion/core/geodesy.hpp>
#include <usv_fusion/replay/log.hpp>
#include <usv_fusion/nmea/decoder.hpp>
#include <usv_fusion/sim/scenarios.hpp>
#include <usv_fusion/sim/simulator.hpp>
#include <usv_fusion/program/guarded_main.hpp>

using namespace usv_fusion;

static int program_main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << "usage: make_stream OUT_DIR [SECONDS] [LOG_SEEDS] [UKF_SECONDS]\n";
    return 2;
  }
  const std::string dir = argv[1];
  const double seconds = argc > 2 ? std::stod(argv[2]) : 600.0;
  const int seeds = argc > 3 ? std::stoi(argv[3]) : 8;
  const double ukf_seconds = argc > 4 ? std::stod(argv[4]) : 120.0;
  const sim::Scenario sc = sim::scenario2();
  sim::SimConfig cfg;
  cfg.truth_lat_lon = false;

  std::ofstream mixed(dir + "/mixed.nmea", std::ios::binary), common(dir + "/common.nmea", std::ios::binary),
      steps(dir + "/ukf_steps.csv", std::ios::binary);
  const LocalTangentPlane plane(sc.datum.lat_deg, sc.datum.lon_deg, sc.datum.h_m);
  nmea::SampleDecoder dec;
  bool have_x0 = false, have_fix = false, have_yaw = false;
  double e0 = 0, n0 = 0, yaw0 = 0, last_imu_t = 0;
  std::size_t n_mixed = 0, n_common = 0, n_steps = 0;
  sim::Simulator(sc, cfg, 1).run([](const sim::TruthSample&) {}, [&](double t, const char*, std::string_view s) {
    const std::string_view type = s.substr(3, 3);
    if (type == "GGA" || type == "RMC") {
      common << s << "\r\n";
      ++n_common;
    }
    if (t > seconds) return;
    mixed << s << "\r\n";
    ++n_mixed;
    if (t > ukf_seconds) return;
    const nmea::DecodeResult r = dec.decode(s, t);
    for (int i = 0; i < r.count; ++i) {
      const SensorSample& x = r.samples[static_cast<std::size_t>(i)];
      char line[200];
      if (const auto* f = std::get_if<GpsFix>(&x); f && f->origin == Origin::gga && f->position_valid) {
        const Eigen::Vector2d en = plane.to_en(f->lat_deg, f->lon_deg);
        if (!have_fix) e0 = en.x(), n0 = en.y(), have_fix = true;
        if (have_x0) std::snprintf(line, sizeof line, "g,%.17g,%.17g\n", en.x(), en.y()), steps << line, ++n_steps;
      } else if (const auto* h = std::get_if<CompassHeading>(&x)) {
        const double yaw = heading_deg_to_yaw(true_heading_deg(*h, 0.0));
        if (!have_yaw) yaw0 = yaw, have_yaw = true;
        if (have_x0) std::snprintf(line, sizeof line, "c,%.17g\n", yaw), steps << line, ++n_steps;
      } else if (const auto* m = std::get_if<ImuSample>(&x)) {
        if (have_x0) {
          std::snprintf(line, sizeof line, "p,%.17g,%.17g,%.17g,%.17g\n", m->t - last_imu_t, m->accel_mps2.x(),
                        m->accel_mps2.y(), m->gyro_rps.z());
          steps << line;
          ++n_steps;
        } else if (have_fix && have_yaw) {
          char x0[200];
          std::snprintf(x0, sizeof x0, "x0,%.17g,%.17g,0,0,%.17g\nP0,25,25,4,4,0.1\n", e0, n0, yaw0);
          steps << x0;
          have_x0 = true;
        }
        last_imu_t = m->t;
      }
    }
  });

  std::ofstream log(dir + "/fuse_log.log", std::ios::binary);
  LogWriter w(log);
  std::size_t n_log = 0;
  double offset = 0.0;
  for (int seed = 1; seed <= seeds; ++seed) {
    const sim::Simulator simulator(sc, cfg, static_cast<std::uint64_t>(seed));
    simulator.run([](const sim::TruthSample&) {}, [&](double t, const char* source, std::string_view s) {
      w.write(offset + t, source, s);
      ++n_log;
    });
    offset += simulator.duration() + 100.0;
  }
  if (!mixed || !common || !steps || !log) {
    std::cerr << "make_stream: writing to " << dir << " failed\n";
    return 1;
  }
  std::printf("{\"mixed_sentences\": %zu, \"common_sentences\": %zu, \"ukf_steps\": %zu, \"fuse_log_lines\": %zu}\n",
              n_mixed, n_common, n_steps, n_log);
  return 0;
}

int main(int argc, char** argv) { return usv_fusion::program::guarded_main("make_stream", argc, argv, program_main); }
