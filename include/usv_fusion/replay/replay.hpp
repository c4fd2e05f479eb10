#pragma once
// Replay: timestamped sentences -> SampleDecoder -> FusionEngine -> NavState on a fixed-rate grid.
// The one place where log lines become engine input and output times are chosen; fuse_log and
// simulate_scenarios are front ends around it.
//
// The output grid: every multiple k / rate_hz of the log's time base from the engine's
// (re)initialisation on. A grid time is emitted when the first sentence later than it arrives, so
// all input up to it has been used, predicted from the engine's time to the grid time. The rules
// that keep one bad timestamp from doing outsized damage:
//   - A sentence further ahead of the engine than timing.jump_s (which the engine's TimeBase only
//     believes once other samples agree) emits nothing: the grid waits for a time the engine takes.
//   - A grid time the engine has no valid state for (beyond timing.max_horizon_s of prediction,
//     passed over by a time jump or a gap, before a re-initialisation) is not emitted but counted
//     (rows_no_state), and skipped in constant time however many grid times a gap spans.
//   - Emitted times only increase: after a new time base earlier than the last row, grid times
//     up to the last row are counted (rows_backwards), never emitted.
// Log lines are checked against their source token (gps, compass, imu): a sample of another kind
// is counted (source_mismatch) and still used, since the sentence says what it is (a satellite
// compass sends GGA and HDT on one port, logged under one token).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <istream>
#include <stdexcept>
#include <string_view>
#include <system_error>
#include <variant>

#include "usv_fusion/core/time_grid.hpp"
#include "usv_fusion/engine.hpp"
#include "usv_fusion/nmea/decoder.hpp"
#include "usv_fusion/replay/format_reader.hpp"
#include "usv_fusion/replay/log.hpp"
#include "usv_fusion/replay/pipeline.hpp"

