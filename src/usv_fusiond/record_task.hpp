#pragma once
// The record log's own thread, at normal scheduling beside the five tasks. It takes the raw lines
// from the fusion task's record queue and writes them (record_file.hpp), once a second or when
// a quarter of the queue waits. A slow or stalled disk or FIFO holds back only this thread: the
// queue then overflows and is counted by the fusion task, and the streams and shutdown go on.
#include <atomic>
#include <memory>
#include <string>

#include "usv_fusiond/pipeline.hpp"
#include "usv_fusiond/record_file.hpp"

namespace usv_fusiond {

class RecordTask {
 public:
  explicit RecordTask(Pipeline& pipe);
  ~RecordTask();
  RecordTask(const RecordTask&) = delete;
  RecordTask& operator=(const RecordTask&) = delete;

  /// Creates the file and writes the header (before the tasks start); false with a reason.
  bool open(const std::string& path, const std::string& header, std::string& error);
  /// Until stop(); then takes what is queued, writes the end line and closes.
  void run();
  void stop();

 private:
  void drain();
  void publish();
  void close();

  Pipeline& pipe_;
  std::atomic<bool> stop_{false};
  int timer_fd_ = -1;
  std::unique_ptr<RecordFile> file_;
};

}  // namespace usv_fusiond
