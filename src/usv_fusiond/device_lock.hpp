#pragma once
// Opening a serial device or pseudo-terminal for this daemon alone. A udev or emulator symlink
// left pointing at /dev/pts/N can, after a replug, name a terminal that another program now uses;
// taking it would set that terminal raw and read its data as a sensor's. So the device is locked
// with flock(LOCK_EX | LOCK_NB) (the convention of gpsd, minicom and others) and refused when
// another program holds the lock, and set TIOCEXCL while open so that no later open() by another
// unprivileged program succeeds. Exclusive mode is cleared again before close (it would outlive
// the descriptor on a terminal whose other end stays open, and refuse the daemon's own reopen).
#include <fcntl.h>
#include <sys/file.h>
#include <sys/ioctl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <string>

namespace usv_fusiond {

/// Which device a descriptor is: for a character device its rdev, else its inode.
struct DeviceIdentity {
  dev_t dev = 0, rdev = 0;
  ino_t ino = 0;
  bool known = false;
  bool same_as(const DeviceIdentity& o) const { return dev == o.dev && rdev == o.rdev && ino == o.ino; }
};

enum class OpenRefusal { none, in_use, failed };

/// The opened descriptor (non-blocking, close-on-exec, not a controlling terminal), or -1 with the
/// reason in `why` and in `refusal` whether another program holds the device.
inline int open_device_exclusive(const std::string& path, std::string& why, OpenRefusal& refusal,
                                 DeviceIdentity& identity) {
  refusal = OpenRefusal::failed;
  // O_NONBLOCK: a serial line without carrier would block the open (asio reads it non-blocking).
  const int fd = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    // EBUSY: the terminal is in exclusive mode (TIOCEXCL) for another program.
    if (errno == EBUSY) {
      refusal = OpenRefusal::in_use;
      why = "in use by another program (exclusive mode)";
    } else {
      why = std::strerror(errno);
    }
    return -1;
  }
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    const int e = errno;
    ::close(fd);
    if (e == EWOULDBLOCK) {
      refusal = OpenRefusal::in_use;
      why = "in use by another program (locked)";
    } else {
      why = std::string("flock: ") + std::strerror(e);
    }
    return -1;
  }
  ::ioctl(fd, TIOCEXCL);  // not a terminal (ENOTTY): the flock alone
  struct stat st {};
  identity = DeviceIdentity{};
  if (::fstat(fd, &st) == 0) identity = DeviceIdentity{st.st_dev, st.st_rdev, st.st_ino, true};
  refusal = OpenRefusal::none;
  return fd;
}

/// Before closing a descriptor from open_device_exclusive (the lock goes with the descriptor).
inline void release_device_exclusive(int fd) {
  if (fd >= 0) ::ioctl(fd, TIOCNXCL);
}

}  // namespace usv_fusiond
