// LineFramer: chunking, line endings, resync, bounds, counters.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include <usv_fusion/nmea/framer.hpp>

using namespace usv_fusion::nmea;

namespace {
std::vector<std::string> frame(LineFramer& f, const std::vector<std::string>& chunks, bool finish = true) {
  std::vector<std::string> out;
  for (const auto& c : chunks) f.feed(c, [&](std::string_view s) { out.emplace_back(s); });
  if (finish) f.finish_each([&](std::string_view s) { out.emplace_back(s); });
  return out;
}
std::vector<std::string> frame(const std::string& text) {
  LineFramer f;
  return frame(f, {text});
}
const std::string kGga = "$GPGGA,132820.60,4134.49821229,N,09345.03351845,W,2,09,1.0,278.020,M,-31.442,M,7.6,0133*7E";
const std::string kHdt = "$HEHDT,4.0,T*2B";
}  // namespace

TEST(Framer, LineEndingVariants) {
  for (const char* eol : {"\n", "\r", "\r\n", "\r\r\n", "\n\r"}) {
    auto out = frame(kHdt + eol + kGga + eol + kHdt + eol);
    ASSERT_EQ(out.size(), 3u) << "eol variant size " << std::string(eol).size();
    EXPECT_EQ(out[0], kHdt);
    EXPECT_EQ(out[1], kGga);
    EXPECT_EQ(out[2], kHdt);
  }
  // mixed in one stream (ch-4711 does this)
  auto out = frame(kHdt + "\r\n" + kHdt + "\n" + kHdt + "\r" + kHdt + "\r\r\n");
  EXPECT_EQ(out.size(), 4u);
}

TEST(Framer, SplitAtEveryBytePosition) {
  const std::string text = kGga + "\r\n" + kHdt + "\r\n!AIVDM,1,1,,B,13aG,0*24\n";
  for (std::size_t i = 0; i <= text.size(); ++i) {
    for (std::size_t j = i; j <= text.size(); j += 7) {
      LineFramer f;
      auto out = frame(f, {text.substr(0, i), text.substr(i, j - i), text.substr(j)});
      ASSERT_EQ(out.size(), 3u) << i << "," << j;
      EXPECT_EQ(out[0], kGga) << i << "," << j;
      EXPECT_EQ(out[1], kHdt) << i << "," << j;
      EXPECT_EQ(f.counters().errors(), 0u);
    }
  }
}

TEST(Framer, ByteByByte) {
  const std::string text = kGga + "\r\n" + kHdt + "\r\n";
  LineFramer f;
  std::vector<std::string> chunks;
  for (char c : text) chunks.emplace_back(1, c);
  auto out = frame(f, chunks);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[0], kGga);
  EXPECT_EQ(out[1], kHdt);
  EXPECT_EQ(f.counters().bytes, text.size());
}

TEST(Framer, ViewPointsIntoChunkWhenWhole) {
  const std::string text = kHdt + "\r\n";
  LineFramer f;
  f.push(text);
  std::string_view s;
  ASSERT_TRUE(f.next(s));
  EXPECT_EQ(s.data(), text.data());  // zero copy
  EXPECT_FALSE(f.next(s));
}

TEST(Framer, StartsMidSentence) {
  LineFramer f;
  auto out = frame(f, {",1.7,-30.40,M,-13.9,M,,*7D\r\n" + kHdt + "\r\n"});
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0], kHdt);
  EXPECT_EQ(f.counters().framing, 1u);
}

TEST(Framer, DoubledDollar) {
  LineFramer f;
  auto out = frame(f, {"$" + kHdt + "\r\n$$" + kHdt + "\n"});
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[0], kHdt);
  EXPECT_EQ(out[1], kHdt);
  EXPECT_EQ(f.counters().doubled_start, 3u);
  EXPECT_EQ(f.counters().errors(), 0u);
}

TEST(Framer, CutOffByNextDollarKeepsTheNextOne) {
  LineFramer f;
  const std::string gll = "$GPGLL,2638.1728,N,08011.3893,W,030131.000,A,A*41";
  auto out = frame(f, {"$GPGGA,030130" + gll + "\r\n" + kHdt + "\r\n"});
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[0], gll);
  EXPECT_EQ(out[1], kHdt);
  EXPECT_EQ(f.counters().cut_off, 1u);
  // also when the cut-off sentence started in an earlier chunk
  LineFramer g;
  out = frame(g, {"$GPGGA,03", "0130$GPG", "LL,2638.1728,N,08011.3893,W,030131.000,A,A*41\n"});
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0], gll);
  EXPECT_EQ(g.counters().cut_off, 1u);
}

