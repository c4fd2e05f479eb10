#pragma once
// Load an EngineConfig from YAML (yaml-cpp; link yaml-cpp to use this header).
// Sections and keys are those of schema.hpp; a key missing from the file keeps its default.
// Every one of these is a ConfigError naming the problem (no surprises, never another exception):
// an unknown section or key, a key that is not a plain scalar (`? [a, b]`), a section or key
// given twice, a value of the wrong type (a number must be a plain or !!int / !!float scalar, so
// `!!str 4` and "4" are strings), a value outside its range, a second YAML document, a file that
// is not valid YAML, and a path that cannot be read (missing, a directory, larger than
// kMaxConfigBytes).
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <yaml-cpp/depthguard.h>
#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include <cerrno>
#include <cstring>
#include <optional>
#include <ostream>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "usv_fusion/engine/config/engine_config.hpp"
#include "usv_fusion/engine/config/schema.hpp"
#include "usv_fusion/engine/config/validation.hpp"

namespace usv_fusion {

class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

namespace detail {

inline std::string yaml_key_text(const YAML::Node& k) {
  return k.IsScalar() ? k.Scalar() : std::string("<a non-scalar key>");
}

/// A map's keys: plain scalars, each once. `where` names the map ("the top level", "section 'gps'").
inline void check_keys(const YAML::Node& map, const std::string& where, const std::string& prefix) {
  std::set<std::string> seen;
  for (const auto& kv : map) {
    if (!kv.first.IsScalar())
      throw ConfigError("config: " + where + " has a key that is not a plain name (" +
                        (kv.first.IsSequence() ? "a sequence" : kv.first.IsMap() ? "a map" : "empty") + ")");
    if (!seen.insert(kv.first.Scalar()).second)
      throw ConfigError("config: '" + prefix + kv.first.Scalar() + "' appears twice");
  }
}

/// What a value is, for messages: "'many'", "the quoted string '4'", "'4' tagged !!str", "a map".
inline std::string describe_value(const YAML::Node& v) {
  if (v.IsMap()) return "a map";
  if (v.IsSequence()) return "a sequence";
  if (!v.IsScalar()) return "nothing";
  const std::string& tag = v.Tag();
  const std::string& sc = v.Scalar();
  std::string text = "'" + (sc.size() <= 40 ? sc : sc.substr(0, 40) + "...") + "'";
  if (tag == "?") return text;
  if (tag == "!") return "the quoted string " + text;
  const std::string core = "tag:yaml.org,2002:";
  return text + " tagged " + (tag.rfind(core, 0) == 0 ? "!!" + tag.substr(core.size()) : tag);
}

/// The YAML tags a value of type T may carry: none ("?", a plain scalar) or its own type's.
template <class T> bool tag_fits(const std::string& tag) {
  if (tag == "?") return true;
  if constexpr (std::is_same_v<T, bool>) return tag == "tag:yaml.org,2002:bool";
  if constexpr (std::is_same_v<T, int>) return tag == "tag:yaml.org,2002:int";
  return tag == "tag:yaml.org,2002:float" || tag == "tag:yaml.org,2002:int";
}

inline bool section_known(const std::string& s) {
  for (const char* name : kConfigSections)
    if (s == name) return true;
  return false;
}

}  // namespace detail

inline EngineConfig config_from_yaml(const YAML::Node& root) {
  EngineConfig c;
  if (!root || root.IsNull()) return c;
  if (!root.IsMap()) throw ConfigError("config: the top level must be a map of sections");
  try {
    detail::check_keys(root, "the top level", "");
    for (const auto& kv : root) {
      const std::string s = kv.first.Scalar();
      if (!detail::section_known(s)) throw ConfigError("config: unknown section '" + s + "'");
      if (!kv.second.IsMap() && !kv.second.IsNull()) throw ConfigError("config: section '" + s + "' must be a map");
    }
    // Every key of the file must be one the schema visits.
    for (const auto& sec : root) {
      const std::string s = sec.first.Scalar();
      if (!sec.second.IsMap()) continue;
      detail::check_keys(sec.second, "section '" + s + "'", s + ".");
      for (const auto& kv : sec.second) {
        const std::string k = kv.first.Scalar();
        bool known = false;
        visit_config(c, [&](const KeyInfo& info, const auto&) { known = known || (s == info.section && k == info.key); });
        if (!known) throw ConfigError("config: unknown key '" + s + "." + k + "'");
      }
    }
    visit_config(c, [&root](const KeyInfo& info, auto& value) {
      const YAML::Node sec = root[info.section];
      if (!sec || !sec.IsMap()) return;
      const YAML::Node v = sec[info.key];
      if (!v) return;
      using T = std::decay_t<decltype(value)>;
      const char* type = std::is_same_v<T, bool> ? "true or false" : std::is_same_v<T, int> ? "an integer" : "a number";
      try {
        if (!v.IsScalar() || !detail::tag_fits<T>(v.Tag())) throw YAML::Exception(YAML::Mark::null_mark(), "type");
        value = v.as<T>();
      } catch (const YAML::Exception&) {
        throw ConfigError("config: '" + info.name() + "' must be " + type + " (got " + detail::describe_value(v) + ")");
      }
    });
  } catch (const YAML::Exception& e) {  // anything else yaml-cpp may throw on a strange node
    throw ConfigError(std::string("config: unusable YAML: ") + e.what());
  }
  if (const std::string err = validate(c); !err.empty()) throw ConfigError("config: " + err);
  return c;
}

/// Largest configuration file read (the shipped one is 6 KB): /dev/zero is an error, not a hang.
inline constexpr std::size_t kMaxConfigBytes = 1 << 20;

/// The text of a configuration file; ConfigError when it cannot be read.
inline std::string read_config_text(const std::string& path) {
  auto fail = [&path](int err) { return ConfigError("config: cannot read '" + path + "': " + std::strerror(err)); };
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw fail(errno);
  struct stat st {};
  if (::fstat(fd, &st) != 0 || S_ISDIR(st.st_mode)) {
    const int err = S_ISDIR(st.st_mode) ? EISDIR : errno;
    ::close(fd);
    throw fail(err);
  }
  std::string text;
  char buf[1 << 14];
  for (;;) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const int err = errno;
      ::close(fd);
      throw fail(err);
    }
    if (n == 0) break;
    text.append(buf, static_cast<std::size_t>(n));
    if (text.size() > kMaxConfigBytes) {
      ::close(fd);
      throw ConfigError("config: '" + path + "' is larger than " + std::to_string(kMaxConfigBytes) + " bytes");
    }
  }
  ::close(fd);
  return text;
}

