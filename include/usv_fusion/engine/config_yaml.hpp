#pragma once
// Load an EngineConfig from YAML (yaml-cpp; link yaml-cpp to use this header).
// Sections and keys are those of config_schema.hpp; a key missing from the file keeps its default.
// An unknown section or key, a value of the wrong type, or a value outside its range is an error
// naming the key (no surprises).
#include <yaml-cpp/yaml.h>

#include <optional>
#include <ostream>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "usv_fusion/engine/config.hpp"
#include "usv_fusion/engine/config_schema.hpp"
#include "usv_fusion/engine/config_validation.hpp"

namespace usv_fusion {

class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

namespace detail {

inline std::string yaml_key_text(const YAML::Node& k) {
  return k.IsScalar() ? k.Scalar() : std::string("<a non-scalar key>");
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
  for (const auto& kv : root) {
    const std::string s = detail::yaml_key_text(kv.first);
    if (!detail::section_known(s)) throw ConfigError("config: unknown section '" + s + "'");
    if (!kv.second.IsMap() && !kv.second.IsNull()) throw ConfigError("config: section '" + s + "' must be a map");
  }
  // Every key of the file must be one the schema visits.
  for (const auto& sec : root) {
    const std::string s = sec.first.Scalar();
    if (!sec.second.IsMap()) continue;
    for (const auto& kv : sec.second) {
      const std::string k = detail::yaml_key_text(kv.first);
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
    try {
      if (!v.IsScalar()) throw YAML::Exception(YAML::Mark::null_mark(), "not a scalar");
      value = v.as<T>();
    } catch (const YAML::Exception&) {
      const char* type = std::is_same_v<T, bool> ? "true or false" : std::is_same_v<T, int> ? "an integer" : "a number";
      throw ConfigError("config: '" + info.name() + "' must be " + type);
    }
  });
  if (const std::string err = validate(c); !err.empty()) throw ConfigError("config: " + err);
  return c;
}

inline EngineConfig load_config_yaml(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw ConfigError("config: cannot read '" + path + "'");
  } catch (const YAML::ParserException& e) {
    throw ConfigError("config: '" + path + "' is not valid YAML: " + e.what());
  }
  return config_from_yaml(root);
}

/// For command-line programs: the configuration at `path` (the defaults when path is empty), or
/// nullopt after printing "program: reason" to err.
inline std::optional<EngineConfig> load_config_or_report(const std::string& path, const char* program, std::ostream& err) {
  if (path.empty()) return EngineConfig{};
  try {
    return load_config_yaml(path);
  } catch (const ConfigError& e) {
    err << program << ": " << e.what() << "\n";
    return std::nullopt;
  }
}

}  // namespace usv_fusion
