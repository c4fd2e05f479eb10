// Issue 10 at the program level: fuse_log on the regression logs of test/data/bad_input/ (written
// by make_bad_inputs.py: one synthetic run due East at 2 m/s with one kind of damage per file),
// on bad paths and on bad configurations. The README's rule: a clear error or a counted
// rejection, never a crash, a hang, a silent wrong result or lost data.
//
// Depends on the input-layer work (nmea engineer, on main): the parser's field ranges (items 1, 9),
// CR-only line ends in LogReader (item 11), nan/inf times as bad_time (item 12).
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <string>
#include <vector>

#include "support/program_runner.hpp"
#include "usv_fusion/core/geodesy.hpp"

namespace fs = std::filesystem;
using namespace usv_fusion;
using usv_fusion::test::example_program;
using usv_fusion::test::RunOptions;
using usv_fusion::test::ScratchDir;
using usv_fusion::test::slurp;

namespace {

const fs::path kData = fs::path(USV_FUSION_TEST_DATA_DIR) / "bad_input";
const fs::path kExe = example_program("fuse_log");
const char* kHeader = "t,lat,lon,east,north,ve,vn,heading_deg,std_east,std_north,std_heading_deg,std_ve,std_vn,flags";

struct Row {
  double t, lat, lon, east, north, ve, vn, hdg, se, sn, sh, sve, svn;
  unsigned flags;
};

/// Strict CSV parse: the header, then rows of exactly 14 numeric fields. Adds a failure and
/// stops at the first line that is not.
std::vector<Row> parse_csv(const std::string& text) {
  std::vector<Row> rows;
  std::istringstream in(text);
  std::string line;
  if (!std::getline(in, line) || line != kHeader) {
    ADD_FAILURE() << "bad CSV header: " << line;
    return rows;
  }
  while (std::getline(in, line)) {
    double v[13];
    unsigned flags = 0;
    const char* p = line.data();
    const char* e = line.data() + line.size();
    bool ok = true;
    for (int i = 0; i < 13 && ok; ++i) {
      const auto r = std::from_chars(p, e, v[i]);
      ok = r.ec == std::errc() && r.ptr < e && *r.ptr == ',' && std::isfinite(v[i]);
      p = r.ptr + 1;
    }
    if (ok) {
      const auto r = std::from_chars(p, e, flags);
      ok = r.ec == std::errc() && r.ptr == e;
    }
    if (!ok) {
      ADD_FAILURE() << "bad CSV row " << rows.size() + 1 << ": " << line;
      return rows;
    }
    rows.push_back({v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7], v[8], v[9], v[10], v[11], v[12], flags});
  }
  return rows;
}

/// The number after `label` in the summary ("time suspect 1"), or -1.
long long summary_count(const std::string& summary, const std::string& label) {
  const std::size_t at = summary.find(label + " ");
  if (at == std::string::npos) return -1;
  return std::atoll(summary.c_str() + at + label.size() + 1);
}

struct Fused {
  usv_fusion::test::Run run;
  std::string csv;
  std::vector<Row> rows;
};

Fused fuse(const fs::path& log, const std::vector<std::string>& extra = {}, double timeout_s = 60.0) {
  const fs::path out = fs::temp_directory_path() / ("fuse_bad_" + std::to_string(::getpid()) + ".csv");
  fs::remove(out);
  std::vector<std::string> args{"--input", log.string(), "--output", out.string()};
  args.insert(args.end(), extra.begin(), extra.end());
  RunOptions o;
  o.timeout_s = timeout_s;
  Fused f;
  f.run = usv_fusion::test::run_program(kExe, args, o);
  if (f.run.exit_code == 0) {
    f.csv = slurp(out);
    f.rows = parse_csv(f.csv);
  }
  fs::remove(out);
  return f;
}

/// Largest horizontal distance of a row from the truth: due East at 2 m/s from 50.8 N 1.3 W at t_origin.
double max_truth_error(const std::vector<Row>& rows, double t_origin = 0.0) {
  const LocalTangentPlane plane(50.8, -1.3, 0.0);
  double worst = 0.0;
  for (const Row& r : rows) {
    const Eigen::Vector2d en = plane.to_en(r.lat, r.lon);
    worst = std::max(worst, std::hypot(en.x() - 2.0 * (r.t - t_origin), en.y()));
  }
  return worst;
}