namespace detail {
/// Sees where each document of a YAML stream starts, nothing else.
struct YamlDocumentStarts : YAML::EventHandler {
  YAML::Mark start;
  void OnDocumentStart(const YAML::Mark& mark) override { start = mark; }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t, const std::string&) override {}
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
  void OnMapEnd() override {}
};

/// The number of documents in `text`, as YAML::LoadAll would return them. yaml-cpp 0.7's LoadAll
/// never ends where a document starts with a stray ',' (",", "[a],"): it returns empty documents
/// from the same place until memory runs out (a fuzz finding). Here a document that starts where
/// the last one did is an error.
inline std::size_t count_yaml_documents(const std::string& text, const std::string& name) {
  std::istringstream in(text);
  YAML::Parser parser(in);
  YamlDocumentStarts starts;
  std::size_t n = 0;
  int last = -1;
  while (parser.HandleNextDocument(starts)) {
    if (starts.start.pos == last) {
      const auto at = static_cast<std::size_t>(last);
      const std::string what = at < text.size() ? "'" + std::string(1, text[at]) + "'" : "the end";
      throw ConfigError("config: '" + name + "' is not valid YAML: " + what + " at line " +
                        std::to_string(starts.start.line + 1) + ", column " + std::to_string(starts.start.column + 1) +
                        " starts no document");
    }
    last = starts.start.pos;
    ++n;
  }
  return n;
}
}  // namespace detail

/// The configuration of the one YAML document in `text` (none: the defaults). `name` names the
/// source in messages.
inline EngineConfig config_from_yaml_text(const std::string& text, const std::string& name) {
  std::size_t docs = 0;
  YAML::Node doc;
  try {
    docs = detail::count_yaml_documents(text, name);
    if (docs == 1) doc = YAML::Load(text);
  } catch (const YAML::DeepRecursion& e) {  // yaml-cpp's depth guard; its message says "bad file"
    throw ConfigError("config: '" + name + "' is not valid YAML: nested too deeply (line " +
                      std::to_string(e.mark.line + 1) + ")");
  } catch (const YAML::Exception& e) {
    throw ConfigError("config: '" + name + "' is not valid YAML: " + e.what());
  }
  if (docs > 1)
    throw ConfigError("config: '" + name + "' holds " + std::to_string(docs) + " YAML documents; a configuration is one");
  return config_from_yaml(doc);
}

inline EngineConfig load_config_yaml(const std::string& path) { return config_from_yaml_text(read_config_text(path), path); }

/// For command-line programs: the configuration at `path` (the defaults when path is empty), or
/// nullopt after printing "program: reason" to err.
inline std::optional<EngineConfig> load_config_or_report(const std::string& path, const char* program, std::ostream& err) {
  if (path.empty()) return EngineConfig{};
  try {
    return load_config_yaml(path);
  } catch (const ConfigError& e) {
    err << program << ": " << e.what() << "\n";
  } catch (const std::exception& e) {
    err << program << ": config: '" << path << "': " << e.what() << "\n";
  }
  return std::nullopt;
}

}  // namespace usv_fusion