namespace usv_fusion {

/// Receive times beyond +-kMaxReplayTimeS (317 years) are not used (time_out_of_range): the
/// output grid's index stays exact and in range.
inline constexpr double kMaxReplayTimeS = 1e10;
/// Output rates Replay accepts [Hz] (fuse_log's --rate).
inline constexpr double kMinReplayRateHz = 1e-3, kMaxReplayRateHz = 1e3;

inline constexpr std::size_t kNumLogErrors = static_cast<std::size_t>(LogError::not_nmea) + 1;

/// The kind of sample a log line's source token announces.
enum class SourceKind : std::uint8_t { unchecked, gps, compass, imu };

/// gps* / gnss* -> gps, compass* / heading* -> compass, imu* -> imu (case-insensitive); any other
/// token is not checked.
constexpr SourceKind source_kind(std::string_view source) {
  auto starts = [source](std::string_view p) {
    if (source.size() < p.size()) return false;
    for (std::size_t i = 0; i < p.size(); ++i)
      if (detail::lower_ascii(source[i]) != p[i]) return false;
    return true;
  };
  if (starts("gps") || starts("gnss")) return SourceKind::gps;
  if (starts("compass") || starts("heading")) return SourceKind::compass;
  if (starts("imu")) return SourceKind::imu;
  return SourceKind::unchecked;
}

/// The source kind a sample belongs to.
inline SourceKind sample_kind(const SensorSample& s) {
  if (std::holds_alternative<ImuSample>(s)) return SourceKind::imu;
  if (std::holds_alternative<CompassHeading>(s)) return SourceKind::compass;
  return SourceKind::gps;  // GpsFix, GpsVelocity, GpsNoise
}

constexpr const char* to_string(SourceKind k) {
  switch (k) {
    case SourceKind::unchecked: return "unchecked";
    case SourceKind::gps: return "gps";
    case SourceKind::compass: return "compass";
    case SourceKind::imu: return "imu";
  }
  return "unknown";
}

struct ReplayCounters {
  std::uint64_t lines = 0;          // log lines that carried a sentence
  std::uint64_t no_time = 0;        // raw sentences without a receive time: not fusable, skipped
  std::uint64_t log_errors = 0;     // malformed log lines (by kind in log_error_kinds)
  std::array<std::uint64_t, kNumLogErrors> log_error_kinds{};  // by LogError
  std::uint64_t time_out_of_range = 0;  // receive time beyond +-kMaxReplayTimeS: skipped
  std::uint64_t rejected = 0;       // corrupt sentences the decoder rejected (reasons in its counters)
  std::uint64_t unused = 0;         // valid sentences of a type that yields no sample (GSV, ZDA, GSA, AIS, ...)
  std::uint64_t samples = 0;        // samples handed to the engine
  std::uint64_t source_mismatch = 0;  // samples of another kind than their line's source token (still used)
  std::uint64_t outputs = 0;        // states emitted
  std::uint64_t rows_no_state = 0;  // grid times without a valid state (gap, time jump, horizon, fault): not emitted
  std::uint64_t rows_backwards = 0; // grid times at or before the last one emitted (an earlier time base): not emitted
};

/// The first source mismatch, for the warning.
struct SourceMismatch {
  std::size_t line_no = 0;              // 0: from feed() without a log line
  SourceKind source = SourceKind::unchecked, sample = SourceKind::unchecked;
  std::array<char, 8> address{};        // the sentence's first characters ("$GPGGA"), NUL-terminated
};

/// A log line after its checks and decoding, before the engine (Replay's two halves).
struct PreparedLine {
  enum class Kind : std::uint8_t { log_error, no_time, out_of_range, sentence };
  Kind kind = Kind::sentence;
  LogError error = LogError::none;           // log_error: which
  SourceKind source = SourceKind::unchecked;
  bool mismatch = false;                     // a sample of another kind than source
  double t = 0.0;
  std::size_t line_no = 0;
  nmea::DecodeResult decoded;
  std::array<char, 8> address{};             // the sentence's first characters, when mismatch
};

/// Feeds sentences in receive-time order to an engine and calls on_state(NavState) on the output
/// grid (see the file comment).
template <class Engine> class Replay {
 public:
  /// Throws std::invalid_argument for a rate outside [kMinReplayRateHz, kMaxReplayRateHz].
  Replay(Engine& engine, double rate_hz, nmea::DecodeOptions options = {})
      : engine_(engine), grid_(checked_rate(rate_hz)), jump_s_(engine.config().timing.jump_s), decoder_(options) {}

  template <class OnState> void feed(double t, std::string_view sentence, OnState&& on_state) {
    feed(t, sentence, on_state, [](const SensorSample&) {});
  }

  /// As feed(), and on_sample(SensorSample) sees each decoded sample before the engine does.
  template <class OnState, class OnSample>
  void feed(double t, std::string_view sentence, OnState&& on_state, OnSample&& on_sample) {
    prepare_sentence(t, sentence, SourceKind::unchecked, 0, scratch_);
    apply(scratch_, on_state, on_sample);
  }

  /// One line of a timestamped log (LogReader): errors and raw sentences counted, the source
  /// token checked against the samples.
  template <class OnState> void feed_line(const LogLine& line, OnState&& on_state) {
    prepare(line, scratch_);
    auto no_hook = [](const SensorSample&) {};
    apply(scratch_, on_state, no_hook);
  }

  /// Reads a whole log in the format of `read` (usv by default). A read error stops it
  /// (read_error()). threads >= 2: the lines are read and decoded on a second thread, ahead of
  /// the engine (ReplayPipeline); the rows, counters and errors are the same as with one.
  template <class OnState>
  void feed_log(std::istream& in, OnState&& on_state, int threads = 1, const LogReadOptions& read = {}) {
    if (threads >= 2) {
      feed_log_pipelined(in, on_state, read);
      return;
    }
    FormatLogReader reader(in, read);
    LogLine line;
    while (reader.next(line)) feed_line(line, on_state);
    read_error_ = reader.read_error();
    log_report_ = reader.report();
  }

  /// Emits the remaining grid times up to the engine's time.
  template <class OnState> void finish(OnState&& on_state) {
    if (engine_.initialised()) emit_until(std::nextafter(engine_.time(), INFINITY), on_state);
  }

  const ReplayCounters& counters() const { return counters_; }
  const nmea::SampleDecoder& decoder() const { return decoder_; }
  /// The format and line counts of the log feed_log() read.
  const LogReport& log_report() const { return log_report_; }
  /// Why feed_log() stopped before the end of its input (empty: it did not).
  const std::error_code& read_error() const { return read_error_; }
  /// The first sample whose kind differed from its line's source token (valid when counted).
  const SourceMismatch& first_source_mismatch() const { return first_mismatch_; }

 private:
  static double checked_rate(double rate_hz) {
    if (!(rate_hz >= kMinReplayRateHz && rate_hz <= kMaxReplayRateHz))
      throw std::invalid_argument("Replay: the output rate must be in [0.001, 1000] Hz");
    return rate_hz;
  }

  /// Everything a log line needs before the engine: its checks and its decoding. Uses only the
  /// decoder, so that a second thread may prepare while the first applies.
  void prepare(const LogLine& line, PreparedLine& p) {
    if (line.error != LogError::none) {
      p.kind = PreparedLine::Kind::log_error;
      p.error = line.error;
      return;
    }
    if (!line.t) {
      p.kind = PreparedLine::Kind::no_time;
      return;
    }
    prepare_sentence(*line.t, line.sentence, source_kind(line.source), line.line_no, p);
  }

  void prepare_sentence(double t, std::string_view sentence, SourceKind source, std::size_t line_no,
                        PreparedLine& p) {
    p.t = t;
    if (!(std::abs(t) <= kMaxReplayTimeS)) {
      p.kind = PreparedLine::Kind::out_of_range;
      return;
    }
    p.kind = PreparedLine::Kind::sentence;
    p.source = source;
    p.line_no = line_no;
    decoder_.decode(sentence, t, p.decoded);
    p.mismatch = false;
    if (source == SourceKind::unchecked || p.decoded.error != nmea::Error::none) return;
    for (int i = 0; i < p.decoded.count; ++i)
      if (sample_kind(p.decoded.samples[static_cast<std::size_t>(i)]) != source) p.mismatch = true;
    if (p.mismatch) {  // the sentence's first characters ("$GPGGA"), for the warning
      p.address.fill('\0');
      const std::size_t n = std::min(sentence.size(), p.address.size() - 1);
      for (std::size_t i = 0; i < n && sentence[i] != ','; ++i) p.address[i] = sentence[i];
    }
  }

  /// The rest: the counters, the output grid up to the line's time, the samples to the engine.
  template <class OnState, class OnSample> void apply(const PreparedLine& p, OnState& on_state, OnSample& on_sample) {
    switch (p.kind) {
      case PreparedLine::Kind::log_error:
        ++counters_.log_errors;
        ++counters_.log_error_kinds[std::min(static_cast<std::size_t>(p.error), kNumLogErrors - 1)];
        return;
      case PreparedLine::Kind::no_time: ++counters_.no_time; return;
      case PreparedLine::Kind::out_of_range:
        ++counters_.lines;
        ++counters_.time_out_of_range;
        return;
      case PreparedLine::Kind::sentence: ++counters_.lines; break;
    }
    emit_until(p.t, on_state);
    const nmea::DecodeResult& r = p.decoded;
    if (r.error == nmea::Error::unsupported || (r.error == nmea::Error::none && r.count == 0)) {
      ++counters_.unused;
      return;
    }
    if (r.error != nmea::Error::none) {
      ++counters_.rejected;
      return;
    }
    for (int i = 0; i < r.count; ++i) {
      const SensorSample& s = r.samples[static_cast<std::size_t>(i)];
      if (p.mismatch && sample_kind(s) != p.source) note_mismatch(p, s);
      on_sample(s);
      engine_.push(s);
      ++counters_.samples;
    }
  }

  void note_mismatch(const PreparedLine& p, const SensorSample& s) {
    if (counters_.source_mismatch++ == 0) {
      first_mismatch_.line_no = p.line_no;
      first_mismatch_.source = p.source;
      first_mismatch_.sample = sample_kind(s);
      first_mismatch_.address = p.address;
    }
  }

  /// feed_log(in, on_state, 2): this thread applies the lines a second one reads and prepares.
  template <class OnState> void feed_log_pipelined(std::istream& in, OnState& on_state, const LogReadOptions& read) {
    auto no_hook = [](const SensorSample&) {};
    ReplayPipeline<PreparedLine> pipe;
    pipe.run(
        [&](auto&& put) {  // the second thread: only the reader and the decoder
          FormatLogReader reader(in, read);
          LogLine line;
          while (reader.next(line)) prepare(line, put());
          read_error_ = reader.read_error();
          log_report_ = reader.report();
        },
        [&](const PreparedLine& p) { apply(p, on_state, no_hook); });
  }

  /// Grid index of the first grid time at or after x (|x| <= kMaxReplayTimeS, so it fits).
  std::int64_t index_at_or_after(double x) const { return grid_.at_or_after(x); }

  /// Emits the grid times before t for which the engine has a state.
  template <class OnState> void emit_until(double t, OnState& on_state) {
    if (!engine_.initialised()) return;
    const double now = engine_.time();
    if (engine_.counters().initialisations != inits_seen_) {  // (re)initialised: the grid restarts there
      inits_seen_ = engine_.counters().initialisations;
      const std::int64_t k0 = index_at_or_after(now);
      if (grid_started_ && k0 > next_k_) counters_.rows_no_state += static_cast<std::uint64_t>(k0 - next_k_);
      next_k_ = k0;
      grid_started_ = true;
    }
    if (!(t - now <= jump_s_)) return;  // a time the engine does not (yet) believe: wait
    if (const std::int64_t k_now = index_at_or_after(now - 1e-9); next_k_ < k_now) {  // the engine's time passed them
      counters_.rows_no_state += static_cast<std::uint64_t>(k_now - next_k_);
      next_k_ = k_now;
    }
    if (any_emitted_ && next_k_ <= last_k_) {  // an earlier time base: only times after the last row
      const std::int64_t k = std::min(last_k_ + 1, index_at_or_after(t));
      if (k > next_k_) counters_.rows_backwards += static_cast<std::uint64_t>(k - next_k_);
      next_k_ = std::max(next_k_, k);
      if (next_k_ <= last_k_) return;
    }
    if (grid_.time(next_k_) < t) engine_.settle();  // a row to emit: late fixes replayed once
    for (;;) {
      const double tk = grid_.time(next_k_);
      if (!(tk < t)) break;
      const NavState s = engine_.state_at(tk);  // tk within 1e-9 s before the engine: its state()
      if (!s.valid() || (tk > now && s.t != tk)) {  // stale beyond the horizon, or a fault: so are the later ones
        const std::int64_t k_end = index_at_or_after(t);
        counters_.rows_no_state += static_cast<std::uint64_t>(k_end - next_k_);
        next_k_ = k_end;
        break;
      }
      last_k_ = next_k_++;
      any_emitted_ = true;
      on_state(s);
      ++counters_.outputs;
    }
  }

  Engine& engine_;
  TimeGrid grid_;
  double jump_s_;
  nmea::SampleDecoder decoder_;
  ReplayCounters counters_;
  SourceMismatch first_mismatch_;
  std::error_code read_error_;
  LogReport log_report_;
  PreparedLine scratch_;
  std::int64_t next_k_ = 0;   // next grid index to emit (valid when grid_started_)
  std::int64_t last_k_ = 0;   // last grid index emitted (valid when any_emitted_)
  bool grid_started_ = false;
  bool any_emitted_ = false;
  std::uint64_t inits_seen_ = 0;
};

}  // namespace usv_fusion
