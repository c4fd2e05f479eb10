// fuse_log on two real captures as their loggers wrote them (kReal, beside the project):
//   - a sailing yacht's raw instrument feed (one port, no timestamps), --format nmea and auto:
//     every line counted, the engine initialised, the track on the fixes and its speed on the VTG;
//   - a motor boat's "<ISO-8601> <sentence>" conversion of its NMEA 2000 bus, --format stamped
//     and auto: every line counted, the fused heading on the satellite compass's HDT, the same
//     CSV as the same lines written in the usv format; the HDT with its own sigma, and with its
//     antenna baseline mounted off the bow.
// The bounds are the measured values with margin (docs/logs.md has the measurements).
#include <gtest/gtest.h>

#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <unistd.h>
#include <vector>

#include "support/program_runner.hpp"
#include "support/require_input.hpp"
#include "usv_fusion/nmea/decoder.hpp"
#include "usv_fusion/replay/log.hpp"
#include "usv_fusion/replay/time_stamp.hpp"

namespace fs = std::filesystem;
using namespace usv_fusion;
using usv_fusion::test::example_program;
using usv_fusion::test::run_program;
using usv_fusion::test::slurp;

namespace {

const fs::path kReal = fs::path(USV_FUSION_SOURCE_DIR) / ".." / "shared" / "data" / "real";
const fs::path kYacht = kReal / "bundg_zeus_9.log";
const fs::path kBoat = kReal / "furuno-130842-figure8-fast.nmea";
constexpr double kYachtDay = 1534723200.0;  // 2018-08-20T00:00:00Z, the RMC date of the yacht's capture
constexpr double kMetresPerDegLat = 111320.0;

#define REQUIRE_REAL(path)                       \
  USV_FUSION_REQUIRE_PROGRAM(example_program("fuse_log")); \
  USV_FUSION_REQUIRE_INPUT(fs::exists(path), "real capture not found at " << (path).string())

struct Row {
  double t, lat, lon, ve, vn, hdg;
};

struct Fused {
  usv_fusion::test::Run run;
  std::string csv;
  std::vector<Row> rows;
};

std::vector<Row> parse_csv(const std::string& text) {
  std::vector<Row> rows;
  std::istringstream in(text);
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    double v[13];
    const char* p = line.data();
    const char* e = line.data() + line.size();
    for (double& x : v) {
      const auto r = std::from_chars(p, e, x);
      if (r.ec != std::errc()) {
        ADD_FAILURE() << "bad CSV row: " << line;
        return rows;
      }
      p = r.ptr + 1;
    }
    rows.push_back({v[0], v[1], v[2], v[5], v[6], v[7]});
  }
  return rows;
}

Fused fuse(const fs::path& log, const std::vector<std::string>& extra) {
  static int n = 0;
  const fs::path out = fs::temp_directory_path() / ("real_logs_" + std::to_string(::getpid()) + "_" + std::to_string(++n) + ".csv");
  std::vector<std::string> args{"--input", log.string(), "--output", out.string()};
  args.insert(args.end(), extra.begin(), extra.end());
  Fused f;
  f.run = run_program(example_program("fuse_log"), args);
  if (f.run.exit_code == 0) {
    f.csv = slurp(out);
    f.rows = parse_csv(f.csv);
  }
  fs::remove(out);
  return f;
}

/// The number after `label` in the summary ("comments 10", "GGA=138"), or -1.
long long count(const std::string& summary, const std::string& label) {
  const std::string key = label.back() == '=' ? label : label + " ";
  const std::size_t at = summary.find(key);
  if (at == std::string::npos) return -1;
  return std::atoll(summary.c_str() + at + key.size());
}

long long lines_in(const fs::path& p) {
  const std::string s = slurp(p);
  long long n = 0;
  for (char c : s) n += c == '\n';
  return n + (!s.empty() && s.back() != '\n');
}

