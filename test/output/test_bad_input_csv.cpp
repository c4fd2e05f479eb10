// Issue 10, item 1: NavCsvWriter can never emit what it did not format. A state with an absurd or
// non-finite value (east 1e118 from an absurd origin, NaN, inf) is refused whole and counted;
// every other row has the same bytes as the printf format it replaces.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <sstream>
#include <string>

#include "usv_fusion/output/csv.hpp"

using namespace usv_fusion;

namespace {

/// The row as the old writer formatted it (snprintf), for states inside the bounds.
std::string printf_row(const NavState& s) {
  char buf[512];
  const int n = std::snprintf(buf, sizeof buf, "%.3f,%.9f,%.9f,%.3f,%.3f,%.4f,%.4f,%.3f,%.3f,%.3f,%.3f,%.4f,%.4f,%u\n", s.t,
                              s.lat_deg, s.lon_deg, s.east_m, s.north_m, s.ve_mps, s.vn_mps, s.heading_deg, s.std_east_m,
                              s.std_north_m, s.std_heading_deg, s.std_ve_mps, s.std_vn_mps, static_cast<unsigned>(s.flags));
  return std::string(buf, static_cast<std::size_t>(n));
}

NavState good_state() {
  NavState s;
  s.t = 12.3;
  s.flags = kNavInitialised | kNavGpsAided;
  s.lat_deg = 50.8;
  s.lon_deg = -1.3;
  s.east_m = 12.5;
  s.north_m = -3.25;
  s.ve_mps = 2.0;
  s.vn_mps = -0.01;
  s.heading_deg = 90.0;
  s.std_east_m = s.std_north_m = 0.7;
  s.std_heading_deg = 0.2;
  s.std_ve_mps = s.std_vn_mps = 0.05;
  return s;
}

std::string row_of(const NavState& s, bool* written = nullptr) {
  std::ostringstream out;
  NavCsvWriter w(out);
  const bool ok = w.write(s);
  if (written) *written = ok;
  return out.str().substr(std::string(NavCsvWriter::kHeader).size());
}

}  // namespace

TEST(CsvWriter, RowsHaveThePrintfBytes) {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 20000; ++i) {
    NavState s;
    const double scale = std::pow(10.0, static_cast<int>(rng() % 8) - 2);  // 0.01 .. 1e5
    s.t = u(rng) * 1e6;
    s.lat_deg = u(rng) * 90.0;
    s.lon_deg = u(rng) * 180.0;
    s.east_m = u(rng) * scale;
    s.north_m = u(rng) * scale;
    s.ve_mps = u(rng) * 30.0;
    s.vn_mps = u(rng) * 1e-4;  // rounds to -0.0000 / 0.0000
    s.heading_deg = (u(rng) + 1.0) * 179.99;
    s.std_east_m = std::abs(u(rng)) * scale;
    s.std_north_m = std::abs(u(rng));
    s.std_heading_deg = std::abs(u(rng)) * 10.0;
    s.std_ve_mps = std::abs(u(rng)) * 1e-3;
    s.std_vn_mps = 0.00005;  // a tie in decimal, not in binary
    s.flags = static_cast<std::uint32_t>(rng());
    bool written = false;
    ASSERT_EQ(row_of(s, &written), printf_row(s)) << "state " << i;
    ASSERT_TRUE(written);
  }
  NavState z = good_state();
  z.east_m = -0.0;
  z.north_m = -0.0004;
  EXPECT_EQ(row_of(z), printf_row(z));
}

TEST(CsvWriter, AnAbsurdOrNonFiniteStateIsRefusedWholeAndCounted) {
  std::ostringstream out;
  NavCsvWriter w(out);
  const std::string header = out.str();
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  int n = 0;
  auto refuse = [&](auto set, const char* what) {
    NavState s = good_state();
    set(s);
    EXPECT_FALSE(w.write(s)) << what;
    EXPECT_EQ(out.str(), header) << what << ": something was written";
    EXPECT_EQ(w.refused(), static_cast<std::uint64_t>(++n)) << what;
  };
  refuse([](NavState& s) { s.east_m = 1e118; }, "east 1e118 (the issue's origin at altitude 1e125)");
  refuse([](NavState& s) { s.north_m = -1e300; }, "north -1e300");
  refuse([&](NavState& s) { s.t = nan; }, "t NaN");
  refuse([&](NavState& s) { s.t = 1e11; }, "t beyond 1e10 s");
  refuse([&](NavState& s) { s.lat_deg = inf; }, "lat inf");
  refuse([](NavState& s) { s.lat_deg = 90.5; }, "lat 90.5");
  refuse([](NavState& s) { s.lon_deg = -180.5; }, "lon -180.5");
  refuse([](NavState& s) { s.ve_mps = 2e4; }, "ve 20 km/s");
  refuse([&](NavState& s) { s.vn_mps = -inf; }, "vn -inf");
  refuse([](NavState& s) { s.heading_deg = 361.0; }, "heading 361");
  refuse([&](NavState& s) { s.heading_deg = nan; }, "heading NaN");
  refuse([](NavState& s) { s.std_east_m = -1.0; }, "negative std");
  refuse([&](NavState& s) { s.std_heading_deg = inf; }, "std inf");
  refuse([](NavState& s) { s.std_vn_mps = 1e9; }, "std 1e9");
  EXPECT_EQ(w.written(), 0u);
  // The writer goes on: the next good state is written.
  EXPECT_TRUE(w.write(good_state()));
  EXPECT_EQ(out.str(), header + printf_row(good_state()));
  EXPECT_EQ(w.written(), 1u);
}

TEST(CsvWriter, TheLongestRowAtEveryBoundFitsAndReadsBack) {
  NavState s;
  s.t = -kCsvBounds.max_abs_t_s;
  s.lat_deg = -90.0;
  s.lon_deg = -180.0;
  s.east_m = s.north_m = -kCsvBounds.max_abs_en_m;
  s.ve_mps = s.vn_mps = -kCsvBounds.max_abs_v_mps;
  s.heading_deg = 360.0;
  s.std_east_m = s.std_north_m = s.std_heading_deg = s.std_ve_mps = s.std_vn_mps = kCsvBounds.max_std;
  s.flags = 0xFFFFFFFFu;
  bool written = false;
  const std::string row = row_of(s, &written);
  ASSERT_TRUE(written);
  EXPECT_EQ(row, printf_row(s));
  EXPECT_LT(row.size(), 320u);
}