bool strictly_increasing_t(const std::vector<Row>& rows) {
  for (std::size_t i = 1; i < rows.size(); ++i)
    if (!(rows[i].t > rows[i - 1].t)) return false;
  return true;
}

/// The base run's CSV (the reference for files whose damage must change nothing).
const std::string& base_csv() {
  static const std::string csv = fuse(kData / "base.log").csv;
  return csv;
}

#define REQUIRE_FUSE_LOG()                                                                             \
  USV_FUSION_REQUIRE_PROGRAM(kExe);                                                                    \
  USV_FUSION_REQUIRE_INPUT(fs::exists(kData / "base.log"), "regression logs missing at " << kData.string())

}  // namespace

// Every regression log: exit 0, a well-formed CSV, t strictly increasing, every row near the truth.
TEST(FuseLogBadInput, EveryRegressionLogGivesAWellFormedMonotonicTrackNearTheTruth) {
  REQUIRE_FUSE_LOG();
  std::size_t files = 0;
  for (const auto& e : fs::directory_iterator(kData)) {
    if (e.path().extension() != ".log") continue;
    ++files;
    const std::string name = e.path().filename().string();
    const Fused f = fuse(e.path());
    ASSERT_EQ(f.run.exit_code, 0) << name << ": " << f.run.describe();
    ASSERT_GT(f.rows.size(), 500u) << name;
    EXPECT_TRUE(strictly_increasing_t(f.rows)) << name << ": the CSV's t went backwards or repeated";
    const double err = max_truth_error(f.rows, name.rfind("issue7_", 0) == 0 ? -100.0 : 0.0);
    RecordProperty(name + "_max_error_m", std::to_string(err));
    EXPECT_LT(err, 10.0) << name << ": a row " << err << " m from the truth";
    for (const Row& r : f.rows) EXPECT_EQ(r.flags & 1u, 1u) << name << ": a row written without a state";
  }
  EXPECT_GE(files, 14u);
}

TEST(FuseLogBadInput, Item1_AbsurdAltitudesAreRejectedAndTheTrackIsUnharmed) {
  REQUIRE_FUSE_LOG();
  const Fused f = fuse(kData / "issue1_absurd_altitudes.log");
  ASSERT_EQ(f.run.exit_code, 0) << f.run.describe();
  // 1e125 makes the sentence longer than NMEA allows; 1e7 and 1e20 are outside the altitude range.
  EXPECT_NE(f.run.err.find("too_long=1 bad_field=2"), std::string::npos) << f.run.err;
  EXPECT_EQ(summary_count(f.run.err, "not written:"), 0) << f.run.err;
  EXPECT_NE(f.run.err.find(", 0 refused by the writer"), std::string::npos) << f.run.err;
  EXPECT_LT(max_truth_error(f.rows), 10.0);
  for (const Row& r : f.rows) ASSERT_LT(std::hypot(r.east, r.north), 200.0) << "the local frame is distorted";
}

TEST(FuseLogBadInput, Item3_JunkTimesFarAheadNeitherHangNorExtrapolate) {
  REQUIRE_FUSE_LOG();
  const Fused f = fuse(kData / "issue3_junk_times.log", {}, 30.0);
  ASSERT_FALSE(f.run.timed_out) << "a junk time made fuse_log hang";
  ASSERT_EQ(f.run.exit_code, 0) << f.run.describe();
  EXPECT_EQ(f.csv, base_csv()) << "three junk lines changed the track";
  EXPECT_EQ(summary_count(f.run.err, "times out of range"), 1) << f.run.err;  // the line at 1e12 s
  // the IMU line at 1e9 s, and the GGA 1000 s after the end: its UTC agrees, but a gap re-initialises,
  // so one fix is not enough to confirm it (TimeBase)
  EXPECT_EQ(summary_count(f.run.err, "time suspect"), 2) << f.run.err;
  EXPECT_LT(f.rows.back().t, 60.0);
}