/// Every line of the log in exactly one count of the summary: the reader's (comments, blank,
/// with and without a time, malformed) and the replay's (sentences, without time, malformed).
void expect_every_line_counted(const std::string& err, const fs::path& log, const std::string& format) {
  const long long n = lines_in(log);
  EXPECT_EQ(count(err, "input: lines"), n) << err;
  EXPECT_NE(err.find("(format " + format + ")"), std::string::npos) << err;
  const long long comments = count(err, "comments"), blank = count(err, "blank");
  EXPECT_EQ(comments + blank + count(err, "with a time") + count(err, "without a time") + count(err, "malformed"), n) << err;
  EXPECT_EQ(comments + blank + count(err, "input: sentences") + count(err, "without time") + count(err, "malformed log lines"), n)
      << err;
}

/// A CSV value interpolated at t (nullopt outside the rows or across a gap).
template <class Get> std::optional<double> at(const std::vector<Row>& rows, double t, Get get, bool angle = false) {
  auto it = std::lower_bound(rows.begin(), rows.end(), t, [](const Row& r, double x) { return r.t < x; });
  if (it == rows.begin() || it == rows.end()) return std::nullopt;
  const Row& b = *it;
  const Row& a = *(it - 1);
  if (b.t - a.t > 0.25) return std::nullopt;
  const double w = (t - a.t) / (b.t - a.t);
  double d = get(b) - get(a);
  if (angle) d = std::remainder(d, 360.0);
  return get(a) + w * d;
}

double speed(const Row& r) { return std::hypot(r.ve, r.vn); }

}  // namespace

TEST(RealLogs, YachtRunsFromTheRawCaptureWithEveryLineCounted) {
  REQUIRE_REAL(kYacht);
  std::string first_csv;
  for (const std::string format : {"nmea", "auto"}) {
    const Fused f = fuse(kYacht, {"--format", format});
    ASSERT_EQ(f.run.exit_code, 0) << f.run.describe();
    expect_every_line_counted(f.run.err, kYacht, "nmea");
    EXPECT_EQ(count(f.run.err, "comments"), 10) << f.run.err;
    EXPECT_EQ(count(f.run.err, "without a time"), 0) << "a sentence left without a time\n" << f.run.err;
    EXPECT_EQ(count(f.run.err, "malformed"), 0) << f.run.err;
    // every sentence decoded, or counted by the decoder as a type it does not decode
    EXPECT_EQ(count(f.run.err, "unsupported=") + count(f.run.err, "corrupt") + count(f.run.err, "GGA=") +
                  count(f.run.err, "RMC=") + count(f.run.err, "VTG=") + count(f.run.err, "GLL=") +
                  count(f.run.err, "GSA=") + count(f.run.err, "HDG="),
              count(f.run.err, "input: sentences"))
        << f.run.err;
    EXPECT_EQ(count(f.run.err, "engine: initialisations"), 1) << f.run.err;
    EXPECT_GE(count(f.run.err, "gps fixes used"), 130) << f.run.err;  // 138 measured
    EXPECT_GE(count(f.run.err, "compass used"), 1400) << f.run.err;   // 1431
    EXPECT_GT(f.rows.size(), 1400u);                                  // 1453 rows at 10 Hz
    ASSERT_FALSE(f.rows.empty());
    EXPECT_NEAR(f.rows.front().t, kYachtDay + 35258.8, 2.0) << "times are not the capture's UTC";
    if (first_csv.empty()) first_csv = f.csv;
    else EXPECT_EQ(f.csv, first_csv) << "auto gave another track than nmea";
  }
}

