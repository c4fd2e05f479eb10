#pragma once
// The exit status of every usv_fusion program (fuse_log, nmea_dump, simulate_scenarios,
// outage_study), documented in the README:
//   0  success;
//   1  an input or output error (a file that cannot be read or written, a full disk, a file-size
//      limit, a failed plot), or the run failed; the path and the reason are on standard error;
//   2  a usage or configuration error (unknown option, bad value, input that is the output,
//      a configuration file that cannot be used); the reason is on standard error.
namespace usv_fusion::program {

inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;
inline constexpr int kExitUsage = 2;

}  // namespace usv_fusion::program
