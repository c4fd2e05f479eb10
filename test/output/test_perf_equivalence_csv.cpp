// The CSV writer's integer fast path (output/csv.hpp, Row::fixed_fast) writes exactly the bytes
// std::to_chars(fixed, precision) writes: random values of every magnitude the rows hold, each
// precision the rows use, exact decimal ties and near-ties (which must fall back), signed zeros and
// negatives that round to zero; and whole rows against rows formatted field by field with to_chars.
#include <gtest/gtest.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <random>
#include <sstream>
#include <string>

#include "usv_fusion/output/csv.hpp"

using namespace usv_fusion;

namespace {
std::string ref_fixed(double v, int precision) {
  char b[64];
  const auto r = std::to_chars(b, b + sizeof b, v, std::chars_format::fixed, precision);
  return std::string(b, r.ptr);
}

/// The row the writer writes for s (without the header).
std::string row_fields(const NavState& s) {
  std::ostringstream out;
  NavCsvWriter csv(out);
  csv.write(s);
  std::string text = out.str();
  return text.substr(text.find('\n') + 1);
}

std::string ref_row(const NavState& s) {
  auto f = [](double v, int p) { return ref_fixed(v, p) + ","; };
  return f(s.t, 3) + f(s.lat_deg, 9) + f(s.lon_deg, 9) + f(s.east_m, 3) + f(s.north_m, 3) + f(s.ve_mps, 4) +
         f(s.vn_mps, 4) + f(s.heading_deg, 3) + f(s.std_east_m, 3) + f(s.std_north_m, 3) + f(s.std_heading_deg, 3) +
         f(s.std_ve_mps, 4) + f(s.std_vn_mps, 4) + std::to_string(s.flags) + "\n";
}
}  // namespace

TEST(PerfEquivalenceCsv, RowsEqualToCharsFieldByField) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> uni(-1.0, 1.0), expo(-9.0, 7.0);
  auto any = [&](double scale) { return uni(rng) * std::pow(10.0, expo(rng)) * scale; };
  for (int k = 0; k < 200000; ++k) {
    NavState s;
    s.t = std::abs(any(1e3));
    s.lat_deg = std::clamp(any(1.0), -90.0, 90.0);
    s.lon_deg = std::clamp(any(10.0), -180.0, 180.0);
    s.east_m = std::clamp(any(1.0), -2e7, 2e7);
    s.north_m = std::clamp(any(1.0), -2e7, 2e7);
    s.ve_mps = std::clamp(any(0.001), -1e4, 1e4);
    s.vn_mps = std::clamp(any(0.001), -1e4, 1e4);
    s.heading_deg = std::fmod(std::abs(any(100.0)), 360.0);
    s.std_east_m = std::abs(any(1.0));
    s.std_north_m = std::abs(any(1.0));
    s.std_heading_deg = std::abs(any(1.0));
    s.std_ve_mps = std::abs(any(0.01));
    s.std_vn_mps = std::abs(any(0.01));
    s.flags = static_cast<std::uint32_t>(k % 64);
    if (k % 97 == 0) s.east_m = -0.0;
    if (k % 89 == 0) s.north_m = -1e-7;               // rounds to -0.000
    if (k % 83 == 0) s.ve_mps = 0.00005;              // a decimal "tie" that is not one in binary
    if (k % 79 == 0) s.east_m = 1234.5 / 1000.0 + 0.0005;  // near a tie at 3 decimals
    if (k % 73 == 0) s.t = 0.0625;                    // an exact binary tie at 3 decimals: 0.062 or 0.063
    if (k % 71 == 0) s.east_m = -2.0e7;               // the bounds
    ASSERT_EQ(row_fields(s), ref_row(s)) << "row " << k;
  }
}

TEST(PerfEquivalenceCsv, ExactTiesFallBackToToChars) {
  // k + 0.5 at precision 0 is not used by the rows; at 3 decimals x.xxx5 exactly representable:
  for (double v : {0.0625, 0.1875, -0.0625, 1.0625, 2.5e-4 * 0.5, 1e7 + 0.0625, 0.0005, 0.0015, -0.0025}) {
    NavState s;
    s.t = std::abs(v);
    s.east_m = v;
    s.std_ve_mps = std::abs(v);
    ASSERT_EQ(row_fields(s), ref_row(s)) << v;
  }
}