// The fused track against the GLL and RMC fixes at their UTC, the fused speed against VTG.
TEST(RealLogs, YachtTrackFollowsTheFixesAndTheSpeedTheVtg) {
  REQUIRE_REAL(kYacht);
  const Fused f = fuse(kYacht, {"--format", "nmea"});
  ASSERT_EQ(f.run.exit_code, 0) << f.run.describe();
  std::ifstream in(kYacht, std::ios::binary);
  LogReader reader(in);
  nmea::SampleDecoder dec;
  LogLine l;
  double sum2 = 0.0, worst = 0.0, speed_sum2 = 0.0, vtg_sum = 0.0, fused_sum = 0.0;
  int fixes = 0, vtgs = 0;
  std::optional<double> last_rmc_utc;
  while (reader.next(l)) {
    if (!l.ok()) continue;
    const nmea::DecodeResult r = dec.decode(l.sentence, 0.0);
    for (int i = 0; i < r.count; ++i) {
      const SensorSample& s = r.samples[static_cast<std::size_t>(i)];
      if (const auto* fix = std::get_if<GpsFix>(&s); fix && fix->has_position() && fix->utc_s &&
                                                     (fix->origin == Origin::gll || fix->origin == Origin::rmc)) {
        if (fix->origin == Origin::rmc) last_rmc_utc = fix->utc_s;
        const double t = kYachtDay + *fix->utc_s;
        const auto lat = at(f.rows, t, [](const Row& w) { return w.lat; });
        const auto lon = at(f.rows, t, [](const Row& w) { return w.lon; });
        if (!lat || !lon) continue;
        const double e = std::hypot((*lat - fix->lat_deg) * kMetresPerDegLat,
                                    (*lon - fix->lon_deg) * kMetresPerDegLat * std::cos(fix->lat_deg * M_PI / 180.0));
        sum2 += e * e;
        worst = std::max(worst, e);
        ++fixes;
      }
      if (const auto* v = std::get_if<GpsVelocity>(&s); v && v->origin == Origin::vtg && last_rmc_utc) {
        const auto fused = at(f.rows, kYachtDay + *last_rmc_utc, speed);  // the VTG of the RMC's epoch
        if (!fused) continue;
        speed_sum2 += (*fused - v->speed_mps) * (*fused - v->speed_mps);
        vtg_sum += v->speed_mps;
        fused_sum += *fused;
        ++vtgs;
      }
    }
  }
  ASSERT_GT(fixes, 250);  // 288
  ASSERT_GT(vtgs, 130);   // 146
  const double rms = std::sqrt(sum2 / fixes), speed_rms = std::sqrt(speed_sum2 / vtgs);
  std::printf("yacht: fused position minus %d GLL/RMC fixes: RMS %.2f m, max %.2f m; fused speed minus %d VTG: RMS %.3f m/s, "
              "means %.3f / %.3f m/s\n", fixes, rms, worst, vtgs, speed_rms, fused_sum / vtgs, vtg_sum / vtgs);
  EXPECT_LT(rms, 3.0);     // 0.98 m measured
  EXPECT_LT(worst, 10.0);  // 3.0 m
  EXPECT_LT(speed_rms, 0.5);
  EXPECT_NEAR(fused_sum / vtg_sum, 1.0, 0.10);  // within 10 %
}

TEST(RealLogs, MotorBoatRunsFromTheStampedCaptureWithEveryLineCounted) {
  REQUIRE_REAL(kBoat);
  std::string first_csv;
  for (const std::string format : {"stamped", "auto"}) {
    const Fused f = fuse(kBoat, {"--format", format});
    ASSERT_EQ(f.run.exit_code, 0) << f.run.describe();
    expect_every_line_counted(f.run.err, kBoat, "stamped");
    EXPECT_EQ(count(f.run.err, "without a time"), 0) << f.run.err;
    EXPECT_EQ(count(f.run.err, "malformed"), 0) << f.run.err;
    EXPECT_EQ(count(f.run.err, "unsupported=") + count(f.run.err, "corrupt") + count(f.run.err, "GGA=") +
                  count(f.run.err, "RMC=") + count(f.run.err, "VTG=") + count(f.run.err, "HDT="),
              count(f.run.err, "input: sentences"))
        << f.run.err;
    EXPECT_EQ(count(f.run.err, "engine: initialisations"), 1) << f.run.err;
    EXPECT_GE(count(f.run.err, "compass used"), 3500) << f.run.err;  // 3568 of 3571 HDT
    EXPECT_GT(f.rows.size(), 3500u);                                 // 3568
    if (first_csv.empty()) first_csv = f.csv;
    else EXPECT_EQ(f.csv, first_csv) << "auto gave another track than stamped";
  }
}

