// Our framer + decoder on the peer benchmarks' files (bench/peers/make_stream.cpp):
// the bytes of the file in 4 KiB chunks through LineFramer and SampleDecoder, as a serial reader
// does. USV_PEER_DATA names the directory with mixed.nmea and common.nmea. Items = sentences.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <fstream>
#include <iterator>
#include <string>

#include <usv_fusion/nmea/decoder.hpp>
#include <usv_fusion/nmea/framer.hpp>

using namespace usv_fusion::nmea;

namespace {

std::string read_file(const char* name) {
  const char* dir = std::getenv("USV_PEER_DATA");
  std::ifstream in(std::string(dir ? dir : ".") + "/" + name, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

void run(benchmark::State& state, const char* file) {
  const std::string bytes = read_file(file);
  if (bytes.empty()) {
    state.SkipWithError("no input: set USV_PEER_DATA");
    return;
  }
  std::uint64_t sentences = 0, accepted = 0, samples = 0;
  for (auto _ : state) {
    LineFramer framer;
    SampleDecoder dec;
    double t = 0.0;
    for (std::size_t i = 0; i < bytes.size(); i += 4096) {
      framer.feed(std::string_view(bytes).substr(i, 4096), [&](std::string_view line) {
        const DecodeResult r = dec.decode(line, t);
        t += 0.02;
        samples += static_cast<std::uint64_t>(r.count);
        benchmark::DoNotOptimize(r);
      });
    }
    sentences = framer.counters().sentences;
    accepted = dec.counters().accepted_total();
  }
  benchmark::DoNotOptimize(samples);
  if (accepted != sentences) state.SkipWithError("a sentence was not accepted");
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * sentences));
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * bytes.size()));
  state.counters["sentences"] = static_cast<double>(sentences);
}

void BM_PeerDecoderMixed(benchmark::State& s) { run(s, "mixed.nmea"); }
void BM_PeerDecoderCommon(benchmark::State& s) { run(s, "common.nmea"); }
BENCHMARK(BM_PeerDecoderMixed)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PeerDecoderCommon)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