TEST(FuseLogBadInput, Item3_TwoSessionsWriteNoRowsAcrossTheGapAndSaySo) {
  REQUIRE_FUSE_LOG();
  const Fused f = fuse(kData / "issue3_two_sessions.log", {}, 30.0);
  ASSERT_EQ(f.run.exit_code, 0) << f.run.describe();
  std::size_t first = 0, second = 0;
  for (const Row& r : f.rows) {
    ASSERT_TRUE(r.t < 60.0 + 2.0 + 1e-9 || r.t >= 660.0) << "a row in the gap at t = " << r.t;
    (r.t < 100.0 ? first : second)++;
  }
  EXPECT_GT(first, 550u);
  EXPECT_GT(second, 550u);
  // The grid times of the 600 s gap are counted, not written (nor iterated one by one).
  const long long skipped = summary_count(f.run.err, "not written:");
  EXPECT_GT(skipped, 5900) << f.run.err;
  EXPECT_LT(skipped, 6100) << f.run.err;
  EXPECT_EQ(summary_count(f.run.err, "gap re-initialisations"), 1) << f.run.err;
  EXPECT_LT(max_truth_error(f.rows), 10.0);
}

TEST(FuseLogBadInput, Item7_NegativeTimesGiveOneRowPerGridTime) {
  REQUIRE_FUSE_LOG();
  const Fused f = fuse(kData / "issue7_negative_times.log");
  ASSERT_EQ(f.run.exit_code, 0) << f.run.describe();
  ASSERT_GT(f.rows.size(), 550u);
  for (std::size_t i = 1; i < f.rows.size(); ++i)
    ASSERT_NEAR(f.rows[i].t - f.rows[i - 1].t, 0.1, 1e-6) << "rows " << i - 1 << ", " << i << " at t = " << f.rows[i].t;
  EXPECT_LT(f.rows.front().t, -90.0);
  EXPECT_LT(max_truth_error(f.rows, -100.0), 10.0);
}

TEST(FuseLogBadInput, Item8_OneLineInTheFutureChangesNothing) {
  REQUIRE_FUSE_LOG();
  for (const char* file : {"issue8_imu_future_4s9.log", "issue8_future_6s.log"}) {
    const Fused f = fuse(kData / file);
    ASSERT_EQ(f.run.exit_code, 0) << file << ": " << f.run.describe();
    EXPECT_EQ(f.csv, base_csv()) << file << ": one bad timestamp changed the track";
    EXPECT_EQ(summary_count(f.run.err, "out of order"), 0) << file << ": good samples dropped\n" << f.run.err;
    EXPECT_GE(summary_count(f.run.err, "time suspect"), 1) << f.run.err;
    EXPECT_EQ(summary_count(f.run.err, "time resets"), 0) << f.run.err;
  }
}

TEST(FuseLogBadInput, Item8_AFixFarAwayIsNotBelievedAfterABadTimestampNorAfterAReinitialisation) {
  REQUIRE_FUSE_LOG();
  {
    const Fused f = fuse(kData / "issue8_minus20_far_fix.log");
    ASSERT_EQ(f.run.exit_code, 0) << f.run.describe();
    EXPECT_EQ(summary_count(f.run.err, "initialisations"), 1) << "the line at -20 s wiped the filter\n" << f.run.err;
    EXPECT_EQ(summary_count(f.run.err, "time suspect"), 1) << f.run.err;
    EXPECT_LT(max_truth_error(f.rows), 10.0);
  }
  {
    const Fused f = fuse(kData / "issue8_reinit_far_fix.log");
    ASSERT_EQ(f.run.exit_code, 0) << f.run.describe();
    EXPECT_EQ(summary_count(f.run.err, "initialisations"), 2) << f.run.err;
    EXPECT_EQ(summary_count(f.run.err, "gap re-initialisations"), 1) << f.run.err;
    bool after = false;
    for (const Row& r : f.rows) after = after || r.t >= 120.0;
    EXPECT_TRUE(after) << "no rows after the re-initialisation";
    EXPECT_LT(max_truth_error(f.rows), 10.0) << "the far fix became the state";
  }
}