namespace {

struct HeadingFit {
  double rms_deg = 0.0, max_deg = 0.0, speed_rms_mps = 0.0;
  int headings = 0, vtgs = 0;
};

/// The fused heading against the SCX-20's HDT itself (the heading it fuses) while moving, and the
/// fused speed against VTG.
HeadingFit heading_fit(const Fused& f) {
  HeadingFit fit;
  std::ifstream in(kBoat, std::ios::binary);
  LogReader reader(in, LogFormat::stamped);
  nmea::SampleDecoder dec;
  LogLine l;
  double sum2 = 0.0, worst = 0.0, speed_sum2 = 0.0;
  int n = 0, nv = 0;
  while (reader.next(l)) {
    if (!l.ok() || !l.t) continue;
    const nmea::DecodeResult r = dec.decode(l.sentence, *l.t);
    for (int i = 0; i < r.count; ++i) {
      const SensorSample& s = r.samples[static_cast<std::size_t>(i)];
      if (const auto* h = std::get_if<CompassHeading>(&s)) {
        const auto hdg = at(f.rows, h->t, [](const Row& w) { return w.hdg; }, true);
        const auto v = at(f.rows, h->t, speed);
        if (!hdg || !v || *v < 1.0) continue;
        const double d = std::remainder(*hdg - h->heading_deg, 360.0);
        sum2 += d * d;
        worst = std::max(worst, std::abs(d));
        ++n;
      }
      if (const auto* v = std::get_if<GpsVelocity>(&s); v && v->origin == Origin::vtg) {
        const auto fused = at(f.rows, v->t, speed);
        if (!fused) continue;
        speed_sum2 += (*fused - v->speed_mps) * (*fused - v->speed_mps);
        ++nv;
      }
    }
  }
  fit.headings = n;
  fit.vtgs = nv;
  if (n) fit.rms_deg = std::sqrt(sum2 / n);
  if (nv) fit.speed_rms_mps = std::sqrt(speed_sum2 / nv);
  fit.max_deg = worst;
  std::printf("motor boat: fused heading minus %d HDT while moving: RMS %.3f deg, max %.3f deg; fused speed minus %d VTG: "
              "RMS %.3f m/s\n", n, fit.rms_deg, worst, nv, fit.speed_rms_mps);
  return fit;
}

double median_heading_std(const std::string& csv) {
  std::vector<double> v;
  std::istringstream in(csv);
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) {
    std::size_t at = 0;
    for (int i = 0; i < 10; ++i) at = line.find(',', at) + 1;  // std_heading_deg is the 11th field
    v.push_back(std::atof(line.c_str() + at));
  }
  if (v.empty()) return NAN;
  std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

fs::path write_config(const std::string& name, const std::string& yaml) {
  const fs::path p = fs::temp_directory_path() / ("real_logs_" + std::to_string(::getpid()) + "_" + name + ".yaml");
  std::ofstream(p) << yaml;
  return p;
}

}  // namespace

TEST(RealLogs, MotorBoatHeadingFollowsTheSatelliteCompass) {
  REQUIRE_REAL(kBoat);
  const Fused f = fuse(kBoat, {"--format", "stamped"});
  ASSERT_EQ(f.run.exit_code, 0) << f.run.describe();
  const HeadingFit fit = heading_fit(f);
  ASSERT_GT(fit.headings, 3000);  // 3567 HDT while moving
  ASSERT_GT(fit.vtgs, 1000);      // 1280
  EXPECT_LT(fit.rms_deg, 1.0);    // 0.39 deg measured (compass.std_deg 1.5 for every heading)
  EXPECT_LT(fit.max_deg, 2.0);    // 0.57 deg
  EXPECT_LT(fit.speed_rms_mps, 0.5);  // 0.11 m/s
}

// compass.hdt_std_deg: the satellite compass's own sigma (a few tenths of a degree) makes the
// fused heading follow it closer, and say so.
TEST(RealLogs, MotorBoatHdtWithItsOwnSigma) {
  REQUIRE_REAL(kBoat);
  const fs::path cfg = write_config("hdt_std", "compass:\n  hdt_std_deg: 0.3\n");
  const Fused f = fuse(kBoat, {"--format", "stamped", "--config", cfg.string()});
  const Fused plain = fuse(kBoat, {"--format", "stamped"});
  fs::remove(cfg);
  ASSERT_EQ(f.run.exit_code, 0) << f.run.describe();
  ASSERT_EQ(plain.run.exit_code, 0) << plain.run.describe();
  const HeadingFit fit = heading_fit(f);
  ASSERT_GT(fit.headings, 3000);
  EXPECT_LT(fit.rms_deg, 0.25);  // 0.10 deg measured, against 0.39 with compass.std_deg
  EXPECT_LT(fit.max_deg, 1.0);   // 0.32 deg
  const double own = median_heading_std(f.csv), shared = median_heading_std(plain.csv);
  std::printf("median std_heading_deg: %.3f with hdt_std_deg 0.3, %.3f without\n", own, shared);
  EXPECT_LT(own, 0.7);     // 0.47
  EXPECT_GT(shared, 0.8);  // 0.93
}

