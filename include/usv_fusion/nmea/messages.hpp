#pragma once
// Sentence type recognition and THE dispatch over sentence types: parse_typed() parses a
// validated sentence into its typed message on the stack and hands it to a callback, once per
// sentence. parse_message() (the Message variant, for nmea_dump and tests) and SampleDecoder
// (message -> samples by overload, decoder.hpp) are both built on it; no other switch over
// sentence types exists.
#include <cstddef>
#include <cstdint>
#include <string_view>
#include <type_traits>
#include <variant>

#include "usv_fusion/nmea/compass.hpp"
#include "usv_fusion/nmea/gps.hpp"
#include "usv_fusion/nmea/sentence.hpp"
#include "usv_fusion/nmea/vectornav.hpp"

namespace usv_fusion::nmea {

/// The sentence types this library decodes (any talker; VectorNav ones need talker "VN").
enum class SentenceType : std::uint8_t { gga, rmc, vtg, gll, gsa, gst, hdt, hdm, hdg, vnymr, vnimu, other };
inline constexpr std::size_t kNumSentenceTypes = static_cast<std::size_t>(SentenceType::other);

constexpr const char* to_string(SentenceType t) {
  constexpr const char* names[] = {"GGA", "RMC", "VTG", "GLL", "GSA", "GST",
                                   "HDT", "HDM", "HDG", "VNYMR", "VNIMU", "other"};
  return names[static_cast<std::size_t>(t)];
}

inline SentenceType sentence_type(const Sentence& s) {
  if (s.start != '$' || s.proprietary || s.type.size() != 3) return SentenceType::other;
  const char a = s.type[0], b = s.type[1], c = s.type[2];
  if (s.talker == "VN") {
    if (a == 'Y' && b == 'M' && c == 'R') return SentenceType::vnymr;
    if (a == 'I' && b == 'M' && c == 'U') return SentenceType::vnimu;
    return SentenceType::other;
  }
  switch (a) {
    case 'G':
      if (b == 'G' && c == 'A') return SentenceType::gga;
      if (b == 'L' && c == 'L') return SentenceType::gll;
      if (b == 'S' && c == 'A') return SentenceType::gsa;
      if (b == 'S' && c == 'T') return SentenceType::gst;
      break;
    case 'R':
      if (b == 'M' && c == 'C') return SentenceType::rmc;
      break;
    case 'V':
      if (b == 'T' && c == 'G') return SentenceType::vtg;
      break;
    case 'H':
      if (b == 'D' && c == 'T') return SentenceType::hdt;
      if (b == 'D' && c == 'M') return SentenceType::hdm;
      if (b == 'D' && c == 'G') return SentenceType::hdg;
      break;
    default: break;
  }
  return SentenceType::other;
}

using Message = std::variant<std::monostate, GgaMessage, RmcMessage, VtgMessage, GllMessage,
                             GsaMessage, GstMessage, HdtMessage, HdmMessage, HdgMessage,
                             VnymrMessage, VnimuMessage>;

/// Parse a validated sentence of type `type` (sentence_type(s)) into its typed message and, when
/// it parsed, call on_message(const XxxMessage&). Returns the parser's error (on_message not
/// called) or Error::unsupported for SentenceType::other. No allocation.
template <class F> Error parse_typed(SentenceType type, const Sentence& s, F&& on_message) {
  auto run = [&s, &on_message](auto msg, auto parser) {
    const Error e = parser(s, msg);
    if (e == Error::none) on_message(static_cast<const decltype(msg)&>(msg));
    return e;
  };
  switch (type) {
    case SentenceType::gga: return run(GgaMessage{}, parse_gga);
    case SentenceType::rmc: return run(RmcMessage{}, parse_rmc);
    case SentenceType::vtg: return run(VtgMessage{}, parse_vtg);
    case SentenceType::gll: return run(GllMessage{}, parse_gll);
    case SentenceType::gsa: return run(GsaMessage{}, parse_gsa);
    case SentenceType::gst: return run(GstMessage{}, parse_gst);
    case SentenceType::hdt: return run(HdtMessage{}, parse_hdt);
    case SentenceType::hdm: return run(HdmMessage{}, parse_hdm);
    case SentenceType::hdg: return run(HdgMessage{}, parse_hdg);
    case SentenceType::vnymr: return run(VnymrMessage{}, parse_vnymr);
    case SentenceType::vnimu: return run(VnimuMessage{}, parse_vnimu);
    case SentenceType::other: break;
  }
  return Error::unsupported;
}

/// Parse a validated sentence into its typed message; Error::unsupported for other types
/// (the message is then std::monostate, as after any error).
inline Error parse_message(const Sentence& s, Message& out) {
  out = std::monostate{};
  return parse_typed(sentence_type(s), s, [&out](const auto& m) { out = m; });
}

/// Informative fields a message dropped (gps.hpp); 0 for types without informative fields.
template <class M> constexpr int informative_dropped(const M& m) {
  (void)m;
  if constexpr (std::is_same_v<M, GgaMessage> || std::is_same_v<M, RmcMessage> || std::is_same_v<M, VtgMessage> ||
                std::is_same_v<M, GllMessage> || std::is_same_v<M, GsaMessage>)
    return m.informative_dropped;
  else
    return 0;
}

}  // namespace usv_fusion::nmea
