#pragma once
// NavState as CSV rows (fuse_log's contract): fixed precision, so the same input gives the same bytes.
#include <cstdio>
#include <ostream>

#include "usv_fusion/nav_state.hpp"

namespace usv_fusion {

class NavCsvWriter {
 public:
  explicit NavCsvWriter(std::ostream& out) : out_(out) {
    out_ << "t,lat,lon,east,north,ve,vn,heading_deg,std_east,std_north,std_heading_deg,std_ve,std_vn,flags\n";
  }
  void write(const NavState& s) {
    char buf[320];
    const int n = std::snprintf(buf, sizeof buf, "%.3f,%.9f,%.9f,%.3f,%.3f,%.4f,%.4f,%.3f,%.3f,%.3f,%.3f,%.4f,%.4f,%u\n", s.t,
                                s.lat_deg, s.lon_deg, s.east_m, s.north_m, s.ve_mps, s.vn_mps, s.heading_deg,
                                s.std_east_m, s.std_north_m, s.std_heading_deg, s.std_ve_mps, s.std_vn_mps,
                                static_cast<unsigned>(s.flags));
    out_.write(buf, n);
  }

 private:
  std::ostream& out_;
};

}  // namespace usv_fusion