TEST(Framer, NonPrintableDropsTheSentence) {
  LineFramer f;
  std::string bad = kHdt;
  bad[5] = '\x01';
  std::string hi = kHdt;
  hi[7] = '\xC3';
  auto out = frame(f, {bad + "\r\n" + hi + "\r\n" + kHdt + "\r\n"});
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0], kHdt);
  EXPECT_EQ(f.counters().non_printable, 2u);
  EXPECT_EQ(f.counters().framing, 0u);  // the rest of a dropped line is not counted twice
}

TEST(Framer, LengthLimitBothSides) {
  const std::string at_limit = "$GPXXX," + std::string(LineFramer::kMaxSentence - 7, 'A');
  ASSERT_EQ(at_limit.size(), LineFramer::kMaxSentence);
  const std::string over = at_limit + "B";
  for (std::size_t split : {std::size_t{0}, std::size_t{3}, std::size_t{80}, at_limit.size()}) {
    LineFramer f;
    const std::string text = at_limit + "\r\n" + over + "\r\n" + kHdt + "\n";
    auto out = frame(f, {text.substr(0, split), text.substr(split)});
    ASSERT_EQ(out.size(), 2u) << split;
    EXPECT_EQ(out[0], at_limit);
    EXPECT_EQ(out[1], kHdt);
    EXPECT_EQ(f.counters().too_long, 1u);
  }
  // a megabyte without a line end: one too_long, nothing grows, resync afterwards
  LineFramer f;
  auto out = frame(f, {"$" + std::string(1 << 20, 'x'), "\n" + kHdt + "\n"});
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(f.counters().too_long, 1u);
}

TEST(Framer, FinishReturnsUnterminatedLastSentence) {
  LineFramer f;
  auto out = frame(f, {kHdt + "\n" + kHdt});
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[1], kHdt);
  std::string_view s;
  EXPECT_FALSE(f.finish(s));
}

TEST(Framer, RandomGarbageNeverCrashesAndIsBounded) {
  std::uint32_t x = 12345;
  std::string junk;
  for (int i = 0; i < 200000; ++i) {
    x = x * 1664525u + 1013904223u;
    const unsigned r = x >> 24;
    junk.push_back(r < 8 ? '$' : r < 16 ? '\n' : r < 20 ? '\r' : static_cast<char>(r));
  }
  LineFramer f;
  std::size_t n = 0, maxlen = 0;
  for (std::size_t i = 0; i < junk.size(); i += 777)
    f.feed(std::string_view(junk).substr(i, 777), [&](std::string_view s) {
      ++n;
      maxlen = std::max(maxlen, s.size());
      EXPECT_TRUE(s[0] == '$' || s[0] == '!');
    });
  EXPECT_GT(n, 0u);
  EXPECT_LE(maxlen, LineFramer::kMaxSentence);
  EXPECT_GT(f.counters().non_printable + f.counters().cut_off, 0u);
}

TEST(Framer, FinishReturnsSentencesNeverDrainedThenThePartialOne) {
  // push() without next(): finish() used to drop the three complete sentences
  const std::string text = kHdt + "\r\n" + kGga + "\n" + kHdt + "\r" + "$GPHDT,1";
  LineFramer f;
  f.push(text);
  std::vector<std::string> out;
  std::string_view s;
  while (f.finish(s)) out.emplace_back(s);
  ASSERT_EQ(out.size(), 4u);
  EXPECT_EQ(out[0], kHdt);
  EXPECT_EQ(out[1], kGga);
  EXPECT_EQ(out[2], kHdt);
  EXPECT_EQ(out[3], "$GPHDT,1");
  EXPECT_EQ(f.counters().sentences, 4u);
  EXPECT_FALSE(f.finish(s));
  // partly drained: the rest, in order
  LineFramer g;
  g.push(text);
  ASSERT_TRUE(g.next(s));
  EXPECT_EQ(s, kHdt);
  out.clear();
  g.finish_each([&](std::string_view x) { out.emplace_back(x); });
  ASSERT_EQ(out.size(), 3u);
  EXPECT_EQ(out[0], kGga);
  EXPECT_EQ(out[2], "$GPHDT,1");
  // the framer is reusable afterwards
  out = frame(g, {kHdt + "\n"});
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0], kHdt);
}