// compass.mount_offset_deg: the same run with its HDT turned 65 deg (a baseline athwartships, as
// on a real USV) gives the same CSV once the offset is configured, and a heading 65 deg off without.
TEST(RealLogs, MotorBoatCompassMountedOffTheBow) {
  REQUIRE_REAL(kBoat);
  const fs::path turned = fs::temp_directory_path() / ("real_logs_" + std::to_string(::getpid()) + "_turned.nmea");
  {
    std::ifstream in(kBoat, std::ios::binary);
    std::ofstream out(turned, std::ios::binary);
    std::string line;
    int n = 0;
    while (std::getline(in, line)) {
      const std::size_t at = line.find(" $HEHDT,");
      if (at != std::string::npos) {
        const std::size_t v = at + 8;
        const double h = std::fmod(std::atof(line.c_str() + v) + 65.0, 360.0);
        char body[32];
        std::snprintf(body, sizeof body, "HEHDT,%.1f,T", h);
        unsigned char c = 0;
        for (const char* p = body; *p; ++p) c ^= static_cast<unsigned char>(*p);
        char tail[8];
        std::snprintf(tail, sizeof tail, "*%02X", c);
        line = line.substr(0, at) + " $" + body + tail;
        ++n;
      }
      out << line << "\n";
    }
    ASSERT_GT(n, 3500);
  }
  const fs::path cfg = write_config("mount", "compass:\n  mount_offset_deg: 65\n");
  const Fused mounted = fuse(turned, {"--format", "stamped", "--config", cfg.string()});
  const Fused ignored = fuse(turned, {"--format", "stamped"});
  const Fused plain = fuse(kBoat, {"--format", "stamped"});
  fs::remove(cfg);
  fs::remove(turned);
  ASSERT_EQ(mounted.run.exit_code, 0) << mounted.run.describe();
  ASSERT_EQ(ignored.run.exit_code, 0) << ignored.run.describe();
  ASSERT_FALSE(plain.csv.empty());
  EXPECT_EQ(mounted.csv, plain.csv);
  ASSERT_EQ(ignored.rows.size(), plain.rows.size());
  double sum = 0.0;
  for (std::size_t i = 0; i < plain.rows.size(); ++i) sum += std::remainder(ignored.rows[i].hdg - plain.rows[i].hdg, 360.0);
  EXPECT_NEAR(sum / static_cast<double>(plain.rows.size()), 65.0, 0.5);
}

// The stamped capture gives the CSV of its lines written as a usv log (Unix times, routed sources).
TEST(RealLogs, MotorBoatStampedIsTheSameAsTheUsvFormat) {
  REQUIRE_REAL(kBoat);
  const fs::path usv = fs::temp_directory_path() / ("real_logs_" + std::to_string(::getpid()) + "_boat.log");
  {
    std::ifstream in(kBoat, std::ios::binary);
    std::ofstream out(usv, std::ios::binary);
    LogReader reader(in, LogFormat::stamped);
    LogWriter w(out);
    LogLine l;
    while (reader.next(l)) {
      ASSERT_TRUE(l.ok() && l.t) << "line " << l.line_no;
      w.write(*l.t, l.source, l.sentence);
    }
  }
  const Fused stamped = fuse(kBoat, {"--format", "stamped"});
  const Fused plain = fuse(usv, {});
  fs::remove(usv);
  ASSERT_EQ(stamped.run.exit_code, 0) << stamped.run.describe();
  ASSERT_EQ(plain.run.exit_code, 0) << plain.run.describe();
  EXPECT_FALSE(stamped.csv.empty());
  EXPECT_EQ(stamped.csv, plain.csv);
}
