#pragma once
// Checked standard output for programs that print their results (printf): a full disk, a closed
// pipe or /dev/full is reported ("outage_study: error writing standard output: No space left on
// device") instead of being lost behind exit status 0.
#include <cerrno>
#include <cstdio>
#include <cstring>

namespace usv_fusion::program {

/// Flushes standard output. False, with the reason on standard error, when a write failed (now
/// or since the last call).
inline bool flush_stdout(const char* program) {
  errno = 0;
  const bool ok = std::fflush(stdout) == 0 && !std::ferror(stdout);
  if (!ok) std::fprintf(stderr, "%s: error writing standard output: %s\n", program, std::strerror(errno ? errno : EIO));
  return ok;
}

/// flush_stdout(), then closes standard output (a network file system reports late errors here).
inline bool close_stdout(const char* program) {
  if (!flush_stdout(program)) return false;
  errno = 0;
  if (std::fclose(stdout) != 0) {
    std::fprintf(stderr, "%s: error writing standard output: %s\n", program, std::strerror(errno ? errno : EIO));
    return false;
  }
  return true;
}

}  // namespace usv_fusion::program
