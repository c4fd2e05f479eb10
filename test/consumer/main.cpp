// A downstream program against the installed package: a boat steaming north-east at 3 m/s for a
// minute, as the sentences of a GPS (GGA + RMC, 1 Hz), a compass (HDG, 10 Hz) and an IMU (VNYMR,
// 50 Hz), decoded and fused by a FusionEngine linked from usv_fusion::engine. Exit 0 when the fused
// state is initialised and within a few metres of the truth.
#include <usv_fusion/engine.hpp>
#include <usv_fusion/nmea/decoder.hpp>
#include <usv_fusion/nmea/sentence_writer.hpp>

#include <cmath>
#include <cstdio>

int main() {
  namespace nmea = usv_fusion::nmea;
  const double lat0 = 50.77, lon0 = -1.29, speed = 3.0, course_deg = 45.0;
  const double m_per_deg_lat = 111200.0, m_per_deg_lon = m_per_deg_lat * std::cos(lat0 * M_PI / 180.0);
  usv_fusion::EngineConfig config;
  config.gps.latency_s = 0.0;  // the fixes below arrive at their epoch
  usv_fusion::FusionEngine engine(config);
  nmea::SampleDecoder decoder;
  nmea::SentenceWriter w;
  auto feed = [&](std::string_view sentence, double t) {
    const auto r = decoder.decode(sentence, t);
    for (int i = 0; i < r.count; ++i) engine.push(r.samples[i]);
  };
  auto position = [&](double t, double& lat, double& lon) {
    const double d = speed * t, a = course_deg * M_PI / 180.0;
    lat = lat0 + d * std::cos(a) / m_per_deg_lat;
    lon = lon0 + d * std::sin(a) / m_per_deg_lon;
  };
  for (int k = 0; k <= 3000; ++k) {  // 20 ms steps, 60 s
    const double t = 0.02 * k;
    nmea::VnymrData imu;
    imu.yaw_deg = course_deg;
    imu.accel_mps2[2] = -9.81;  // level and steady: FRD specific force is gravity, up
    feed(nmea::write_vnymr(w, imu), t);
    if (k % 5 == 0) {
      nmea::HdgData hdg;
      hdg.heading_mag_deg = course_deg;
      feed(nmea::write_hdg(w, hdg), t);
    }
    if (k % 50 == 0) {
      nmea::GgaData gga;
      gga.utc_s = 43200.0 + t;
      gga.num_sats = 10;
      position(t, gga.lat_deg, gga.lon_deg);
      feed(nmea::write_gga(w, gga), t);
      nmea::RmcData rmc;
      rmc.utc_s = gga.utc_s;
      rmc.lat_deg = gga.lat_deg;
      rmc.lon_deg = gga.lon_deg;
      rmc.sog_mps = speed;
      rmc.cog_true_deg = course_deg;
      feed(nmea::write_rmc(w, rmc), t);
    }
  }
  engine.settle();
  const usv_fusion::NavState s = engine.state();
  double lat = 0, lon = 0;
  position(s.t, lat, lon);
  const double err_m = std::hypot((s.lat_deg - lat) * m_per_deg_lat, (s.lon_deg - lon) * m_per_deg_lon);
  std::printf("consumer: %llu samples, position error %.2f m, heading %.1f deg, speed %.2f m/s\n",
              static_cast<unsigned long long>(engine.counters().samples()), err_m, s.heading_deg,
              std::hypot(s.ve_mps, s.vn_mps));
  return s.valid() && err_m < 5.0 && std::abs(s.heading_deg - course_deg) < 2.0 ? 0 : 1;
}
