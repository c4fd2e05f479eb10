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

  /// Files kept besides the current one when rotating: PATH.1 (the newest) to PATH.kKeptFiles.
  static constexpr int kKeptFiles = 9;

  /// Creates the file and writes the header (before the tasks start); false with a reason.
  /// max_bytes > 0: once the file has taken that many bytes it is ended and renamed PATH.1 (the
  /// older ones shifted up, the oldest beyond kKeptFiles removed) and a new PATH begun.
  bool open(const std::string& path, const std::string& header, std::uint64_t max_bytes, std::string& error);
  /// Until stop(); then takes what is queued, writes the end line and closes.
  void run();
  void stop();

 private:
  void drain();
  void publish();
  void close();
  void write_header(RecordFile& f, int part);
  void maybe_rotate();
  std::string end_line(const RecordFile& f) const;

  Pipeline& pipe_;
  std::atomic<bool> stop_{false};
  int timer_fd_ = -1;
  std::unique_ptr<RecordFile> file_;
  std::string path_, header_;
  std::uint64_t max_bytes_ = 0;
  int part_ = 1;
  // Counts of the files already rotated away, so that STATUS totals cover the whole run.
  std::uint64_t done_written_ = 0, done_lost_ = 0, done_errors_ = 0;
};

}  // namespace usv_fusiond