TEST(FuseLogBadInput, Item9_ImplausibleSpeedsAndCraftedFixesDoNotMoveTheBoat) {
  REQUIRE_FUSE_LOG();
  {
    const Fused f = fuse(kData / "issue9_fast_velocity.log");
    ASSERT_EQ(f.run.exit_code, 0) << f.run.describe();
    EXPECT_NE(f.run.err.find("bad_field=6"), std::string::npos) << f.run.err;  // 99 999 kn, 200 000 km/h
    EXPECT_NE(f.run.err.find("implausible 3, resets"), std::string::npos) << f.run.err;  // VTG at 1940 kn
    EXPECT_LT(max_truth_error(f.rows), 10.0);
  }
  {
    const Fused f = fuse(kData / "issue9_crafted_fixes.log");
    ASSERT_EQ(f.run.exit_code, 0) << f.run.describe();
    EXPECT_NE(f.run.err.find("gated 0, implausible 60"), std::string::npos) << f.run.err;
    EXPECT_EQ(summary_count(f.run.err, "initialisations"), 1) << f.run.err;
    const double err = max_truth_error(f.rows);
    RecordProperty("crafted_fixes_max_error_m", std::to_string(err));
    EXPECT_LT(err, 10.0) << "60 crafted fixes moved the boat";
  }
}

TEST(FuseLogBadInput, Item11_CrOnlyLineEndsGiveTheSameTrack) {
  REQUIRE_FUSE_LOG();
  const Fused f = fuse(kData / "issue11_cr_only.log");
  ASSERT_EQ(f.run.exit_code, 0) << f.run.describe();
  EXPECT_EQ(f.csv, base_csv());
  EXPECT_EQ(summary_count(f.run.err, "malformed log lines"), 0) << f.run.err;
  // The input layer's own CR-only capture: every sentence read, none lost.
  const Fused g = fuse(fs::path(USV_FUSION_TEST_DATA_DIR) / "input" / "cr_only_2000.log");
  ASSERT_EQ(g.run.exit_code, 0) << g.run.describe();
  EXPECT_EQ(summary_count(g.run.err, "input: sentences"), 1999) << g.run.err;
  EXPECT_EQ(summary_count(g.run.err, "malformed log lines"), 0) << g.run.err;
}

TEST(FuseLogBadInput, Item12_BadTimesAreBadTimeAndMismatchedSourcesAreCountedAndUsed) {
  REQUIRE_FUSE_LOG();
  {
    const Fused f = fuse(kData / "issue12_bad_times.log");
    ASSERT_EQ(f.run.exit_code, 0) << f.run.describe();
    EXPECT_NE(f.run.err.find("malformed log lines 4 (bad_time=4)"), std::string::npos) << f.run.err;
    EXPECT_EQ(f.csv, base_csv());
  }
  {
    const Fused f = fuse(kData / "issue12_source_mismatch.log");
    ASSERT_EQ(f.run.exit_code, 0) << f.run.describe();
    // Three GGA tagged compass and one HDT tagged gps: warned, counted, still used (same track).
    EXPECT_NE(f.run.err.find("warning: 4 samples of another kind than the line's source token"), std::string::npos)
        << f.run.err;
    EXPECT_NE(f.run.err.find("source compass, a gps sentence $GPGGA"), std::string::npos) << f.run.err;
    EXPECT_EQ(f.csv, base_csv());
  }
  EXPECT_EQ(fuse(kData / "base.log").run.err.find("warning"), std::string::npos);
}

TEST(FuseLogBadInput, Item12_RateIsBoundedWithAReadableMessage) {
  REQUIRE_FUSE_LOG();
  for (const char* rate : {"1e9", "1000.001", "0", "-1", "nan", "inf", "0.0001", "ten"}) {
    const Fused f = fuse(kData / "base.log", {"--rate", rate});
    EXPECT_EQ(f.run.exit_code, 2) << rate << ": " << f.run.describe();
    EXPECT_NE(f.run.err.find("--rate"), std::string::npos) << f.run.err;
    EXPECT_LT(f.run.err.size(), 200u) << "the message must not print DBL_MAX: " << f.run.err;
  }
  EXPECT_NE(fuse(kData / "base.log", {"--rate", "1e9"}).run.err.find("[0.001, 1000] Hz"), std::string::npos);
  const Fused fast = fuse(kData / "base.log", {"--rate", "1000"});
  ASSERT_EQ(fast.run.exit_code, 0) << fast.run.describe();
  EXPECT_GT(fast.rows.size(), 57000u);
  EXPECT_TRUE(strictly_increasing_t(fast.rows));
}

// --- files: item 6 (the log overwritten) and item 10 (silent I/O failures) ---

