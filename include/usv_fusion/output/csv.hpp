#pragma once
// NavState as CSV rows (fuse_log's contract): fixed precision, so the same input gives the same
// bytes. A row is formatted with std::to_chars into a fixed buffer, each field against explicit
// bounds (kCsvBounds): a non-finite value or one outside its bounds refuses the whole row, which
// is counted (refused()) and never written, so the file never holds what was not formatted.
#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <ostream>
#include <system_error>

#include "usv_fusion/core/nav_state.hpp"

namespace usv_fusion {

/// Bounds of the CSV's fields. Wider than anything a sane state holds (no point of the Earth is
/// farther than 2e7 m along the surface; plausibility.max_speed_mps is at most 1000 m/s), so only
/// a broken state meets them.
struct CsvBounds {
  double max_abs_t_s = 1e10;         // receive time (the replay's bound too)
  double max_abs_en_m = 2e7;         // east, north
  double max_abs_v_mps = 1e4;        // ve, vn
  double max_std = 1e8;              // every standard deviation, >= 0
};
inline constexpr CsvBounds kCsvBounds{};

class NavCsvWriter {
 public:
  static constexpr const char* kHeader =
      "t,lat,lon,east,north,ve,vn,heading_deg,std_east,std_north,std_heading_deg,std_ve,std_vn,flags\n";

  explicit NavCsvWriter(std::ostream& out) : out_(out) { out_ << kHeader; }

  /// Writes one row; false when the state holds a value that cannot be written (refused, counted).
  bool write(const NavState& s) {
    const auto& b = kCsvBounds;
    Row r;
    r.fixed<3>(s.t, b.max_abs_t_s);
    r.fixed<9>(s.lat_deg, 90.0);
    r.fixed<9>(s.lon_deg, 180.0);
    r.fixed<3>(s.east_m, b.max_abs_en_m);
    r.fixed<3>(s.north_m, b.max_abs_en_m);
    r.fixed<4>(s.ve_mps, b.max_abs_v_mps);
    r.fixed<4>(s.vn_mps, b.max_abs_v_mps);
    r.fixed_in<3>(s.heading_deg, 0.0, 360.0);
    r.fixed_in<3>(s.std_east_m, 0.0, b.max_std);
    r.fixed_in<3>(s.std_north_m, 0.0, b.max_std);
    r.fixed_in<3>(s.std_heading_deg, 0.0, b.max_std);
    r.fixed_in<4>(s.std_ve_mps, 0.0, b.max_std);
    r.fixed_in<4>(s.std_vn_mps, 0.0, b.max_std);
    r.flags(s.flags);
    if (!r.ok) {
      ++refused_;
      return false;
    }
    out_.write(r.buf.data(), static_cast<std::streamsize>(r.n));
    ++written_;
    return true;
  }

  std::uint64_t written() const { return written_; }
  std::uint64_t refused() const { return refused_; }

 private:
  /// One row being formatted; ok turns false at the first field that does not fit its bounds
  /// or the buffer (to_chars never writes past the end it is given).
  struct Row {
    std::array<char, 320> buf;
    std::size_t n = 0;
    bool ok = true;
    /// The precision is a template argument, so that the divisions by 10^precision below are by constants.
    template <int P> void fixed(double v, double max_abs) { fixed_in<P>(v, -max_abs, max_abs); }
    template <int P> void fixed_in(double v, double lo, double hi) {
      if (!ok || !(v >= lo && v <= hi)) {
        ok = false;
        return;
      }
      if (fixed_fast<P>(v)) return;
      const auto r = std::to_chars(buf.data() + n, buf.data() + buf.size(), v, std::chars_format::fixed, P);
      end_field(r);
    }
    /// The bytes std::to_chars(fixed, precision) writes, by integer arithmetic: |v| 10^p rounded
    /// where that rounding cannot differ from the exact value's (away from a half by more than the
    /// product's rounding error), else false (the caller takes to_chars). test_perf_equivalence_csv.cpp.
    template <int P> bool fixed_fast(double v) {
      static_assert(P >= 1 && P <= 9, "fixed_fast: 1 to 9 decimals");
      static constexpr double kScale[] = {1.0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9};
      static constexpr std::uint32_t kScaleInt[] = {1u, 10u, 100u, 1000u, 10000u, 100000u, 1000000u,
                                                    10000000u, 100000000u, 1000000000u};
      constexpr int precision = P;
      if (buf.size() - n < 48) return false;
      const double x = std::abs(v) * kScale[precision];
      if (!(x < 1e15)) return false;
      // floor(x) as a truncation (0 <= x < 2^63: exact, without a libm call on baseline x86-64)
      const double whole = static_cast<double>(static_cast<std::uint64_t>(x)), frac = x - whole;  // both exact
      if (!(std::abs(frac - 0.5) > x * 4e-16 + 1e-300)) return false;  // too close to a tie to be sure
      const std::uint64_t q = static_cast<std::uint64_t>(whole) + (frac > 0.5 ? 1u : 0u);
      const std::uint64_t ip = q / kScaleInt[precision];
      std::uint32_t fp = static_cast<std::uint32_t>(q % kScaleInt[precision]);
      char* p = buf.data() + n;
      if (std::signbit(v)) *p++ = '-';
      p = std::to_chars(p, buf.data() + buf.size(), ip).ptr;
      *p++ = '.';
      for (int i = precision - 1; i >= 0; --i) {
        p[i] = static_cast<char>('0' + fp % 10u);
        fp /= 10u;
      }
      p += precision;
      n = static_cast<std::size_t>(p - buf.data());
      buf[n++] = ',';
      return true;
    }
    void flags(std::uint32_t f) {
      if (!ok) return;
      end_field(std::to_chars(buf.data() + n, buf.data() + buf.size(), f), '\n');
    }
    void end_field(std::to_chars_result r, char sep = ',') {
      if (r.ec != std::errc() || r.ptr == buf.data() + buf.size()) {
        ok = false;
        return;
      }
      n = static_cast<std::size_t>(r.ptr - buf.data());
      buf[n++] = sep;
    }
  };

  std::ostream& out_;
  std::uint64_t written_ = 0, refused_ = 0;
};

}  // namespace usv_fusion
