#pragma once
// The data acquisition task (PL3): reads every sensor's byte source, frames lines
// (nmea::LineFramer), stamps each with its receive time and hands it to the fusion task.
// While acquisition is stopped the sources are still drained, so that nothing stale is left in
// a device buffer at START; those lines are counted as discarded, not queued.
#include <boost/asio/io_context.hpp>

#include <memory>
#include <string>
#include <vector>

#include "usv_fusiond/device_spec.hpp"
#include "usv_fusiond/pipeline.hpp"

namespace usv_fusiond {

struct ReconnectPolicy {
  double initial_s = 0.05;  // first retry after a device disappears or fails to open
  double max_s = 1.0;       // backoff doubles up to this
};

struct DeviceConfig {
  Role role = kGps;
  DeviceSpec spec;
};

class ByteSource;

class Acquisition {
 public:
  Acquisition(Pipeline& pipe, const std::vector<DeviceConfig>& devices, ReconnectPolicy policy);
  ~Acquisition();

  /// Runs the task's event loop in the calling thread until stop().
  void run();
  /// From any thread: closes the sources and ends run().
  void stop();

 private:
  Pipeline& pipe_;
  boost::asio::io_context io_;
  std::vector<std::unique_ptr<ByteSource>> sources_;
};

}  // namespace usv_fusiond