TEST(FuseLogBadInput, Item6_AnOutputThatIsTheInputIsRefusedAndTheLogKept) {
  REQUIRE_FUSE_LOG();
  ScratchDir d("fuse_same");
  const std::string log = (d / "run.log").string();
  fs::copy_file(kData / "base.log", log);
  const std::string original = slurp(log);
  fs::create_symlink(log, d / "link.csv");
  fs::create_hard_link(log, d / "hard.csv");
  fs::create_directories(d / "sub");
  for (const std::string& out : {log, (d / "sub" / ".." / "run.log").string(), (d / "link.csv").string(),
                                (d / "hard.csv").string()}) {
    const auto r = usv_fusion::test::run_program(kExe, {"--input", log, "--output", out});
    EXPECT_EQ(r.exit_code, 2) << out << ": " << r.describe();
    EXPECT_NE(r.err.find("is the input"), std::string::npos) << r.err;
    EXPECT_EQ(slurp(log), original) << "the log was changed via " << out;
  }
  EXPECT_EQ(d.files(), (std::vector<std::string>{"hard.csv", "link.csv", "run.log", "sub"})) << "a temporary was left";
}

TEST(FuseLogBadInput, Item6_TheOutputIsReplacedWholeOrNotAtAll) {
  REQUIRE_FUSE_LOG();
  ScratchDir d("fuse_atomic");
  const std::string out = (d / "track.csv").string();
  { std::ofstream(out) << "previous contents\n"; }
  ::chmod(out.c_str(), 0640);
  // A file-size limit cuts the run: exit 1 naming the file, the old contents kept, no temporary left.
  RunOptions small;
  small.file_size_limit_bytes = 16384;
  auto r = usv_fusion::test::run_program(kExe, {"--input", (kData / "base.log").string(), "--output", out}, small);
  EXPECT_EQ(r.exit_code, 1) << r.describe();
  EXPECT_NE(r.err.find("cannot write '" + out + "': File too large"), std::string::npos) << r.err;
  EXPECT_EQ(slurp(out), "previous contents\n");
  EXPECT_EQ(d.files(), std::vector<std::string>{"track.csv"});
  // A complete run replaces it, keeping its permission bits; through a symlink, the link stays a link.
  r = usv_fusion::test::run_program(kExe, {"--input", (kData / "base.log").string(), "--output", out});
  ASSERT_EQ(r.exit_code, 0) << r.describe();
  EXPECT_EQ(slurp(out), base_csv());
  EXPECT_EQ(fs::status(out).permissions() & fs::perms::all,
            fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read);
  fs::create_symlink(out, d / "latest.csv");
  r = usv_fusion::test::run_program(kExe, {"--input", (kData / "issue7_negative_times.log").string(), "--output",
                                           (d / "latest.csv").string()});
  ASSERT_EQ(r.exit_code, 0) << r.describe();
  EXPECT_TRUE(fs::is_symlink(d / "latest.csv"));
  EXPECT_NE(slurp(out), base_csv());
  EXPECT_EQ(d.files(), (std::vector<std::string>{"latest.csv", "track.csv"}));
}

TEST(FuseLogBadInput, Item10_IoFailuresAreNamedWithExitStatus1) {
  REQUIRE_FUSE_LOG();
  ScratchDir d("fuse_io");
  const std::string log = (kData / "base.log").string();
  auto r = usv_fusion::test::run_program(kExe, {"--input", d.path().string(), "--output", (d / "x.csv").string()});
  EXPECT_EQ(r.exit_code, 1) << r.describe();
  EXPECT_NE(r.err.find("cannot read '" + d.path().string() + "': Is a directory"), std::string::npos) << r.err;
  r = usv_fusion::test::run_program(kExe, {"--input", (d / "missing.log").string(), "--output", (d / "x.csv").string()});
  EXPECT_EQ(r.exit_code, 1) << r.describe();
  EXPECT_NE(r.err.find("No such file or directory"), std::string::npos) << r.err;
  r = usv_fusion::test::run_program(kExe, {"--input", log, "--output", "/dev/full"});
  EXPECT_EQ(r.exit_code, 1) << r.describe();
  EXPECT_NE(r.err.find("cannot write '/dev/full': No space left on device"), std::string::npos) << r.err;
  r = usv_fusion::test::run_program(kExe, {"--input", log, "--output", d.path().string()});
  EXPECT_EQ(r.exit_code, 1) << r.describe();
  EXPECT_NE(r.err.find("Is a directory"), std::string::npos) << r.err;
  r = usv_fusion::test::run_program(kExe, {"--input", log, "--output", (d / "no" / "such" / "dir.csv").string()});
  EXPECT_EQ(r.exit_code, 1) << r.describe();
  EXPECT_NE(r.err.find("No such file or directory"), std::string::npos) << r.err;
  // Not a regular file: written in place (nothing renamed over /dev/null).
  r = usv_fusion::test::run_program(kExe, {"--input", log, "--output", "/dev/null"});
  EXPECT_EQ(r.exit_code, 0) << r.describe();
  EXPECT_TRUE(fs::is_character_file("/dev/null"));
  EXPECT_TRUE(d.files().empty());
}

