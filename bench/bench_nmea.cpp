// Framing + parsing throughput over a realistic mixed stream: per second of receive time
// 1 GGA + 1 RMC (GPS, 1 Hz), 10 HDG (compass, 10 Hz), 50 VNYMR (IMU, 50 Hz), CRLF endings,
// fed in 4 KiB chunks as a serial/TCP reader would. Reports sentences/s and bytes/s; run with
//   bench_nmea --benchmark_repetitions=10 --benchmark_report_aggregates_only=true
// and read the median. BM_LogReader reads the same sentences as a timestamped log
// ("<t> <source> <sentence>", LF endings) through LogReader, as fuse_log does.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <istream>
#include <streambuf>

#include <usv_fusion/replay/log.hpp>
#include <usv_fusion/nmea/decoder.hpp>
#include <usv_fusion/nmea/framer.hpp>

using namespace usv_fusion::nmea;

namespace {

std::string sentence(const char* body) {
  const unsigned c = checksum(body);
  char buf[256];
  std::snprintf(buf, sizeof buf, "$%s*%c%c\r\n", body, hex_digit_upper(c >> 4), hex_digit_upper(c));
  return buf;
}

struct Stream {
  std::string bytes;
  std::size_t sentences = 0;
};

// 120 s of data (7440 sentences, ~0.7 MB): values change every sentence so nothing is cached.
const Stream& mixed_stream() {
  static const Stream s = [] {
    Stream st;
    char body[200];
    for (int sec = 0; sec < 120; ++sec) {
      for (int k = 0; k < 50; ++k) {
        const double t = sec + k / 50.0;
        if (k == 0) {
          const double lat_min = 12.34567 + 1e-4 * t, lon_min = 45.67891 - 2e-4 * t;
          const int hh = 10 + sec / 3600, mm = (sec / 60) % 60, ss = sec % 60;
          std::snprintf(body, sizeof body, "GPGGA,%02d%02d%02d.00,47%08.5f,N,122%08.5f,W,2,11,0.8,%.1f,M,-18.2,M,1.2,0133",
                        hh, mm, ss, lat_min, lon_min, 12.3 + 0.01 * sec);
          st.bytes += sentence(body);
          std::snprintf(body, sizeof body, "GPRMC,%02d%02d%02d.00,A,47%08.5f,N,122%08.5f,W,%.3f,%.2f,131226,15.4,E,D",
                        hh, mm, ss, lat_min, lon_min, 3.2 + 0.1 * std::sin(t), std::fmod(40.0 + t, 360.0));
          st.bytes += sentence(body);
          st.sentences += 2;
        }
        if (k % 5 == 0) {
          std::snprintf(body, sizeof body, "HCHDG,%.1f,0.0,E,15.4,E", std::fmod(30.0 + 3.0 * t, 360.0));
          st.bytes += sentence(body);
          ++st.sentences;
        }
        std::snprintf(body, sizeof body,
                      "VNYMR,%+08.3f,%+08.3f,%+08.3f,%+07.4f,%+07.4f,%+07.4f,%+07.3f,%+07.3f,%+07.3f,%+09.6f,%+09.6f,%+09.6f",
                      std::fmod(30.0 + 3.0 * t, 360.0) - 180.0, 1.5 * std::sin(t), -2.0 * std::cos(t),
                      0.21 + 0.01 * std::sin(t), -0.05, 0.43, 0.1 * std::sin(3 * t), -0.2 * std::cos(2 * t),
                      -9.806 + 0.05 * std::sin(5 * t), 0.001 * k, -0.002 * std::cos(t), 0.0523 + 0.001 * std::sin(t));
        st.bytes += sentence(body);
        ++st.sentences;
      }
    }
    return st;
  }();
  return s;
}

constexpr std::size_t kChunk = 4096;

void BM_FrameAndDecode(benchmark::State& state) {
  const Stream& s = mixed_stream();
  std::uint64_t samples = 0;
  for (auto _ : state) {
    LineFramer framer;
    SampleDecoder dec;
    double t = 0.0;
    for (std::size_t i = 0; i < s.bytes.size(); i += kChunk) {
      framer.feed(std::string_view(s.bytes).substr(i, kChunk), [&](std::string_view line) {
        const DecodeResult r = dec.decode(line, t);
        t += 0.02;
        samples += static_cast<std::uint64_t>(r.count);
        benchmark::DoNotOptimize(r);
      });
    }
    if (dec.counters().accepted_total() != s.sentences) state.SkipWithError("not every sentence accepted");
  }
  benchmark::DoNotOptimize(samples);
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * s.sentences));
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * s.bytes.size()));
  state.counters["sentences"] = static_cast<double>(s.sentences);
  state.counters["bytes"] = static_cast<double>(s.bytes.size());
}
BENCHMARK(BM_FrameAndDecode)->Unit(benchmark::kMicrosecond);

void BM_FrameOnly(benchmark::State& state) {
  const Stream& s = mixed_stream();
  for (auto _ : state) {
    LineFramer framer;
    std::size_t n = 0;
    for (std::size_t i = 0; i < s.bytes.size(); i += kChunk)
      framer.feed(std::string_view(s.bytes).substr(i, kChunk), [&](std::string_view line) { n += line.size(); });
    benchmark::DoNotOptimize(n);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * s.sentences));
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * s.bytes.size()));
}
BENCHMARK(BM_FrameOnly)->Unit(benchmark::kMicrosecond);

/// An istream over a string without copying it.
class ViewBuf : public std::streambuf {
 public:
  explicit ViewBuf(const std::string& s) {
    char* p = const_cast<char*>(s.data());
    setg(p, p, p + s.size());
  }
};

const std::string& mixed_log() {
  static const std::string log = [] {
    const Stream& s = mixed_stream();
    std::string out;
    LineFramer framer;
    double t = 0.0;
    framer.feed(s.bytes, [&](std::string_view line) {
      char ts[32];
      std::snprintf(ts, sizeof ts, "%.6f ", t);
      t += 0.02;
      ((out += ts) += line[1] == 'V' ? "imu " : "gps ") += line;
      out += '\n';
    });
    return out;
  }();
  return log;
}

void BM_LogReader(benchmark::State& state) {
  const std::string& log = mixed_log();
  const std::size_t lines = mixed_stream().sentences;
  for (auto _ : state) {
    ViewBuf buf(log);
    std::istream in(&buf);
    usv_fusion::LogReader reader(in);
    usv_fusion::LogLine l;
    std::size_t n = 0, bytes = 0;
    while (reader.next(l)) {
      n += l.ok() ? 1 : 0;
      bytes += l.sentence.size();
    }
    benchmark::DoNotOptimize(bytes);
    if (n != lines) state.SkipWithError("not every line read");
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * lines));
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * log.size()));
}
BENCHMARK(BM_LogReader)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
