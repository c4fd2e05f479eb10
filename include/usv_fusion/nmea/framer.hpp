#pragma once
// LineFramer: bytes in any chunking in, complete sentences out (docs/design.md, Data flow).
//   - a sentence starts at '$' or '!' and ends at CR or LF (so CR, LF, CRLF, CRCRLF all work;
//     the extra line-end bytes are skipped);
//   - bytes outside a sentence (a stream that starts mid-sentence, comments, noise) are
//     skipped and counted once per run as `framing`;
//   - a '$' or '!' inside a sentence cuts it off: it is dropped (`cut_off`) and the new one
//     kept; a doubled start ("$$GPGGA") is one start (`doubled_start`, not an error);
//   - a non-printable byte drops the sentence (`non_printable`); more than
//     kMaxSentenceLength bytes drops it (`too_long`); the framer then skips to the next line
//     end or start character.
// Fixed-capacity buffer, no allocation. A sentence is returned as a view: into the caller's
// chunk when it lies wholly inside it, else into the framer's buffer; valid until the next
// push()/feed()/next()/finish() call (and while the chunk is alive).
#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string_view>

#include "usv_fusion/nmea/sentence.hpp"

namespace usv_fusion::nmea {

struct FramerCounters {
  std::uint64_t bytes = 0;          // bytes pushed
  std::uint64_t sentences = 0;      // sentences returned
  std::uint64_t framing = 0;        // runs of bytes outside any sentence
  std::uint64_t too_long = 0;
  std::uint64_t non_printable = 0;
  std::uint64_t cut_off = 0;
  std::uint64_t doubled_start = 0;  // "$$" (informational)
  std::uint64_t errors() const { return framing + too_long + non_printable + cut_off; }
};

namespace detail {
inline constexpr int kByteBody = 0, kByteStart = 1, kByteEol = 2, kByteBad = 3;
constexpr std::array<std::uint8_t, 256> make_framer_classes() {
  std::array<std::uint8_t, 256> t{};
  for (int c = 0; c < 256; ++c)
    t[static_cast<std::size_t>(c)] = static_cast<std::uint8_t>((c >= 0x20 && c <= 0x7E) ? kByteBody : kByteBad);
  t['$'] = t['!'] = kByteStart;
  t['\r'] = t['\n'] = kByteEol;
  return t;
}
inline constexpr std::array<std::uint8_t, 256> kFramerClass = make_framer_classes();
}  // namespace detail

class LineFramer {
 public:
  static constexpr std::size_t kMaxSentence = kMaxSentenceLength;

  /// Hand the framer the next chunk; then call next() until it returns false.
  void push(std::string_view chunk) {
    pos_ = chunk.data();
    end_ = chunk.data() + chunk.size();
    counters_.bytes += chunk.size();
  }

  /// Next complete sentence (without line ending) from the pushed bytes; false when the
  /// chunk is used up (a partial sentence is kept for the next chunk).
  bool next(std::string_view& out) {
    const char* p = pos_;
    const char* const end = end_;
    while (p != end) {
      if (state_ == State::in_sentence) {
        const char* const run = p;
        while (p != end && kClass[static_cast<unsigned char>(*p)] == kBody) ++p;
        const std::size_t n = static_cast<std::size_t>(p - run);
        if (len_ + n > kMaxSentence) {
          ++counters_.too_long;
          state_ = State::skip;
          chunk_start_ = nullptr;
          continue;
        }
        if (chunk_start_ == nullptr) std::memcpy(buf_.data() + len_, run, n);
        len_ += n;
        if (p == end) break;
        const unsigned char c = static_cast<unsigned char>(*p++);
        switch (kClass[c]) {
          case kEol:
            state_ = State::idle;
            out = chunk_start_ ? std::string_view(chunk_start_, len_) : std::string_view(buf_.data(), len_);
            chunk_start_ = nullptr;
            ++counters_.sentences;
            pos_ = p;
            return true;
          case kStart:
            if (len_ == 1 && c == static_cast<unsigned char>(first_)) ++counters_.doubled_start;
            else ++counters_.cut_off;
            start(p - 1);
            break;
          default:
            ++counters_.non_printable;
            state_ = State::skip;
            chunk_start_ = nullptr;
            break;
        }
      } else {
        // idle or skip: look for a start character; line ends return to idle.
        const unsigned char c = static_cast<unsigned char>(*p);
        const int cls = kClass[c];
        if (cls == kStart) {
          start(p);
        } else if (cls == kEol) {
          state_ = State::idle;
        } else if (state_ == State::idle) {
          ++counters_.framing;
          state_ = State::skip;
        }
        ++p;
      }
    }
    // Chunk used up: a partial sentence that lives in the chunk moves to the buffer.
    if (state_ == State::in_sentence && chunk_start_ != nullptr) {
      std::memcpy(buf_.data(), chunk_start_, len_);
      chunk_start_ = nullptr;
    }
    pos_ = end_;
    return false;
  }

  /// Push a chunk and call f(std::string_view) for each complete sentence in it.
  template <class F> void feed(std::string_view chunk, F&& f) {
    push(chunk);
    std::string_view s;
    while (next(s)) f(s);
  }

  /// End of input: returns, one per call, every complete sentence still in the pushed chunk
  /// (pushed but not drained with next()), then the pending sentence without its line end as
  /// complete; false when nothing is left. Call it until it returns false:
  ///     while (framer.finish(s)) use(s);
  bool finish(std::string_view& out) {
    if (next(out)) return true;
    if (state_ != State::in_sentence) {
      state_ = State::idle;
      return false;
    }
    state_ = State::idle;
    out = std::string_view(buf_.data(), len_);
    ++counters_.sentences;
    return true;
  }

  /// finish() for every remaining sentence: f(std::string_view) for each.
  template <class F> void finish_each(F&& f) {
    std::string_view s;
    while (finish(s)) f(s);
  }

  /// Forget any partial sentence (e.g. after a reconnect).
  void reset() {
    state_ = State::idle;
    len_ = 0;
    chunk_start_ = nullptr;
    pos_ = end_ = nullptr;
  }

  const FramerCounters& counters() const { return counters_; }

 private:
  enum class State : std::uint8_t { idle, in_sentence, skip };
  static constexpr int kBody = detail::kByteBody, kStart = detail::kByteStart, kEol = detail::kByteEol;

  static constexpr const std::array<std::uint8_t, 256>& kClass = detail::kFramerClass;

  void start(const char* at) {
    state_ = State::in_sentence;
    first_ = *at;
    chunk_start_ = at;
    len_ = 1;
  }

  const char* pos_ = nullptr;
  const char* end_ = nullptr;
  const char* chunk_start_ = nullptr;  // sentence start inside the current chunk, or null
  std::size_t len_ = 0;
  char first_ = '$';
  State state_ = State::idle;
  std::array<char, kMaxSentence + 1> buf_{};
  FramerCounters counters_;
};

}  // namespace usv_fusion::nmea