// --- configuration: items 4, 5 and 12 (!!str) through the program ---

TEST(FuseLogBadInput, Items4And5_EveryBadConfigurationIsANamedErrorWithExitStatus2) {
  REQUIRE_FUSE_LOG();
  const fs::path cfg = kData / "config";
  // file -> what the message must say
  const std::map<std::string, std::string> cases = {
      {"nonscalar_key.yaml", "the top level has a key that is not a plain name (a sequence)"},
      {"nonscalar_key_in_section.yaml", "section 'gps' has a key that is not a plain name (a sequence)"},
      {"duplicate_section.yaml", "'gps' appears twice"},
      {"duplicate_key.yaml", "'gps.min_sats' appears twice"},
      {"two_documents.yaml", "holds 2 YAML documents"},
      {"str_tag.yaml", "'gps.min_sats' must be an integer (got '4' tagged !!str)"},
      {"quoted_number.yaml", "'gps.max_hdop' must be a number (got the quoted string '10')"},
      {"tiny_predict_step.yaml", "timing.max_predict_step_s = 1e-09 is outside [0.001, 1]"},
      {"predict_step_1e-300.yaml", "timing.max_predict_step_s = 1e-300 is outside [0.001, 1]"},
      {"negative_max_accel.yaml", "imu.max_accel_mps2 = -1 is outside (0, 10000]"},
      {"negative_max_hdop.yaml", "gps.max_hdop = -5 is outside (0, 100]"},
      {"nan_rate.yaml", "imu.accel_psd = nan is outside (0, 1000]"},
      {"nan_time.yaml", "timing.max_gap_s = nan is outside (0, 86400]"},
      {"magvar_1e300.yaml", "compass.magnetic_variation_deg = 1e+300 is outside [-180, 180]"},
      {"not_yaml.yaml", "is not valid YAML"},
      {"deep_nesting.yaml", "is not valid YAML: nested too deeply"},
      {"not_a_map.yaml", "the top level must be a map of sections"},
      {"sequence_value.yaml", "'gps.min_sats' must be an integer (got a sequence)"},
      {"null_value.yaml", "'gps.min_sats' must be an integer (got nothing)"},
  };
  for (const auto& [file, says] : cases) {
    ASSERT_TRUE(fs::exists(cfg / file)) << file;
    const Fused f = fuse(kData / "base.log", {"--config", (cfg / file).string()});
    EXPECT_EQ(f.run.exit_code, 2) << file << ": " << f.run.describe();
    EXPECT_NE(f.run.err.find(says), std::string::npos) << file << ": " << f.run.err;
    EXPECT_EQ(f.run.err.find("terminate"), std::string::npos) << file << ": " << f.run.err;
  }
  for (const std::string& path : {cfg.string(), std::string("/dev/zero"), (cfg / "missing.yaml").string()}) {
    const Fused f = fuse(kData / "base.log", {"--config", path});
    EXPECT_EQ(f.run.exit_code, 2) << path << ": " << f.run.describe();
    EXPECT_NE(f.run.err.find("fuse_log: config: "), std::string::npos) << path << ": " << f.run.err;
  }
  EXPECT_NE(fuse(kData / "base.log", {"--config", cfg.string()}).run.err.find("Is a directory"), std::string::npos);
  // An empty file is the defaults; the shipped file loads.
  EXPECT_EQ(fuse(kData / "base.log", {"--config", (cfg / "empty.yaml").string()}).csv, base_csv());
  EXPECT_EQ(fuse(kData / "base.log", {"--config", std::string(USV_FUSION_SOURCE_DIR) + "/config/usv_fusion.yaml"}).csv,
            base_csv());
}
