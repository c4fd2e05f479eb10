#pragma once
// Sentence validation: framing, length, printable bytes, checksum, talker/type address,
// and splitting the data part into fields. Views only: nothing is copied or allocated.
#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string_view>

#include "usv_fusion/nmea/checksum.hpp"
#include "usv_fusion/nmea/error.hpp"

namespace usv_fusion::nmea {

/// Longest sentence accepted, from the start character through the checksum, without the
/// line ending. NMEA 0183 allows 82 characters including CR LF, but real receivers exceed it
/// (Trimble RTK GGA with 8-decimal coordinates: 91; VectorNav $VNYMR with signs: ~110), so the
/// bound is about twice the standard's: generous for real devices, small enough to keep the
/// framer's buffer on the stack and a garbage stream from growing anything.
inline constexpr std::size_t kMaxSentenceLength = 160;

/// Most fields split out of one sentence (GSV carries 19-21, GSA 17-18).
inline constexpr std::size_t kMaxFields = 40;

/// A validated sentence: views into the caller's text.
struct Sentence {
  char start = '$';            // '$' (parametric) or '!' (encapsulation, e.g. AIS)
  bool proprietary = false;    // "$P..." : talker is "P", type is the manufacturer code and rest
  bool has_checksum = false;   // false only when accepted leniently
  std::string_view talker;     // "GP", "GN", "HE", "VN", ... ; "P" when proprietary
  std::string_view type;       // "GGA", "HDT", "YMR", ... ; e.g. "GRME" when proprietary
  std::string_view data;       // between the address's ',' and '*' (empty when none)
  std::string_view text;       // the whole sentence, line ending and extra '$' removed
};

/// The data part split at ','. Index past the end gives an empty (absent) field.
struct Fields {
  struct Ref {  // trivial, so a Fields on the stack costs no initialisation
    const char* p;
    std::size_t n;
  };
  std::array<Ref, kMaxFields> f;  // only [0, n) is set
  std::size_t n = 0;
  std::string_view operator[](std::size_t i) const {
    return (i < n && i < kMaxFields) ? std::string_view(f[i].p, f[i].n) : std::string_view{};
  }
  std::size_t size() const { return n; }
};

namespace detail {
constexpr int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  return -1;
}
// Byte classes inside a sentence: 0 ordinary printable, else star / start character / bad.
inline constexpr std::uint8_t kClsStar = 1, kClsStart = 2, kClsBad = 3;
constexpr std::array<std::uint8_t, 256> make_sentence_classes() {
  std::array<std::uint8_t, 256> t{};
  for (int c = 0; c < 256; ++c) t[static_cast<std::size_t>(c)] = (c >= 0x20 && c <= 0x7E) ? 0 : kClsBad;
  t['*'] = kClsStar;
  t['$'] = t['!'] = kClsStart;
  return t;
}
inline constexpr std::array<std::uint8_t, 256> kSentenceClass = make_sentence_classes();
inline constexpr std::uint64_t kBytes1 = 0x0101010101010101ULL, kBytes80 = 0x8080808080808080ULL;  // per byte: 1, 0x80
/// True when none of the 8 bytes in x is outside 0x20..0x7E or one of '*', '$', '!' (class 0).
/// Byte-parallel tests (exact as "any byte" tests; the per-byte flags may overcount).
constexpr bool ordinary8(std::uint64_t x) {
  auto has_zero = [](std::uint64_t v) { return (v - kBytes1) & ~v & kBytes80; };
  const std::uint64_t below = (x - kBytes1 * 0x20) & ~x;   // a byte < 0x20 (among bytes < 0x80)
  const std::uint64_t above = (x + kBytes1 * 0x01) | x;    // a byte > 0x7E
  const std::uint64_t special = has_zero(x ^ (kBytes1 * '*')) | has_zero(x ^ (kBytes1 * '$')) | has_zero(x ^ (kBytes1 * '!'));
  return (((below | above) & kBytes80) | special) == 0;
}
/// 0x80 in each byte of x that equals c, 0 in the others (exact per byte, unlike has_zero above).
constexpr std::uint64_t bytes_equal8(std::uint64_t x, unsigned char c) {
  constexpr std::uint64_t k7f = 0x7F7F7F7F7F7F7F7FULL;
  const std::uint64_t y = x ^ (kBytes1 * c);
  return ~(((y & k7f) + k7f) | y | k7f);
}
constexpr bool is_upper_alnum(char c) { return (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9'); }
/// The address (talker + type, or 'P' + manufacturer code) of a sentence starting with out.start.
inline Error parse_address(std::string_view address, Sentence& out) {
  for (char c : address)
    if (!is_upper_alnum(c)) return Error::bad_address;
  if (out.start == '$' && !address.empty() && address[0] == 'P') {
    if (address.size() < 2) return Error::bad_address;
    out.proprietary = true;
    out.talker = address.substr(0, 1);
    out.type = address.substr(1);
    return Error::none;
  }
  out.proprietary = false;
  // Two-letter talker, then a type of at least three characters.
  if (address.size() < 5 || address[0] < 'A' || address[0] > 'Z' || address[1] < 'A' || address[1] > 'Z')
    return Error::bad_address;
  out.talker = address.substr(0, 2);
  out.type = address.substr(2);
  return Error::none;
}
}  // namespace detail

/// Remove a trailing line ending (any mix of CR and LF).
constexpr std::string_view strip_line_ending(std::string_view s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

/// Validate one sentence (line ending optional). Strict by default: a missing checksum is
/// Error::no_checksum unless `lenient_checksum`. A doubled start ("$$GPGGA", as the ST Teseo
/// sends) is accepted as one '$'.
inline Error parse_sentence(std::string_view line, Sentence& out, bool lenient_checksum = false) {
  std::string_view s = strip_line_ending(line);
  while (s.size() >= 2 && s[0] == '$' && s[1] == '$') s.remove_prefix(1);
  if (s.size() < 2 || (s[0] != '$' && s[0] != '!')) return Error::framing;
  if (s.size() > kMaxSentenceLength) return Error::too_long;
  out.start = s[0];
  out.text = s;

  // One pass: printable check, embedded start characters, checksum, find '*'.
  const char* p = s.data() + 1;
  const char* const end = s.data() + s.size();
  // Eight ordinary bytes at a time (XOR is byte-wise, so the words' XOR folds to the bytes' XOR),
  // then byte by byte from the first word holding anything else.
  std::uint64_t acc = 0;
  for (std::uint64_t x = 0; end - p >= 8; p += 8) {
    std::memcpy(&x, p, 8);
    if (!detail::ordinary8(x)) break;
    acc ^= x;
  }
  acc ^= acc >> 32;
  acc ^= acc >> 16;
  acc ^= acc >> 8;
  auto sum = static_cast<std::uint8_t>(acc);
  for (; p != end; ++p) {
    const unsigned char c = static_cast<unsigned char>(*p);
    const std::uint8_t k = detail::kSentenceClass[c];
    if (k != 0) {
      if (k == detail::kClsStar) break;
      return k == detail::kClsBad ? Error::non_printable : Error::cut_off;
    }
    sum ^= c;
  }
  const char* const star = p;
  if (star == end) {
    if (!lenient_checksum) return Error::no_checksum;
    out.has_checksum = false;
  } else {
    const std::size_t ndig = static_cast<std::size_t>(end - star - 1);
    for (const char* q = star + 1; q != end; ++q) {
      const unsigned char c = static_cast<unsigned char>(*q);
      if (c < 0x20 || c > 0x7E) return Error::non_printable;
      if (c == '$' || c == '!') return Error::cut_off;
    }
    if (ndig == 0) return Error::empty_checksum;
    if (ndig == 1) return Error::short_checksum;
    if (ndig > 2) return Error::long_checksum;
    const int hi = detail::hex_value(star[1]);
    const int lo = detail::hex_value(star[2]);
    if (hi < 0 || lo < 0) return Error::bad_checksum_format;
    if (static_cast<std::uint8_t>(hi * 16 + lo) != sum) return Error::checksum;
    out.has_checksum = true;
  }

  // Address: up to the first ',' (or the '*').
  const std::string_view body(s.data() + 1, static_cast<std::size_t>(star - (s.data() + 1)));
  const std::size_t comma = body.find(',');
  out.data = (comma == std::string_view::npos) ? std::string_view{} : body.substr(comma + 1);
  return detail::parse_address(body.substr(0, comma), out);
}

/// Start, talker and type of a line whether or not it passes parse_sentence (nmea_dump shows
/// them beside a checksum or field error). True when the line starts with '$' or '!' (or "$$")
/// and its address, up to the first ',' or '*', is well-formed; out.data and out.text are left
/// empty.
inline bool peek_address(std::string_view line, Sentence& out) {
  std::string_view s = strip_line_ending(line);
  while (s.size() >= 2 && s[0] == '$' && s[1] == '$') s.remove_prefix(1);
  out = Sentence{};
  if (s.size() < 2 || (s[0] != '$' && s[0] != '!')) return false;
  out.start = s[0];
  s.remove_prefix(1);
  const std::size_t end = s.find_first_of(",*");
  return detail::parse_address(s.substr(0, end), out) == Error::none;
}

/// Split the data part at ','. More than kMaxFields fields: Error::too_many_fields.
inline Error split_fields(std::string_view data, Fields& out) {
  out.n = 0;
  const char* p = data.data();
  const char* const end = p + data.size();
  const char* begin = p;
  auto field = [&](const char* stop) {  // the field [begin, stop); false when there are too many
    if (out.n == kMaxFields) return false;
    out.f[out.n++] = Fields::Ref{begin, static_cast<std::size_t>(stop - begin)};
    return true;
  };
  // (begin moves past a comma only: never past the end, which may be a null data())
  auto comma = [&](const char* c) {
    if (!field(c)) return false;
    begin = c + 1;
    return true;
  };
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__ && (defined(__GNUC__) || defined(__clang__))
  // Eight bytes at a time: the commas of a word by their flags, lowest address first.
  for (std::uint64_t x = 0; end - p >= 8; p += 8) {
    std::memcpy(&x, p, 8);
    for (std::uint64_t m = detail::bytes_equal8(x, ','); m != 0; m &= m - 1)
      if (!comma(p + (__builtin_ctzll(m) >> 3))) return Error::too_many_fields;
  }
#endif
  for (; p != end; ++p)
    if (*p == ',' && !comma(p)) return Error::too_many_fields;
  return field(end) ? Error::none : Error::too_many_fields;
}

}  // namespace usv_fusion::nmea
