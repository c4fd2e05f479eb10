// Fuzz target: bytes -> nmea::LineFramer -> nmea::SampleDecoder, as a serial reader does.
// Input: byte 0 chooses the options (lenient checksum) and the chunking; the rest is the stream.
// Invariants checked (a failure aborts):
//   - framing is independent of how the stream is split into chunks (same sentences, same counters);
//   - every framed sentence starts with '$' or '!', is printable, at most kMaxSentence bytes;
//   - every sentence decode()s with a consistent outcome: an error gives no sample; a result has
//     at most 2 samples; each counter table sums to the number of decode() calls;
//   - every sample carries the receive time it was given and finite values (lat/lon only when
//     position_valid, within range);
//   - decode() called directly on each raw input line (not framed) obeys the same rules.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include <usv_fusion/nmea/decoder.hpp>
#include <usv_fusion/nmea/framer.hpp>

#include "fuzz_check.hpp"

using namespace usv_fusion;
using namespace usv_fusion::nmea;

namespace {

bool finite_opt(const std::optional<double>& v) { return !v || std::isfinite(*v); }

void check_sample(const SensorSample& s, double t) {
  FUZZ_CHECK(sample_time(s) == t);
  if (const auto* f = std::get_if<GpsFix>(&s)) {
    if (f->position_valid) {
      FUZZ_CHECK(std::isfinite(f->lat_deg) && std::abs(f->lat_deg) <= 90.0);
      FUZZ_CHECK(std::isfinite(f->lon_deg) && std::abs(f->lon_deg) <= 180.0);
    }
    FUZZ_CHECK(finite_opt(f->utc_s) && finite_opt(f->hdop) && finite_opt(f->alt_m) && finite_opt(f->mag_variation_deg));
  } else if (const auto* v = std::get_if<GpsVelocity>(&s)) {
    FUZZ_CHECK(std::isfinite(v->speed_mps) && v->speed_mps >= 0.0);
    FUZZ_CHECK(finite_opt(v->course_true_deg) && finite_opt(v->utc_s));
  } else if (const auto* n = std::get_if<GpsNoise>(&s)) {
    FUZZ_CHECK(std::isfinite(n->std_lat_m) && std::isfinite(n->std_lon_m) && finite_opt(n->std_alt_m));
  } else if (const auto* h = std::get_if<CompassHeading>(&s)) {
    FUZZ_CHECK(std::isfinite(h->heading_deg));
    FUZZ_CHECK(finite_opt(h->deviation_deg) && finite_opt(h->variation_deg));
  } else if (const auto* m = std::get_if<ImuSample>(&s)) {
    FUZZ_CHECK(m->accel_mps2.allFinite() && m->gyro_rps.allFinite());
    FUZZ_CHECK(!m->mag_gauss || m->mag_gauss->allFinite());
    FUZZ_CHECK(!m->orientation || m->orientation->coeffs().allFinite());
  }
}

void decode_checked(SampleDecoder& dec, std::string_view sentence, double t, std::uint64_t& calls) {
  const DecodeResult r = dec.decode(sentence, t);
  ++calls;
  FUZZ_CHECK(r.count >= 0 && r.count <= 2);
  if (!r.ok()) FUZZ_CHECK(r.count == 0);
  for (int i = 0; i < r.count; ++i) check_sample(r.samples[static_cast<std::size_t>(i)], t);
  const DecodeCounters& c = dec.counters();
  FUZZ_CHECK(c.total() == calls);
  FUZZ_CHECK(c.rejected[0] == 0);  // Error::none is never a rejection
}

// The sentences framed, back to back, and where each ends (no allocation once warm).
struct Framed {
  std::string text;
  std::vector<std::size_t> ends;
  FramerCounters counters;
  std::size_t size() const { return ends.size(); }
  std::string_view operator[](std::size_t i) const {
    const std::size_t b = i ? ends[i - 1] : 0;
    return std::string_view(text).substr(b, ends[i] - b);
  }
  bool operator==(const Framed& o) const { return text == o.text && ends == o.ends; }
};

bool same(const FramerCounters& a, const FramerCounters& b) {
  return a.bytes == b.bytes && a.sentences == b.sentences && a.framing == b.framing && a.too_long == b.too_long &&
         a.non_printable == b.non_printable && a.cut_off == b.cut_off && a.doubled_start == b.doubled_start;
}

// Frame `in` in chunks whose sizes come from a small LCG seeded by `seed` (seed 0: one chunk).
void frame(std::string_view in, unsigned seed, Framed& out) {
  out.text.clear();
  out.ends.clear();
  LineFramer framer;
  auto keep = [&](std::string_view s) {
    out.text.append(s);
    out.ends.push_back(out.text.size());
  };
  if (seed == 0) {
    framer.feed(in, keep);
  } else {
    std::uint32_t x = seed * 2654435761u + 1u;
    const std::size_t max_chunk = 1 + seed % 97;
    std::size_t i = 0;
    while (i < in.size()) {
      x = x * 1664525u + 1013904223u;
      const std::size_t n = 1 + (x >> 8) % max_chunk;
      framer.feed(in.substr(i, n), keep);
      i += n;
    }
  }
  framer.finish_each(keep);
  out.counters = framer.counters();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const unsigned ctl = data[0];
  const std::string_view in(reinterpret_cast<const char*>(data + 1), size - 1);

  static Framed whole, parts;
  frame(in, 0, whole);
  frame(in, 1 + (ctl >> 1), parts);
  FUZZ_CHECK(whole == parts);
  FUZZ_CHECK(same(whole.counters, parts.counters));
  FUZZ_CHECK(whole.counters.bytes == in.size());
  FUZZ_CHECK(whole.counters.sentences == whole.size());

  DecodeOptions opt;
  opt.lenient_checksum = (ctl & 1u) != 0;
  SampleDecoder dec(opt);
  std::uint64_t calls = 0;
  double t = 0.0;
  for (std::size_t i = 0; i < whole.size(); ++i) {
    const std::string_view s = whole[i];
    FUZZ_CHECK(!s.empty() && (s[0] == '$' || s[0] == '!'));
    FUZZ_CHECK(s.size() <= LineFramer::kMaxSentence);
    for (char c : s) FUZZ_CHECK(static_cast<unsigned char>(c) >= 0x20 && static_cast<unsigned char>(c) <= 0x7E);
    decode_checked(dec, s, t, calls);
    t += 0.02;
  }
  // The decoder on unframed text: each LF-separated line as it is (CR, other bytes and all).
  SampleDecoder raw(opt);
  std::uint64_t raw_calls = 0;
  std::size_t b = 0;
  while (b <= in.size()) {
    std::size_t e = in.find('\n', b);
    if (e == std::string_view::npos) e = in.size();
    decode_checked(raw, in.substr(b, e - b), 1.0, raw_calls);
    b = e + 1;
  }
  return 0;
}
