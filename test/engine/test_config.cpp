// EngineConfig from YAML: the shipped file equals the defaults, keys override, bad input is a named error.
#include <gtest/gtest.h>

#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

#include "usv_fusion/engine.hpp"
#ifdef USV_FUSION_HAVE_YAML
#include "usv_fusion/engine/config/schema.hpp"
#include "usv_fusion/engine/config/yaml.hpp"

using namespace usv_fusion;

TEST(ConfigYaml, ShippedFileListsEveryKeyWithItsDefault) {
  const std::string path = std::string(USV_FUSION_SOURCE_DIR) + "/config/usv_fusion.yaml";
  const EngineConfig c = load_config_yaml(path);
  EngineConfig d;
  const YAML::Node file = YAML::LoadFile(path);
  std::size_t keys = 0;
  // Walk the schema over the defaults and the loaded file in step: same values, every key present.
  std::vector<std::string> values_loaded, values_default;
  visit_config(c, [&](const KeyInfo& k, const auto& v) {
    values_loaded.push_back(k.name() + "=" + std::to_string(v));
    EXPECT_TRUE(file[k.section] && file[k.section][k.key]) << k.name() << " is missing from " << path;
    ++keys;
  });
  visit_config(d, [&](const KeyInfo& k, const auto& v) { values_default.push_back(k.name() + "=" + std::to_string(v)); });
  EXPECT_EQ(values_loaded, values_default);
  std::size_t in_file = 0;
  for (const auto& sec : file) in_file += sec.second.size();
  EXPECT_EQ(in_file, keys) << "the file has keys the schema does not know";
  EXPECT_TRUE(validate(c).empty());
}

TEST(ConfigSchema, EveryDefaultIsInsideItsRange) {
  EngineConfig d;
  visit_config(d, [](const KeyInfo& k, const auto& v) {
    if constexpr (!std::is_same_v<std::decay_t<decltype(v)>, bool>) {
      EXPECT_TRUE(k.range.contains(static_cast<double>(v))) << k.name() << " = " << v << " outside " << k.range.to_string();
    }
  });
  EXPECT_EQ(validate(d), "");
}

TEST(ConfigSchema, OutOfRangeValuesAreNamedWithTheirRange) {
  EngineConfig c;
  c.timing.max_predict_step_s = 1e-9;  // would take 1e10 steps per second of prediction
  EXPECT_EQ(validate(c), "timing.max_predict_step_s = 1e-09 is outside [0.001, 1]");
  c = EngineConfig{};
  c.gps.max_hdop = -1.0;
  EXPECT_EQ(validate(c), "gps.max_hdop = -1 is outside (0, 100]");
  c = EngineConfig{};
  c.compass.magnetic_variation_deg = 1e300;
  EXPECT_NE(validate(c).find("compass.magnetic_variation_deg"), std::string::npos);
  c = EngineConfig{};
  c.imu.timeout_s = std::nan("");
  EXPECT_NE(validate(c).find("imu.timeout_s = nan"), std::string::npos);
  EXPECT_THROW(config_from_yaml(YAML::Load("timing: {max_predict_step_s: 1e-300}")), ConfigError);
  c = EngineConfig{};
  c.imu.batch_s = 0.6;
  EXPECT_EQ(validate(c), "imu.batch_s = 0.6 is outside [0, 0.5]");
  c.imu.batch_s = 0.3;  // in range, but a batch longer than the IMU's timeout would outlive the reading
  c.imu.timeout_s = 0.25;
  EXPECT_EQ(validate(c), "imu.batch_s must be below imu.timeout_s");
  c.imu.batch_s = 0.0;  // one predict per sample
  EXPECT_EQ(validate(c), "");
}

TEST(ConfigYaml, KeysOverrideDefaults) {
  const EngineConfig c = config_from_yaml(YAML::Load(
      "datum: {use_configured: true, lat_deg: 50.8, lon_deg: -1.3}\ngps: {std_m_at_hdop1: 3.0, use_velocity: false}\n"
      "compass: {magnetic_variation_deg: -1.2}\n"));
  EXPECT_TRUE(c.datum.use_configured);
  EXPECT_DOUBLE_EQ(c.datum.lat_deg, 50.8);
  EXPECT_DOUBLE_EQ(c.gps.std_m_at_hdop1, 3.0);
  EXPECT_FALSE(c.gps.use_velocity);
  EXPECT_DOUBLE_EQ(c.compass.magnetic_variation_deg, -1.2);
  EXPECT_DOUBLE_EQ(c.compass.std_deg, EngineConfig{}.compass.std_deg);
}

TEST(ConfigYaml, ErrorsNameTheProblem) {
  auto message = [](const std::string& text) {
    try {
      config_from_yaml(YAML::Load(text));
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message("gps: {std_m: 2}").find("gps.std_m"), std::string::npos);
  EXPECT_NE(message("gpss: {}").find("gpss"), std::string::npos);
  EXPECT_NE(message("gps: {min_sats: many}").find("gps.min_sats"), std::string::npos);
  EXPECT_NE(message("gps: 3").find("gps"), std::string::npos);
  EXPECT_THROW(load_config_yaml("/nonexistent/usv.yaml"), ConfigError);
}
// Issue 10, items 4, 5 and 12: everything a file can do wrong is a ConfigError naming it, never
// another exception (which was an abort in every program) and never silently ignored.
namespace {
std::string text_error(const std::string& text) {
  try {
    config_from_yaml_text(text, "test.yaml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "no error";
}
std::string file_error(const std::string& path) {
  try {
    load_config_yaml(path);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "no error";
}
}  // namespace

TEST(ConfigYaml, KeysThatAreNotPlainNamesAreNamedErrors) {
  EXPECT_EQ(text_error("? [a, b]\n: 1\n"), "config: the top level has a key that is not a plain name (a sequence)");
  EXPECT_EQ(text_error("? {a: 1}\n: 1\n"), "config: the top level has a key that is not a plain name (a map)");
  EXPECT_EQ(text_error("gps:\n  ? [a, b]\n  : 1\n"),
            "config: section 'gps' has a key that is not a plain name (a sequence)");
  EXPECT_EQ(text_error("gps: {? [a, b] : 1}\n"), "config: section 'gps' has a key that is not a plain name (a sequence)");
  EXPECT_EQ(text_error(": 1\n"), "config: the top level has a key that is not a plain name (empty)");
}

TEST(ConfigYaml, SectionsAndKeysGivenTwiceAreErrors) {
  EXPECT_EQ(text_error("gps: {min_sats: 4}\ngps: {min_sats: 12}\n"), "config: 'gps' appears twice");
  EXPECT_EQ(text_error("gps: {min_sats: 4, min_sats: 12}\n"), "config: 'gps.min_sats' appears twice");
  EXPECT_EQ(text_error("gps: {min_sats: 4}\ngps:\n"), "config: 'gps' appears twice");
}

TEST(ConfigYaml, OneDocumentOnly) {
  EXPECT_EQ(text_error("gps: {min_sats: 4}\n---\ngps: {min_sats: 12}\n"),
            "config: 'test.yaml' holds 2 YAML documents; a configuration is one");
  EXPECT_EQ(text_error("---\ngps: {min_sats: 5}\n...\n"), "no error");
  EXPECT_EQ(config_from_yaml_text("---\ngps: {min_sats: 5}\n", "t").gps.min_sats, 5);
  // Nothing, or only comments: the defaults.
  EXPECT_EQ(config_from_yaml_text("", "t").gps.min_sats, EngineConfig{}.gps.min_sats);
  EXPECT_EQ(config_from_yaml_text("# nothing\n", "t").gps.min_sats, EngineConfig{}.gps.min_sats);
}

TEST(ConfigYaml, TypesFollowTheYamlTags) {
  EXPECT_EQ(text_error("gps: {min_sats: !!str 4}"), "config: 'gps.min_sats' must be an integer (got '4' tagged !!str)");
  EXPECT_EQ(text_error("gps: {min_sats: \"4\"}"), "config: 'gps.min_sats' must be an integer (got the quoted string '4')");
  EXPECT_EQ(text_error("gps: {max_hdop: '10'}"), "config: 'gps.max_hdop' must be a number (got the quoted string '10')");
  EXPECT_EQ(text_error("gps: {use_velocity: !!str true}"),
            "config: 'gps.use_velocity' must be true or false (got 'true' tagged !!str)");
  EXPECT_EQ(text_error("gps: {min_sats: 4.5}"), "config: 'gps.min_sats' must be an integer (got '4.5')");
  EXPECT_EQ(text_error("gps: {min_sats: 99999999999}"), "config: 'gps.min_sats' must be an integer (got '99999999999')");
  EXPECT_EQ(text_error("gps: {min_sats: [4]}"), "config: 'gps.min_sats' must be an integer (got a sequence)");
  EXPECT_EQ(text_error("gps: {min_sats: }"), "config: 'gps.min_sats' must be an integer (got nothing)");
  const std::string long_value = text_error("gps: {min_sats: " + std::string(100, '7') + "x}");
  EXPECT_NE(long_value.find(std::string(40, '7') + "...')"), std::string::npos) << long_value;
  EXPECT_LT(long_value.size(), 120u) << "the value is cut short";
  // The tags of the value's own type are fine.
  EXPECT_EQ(config_from_yaml_text("gps: {min_sats: !!int 6, max_hdop: !!float 4, use_velocity: !!bool false}", "t").gps.min_sats,
            6);
  EXPECT_DOUBLE_EQ(config_from_yaml_text("gps: {max_hdop: !!int 4}", "t").gps.max_hdop, 4.0);
}

TEST(ConfigYaml, NonFiniteAndOutOfRangeValuesNameTheKeyAndTheRange) {
  EXPECT_EQ(text_error("imu: {accel_psd: .nan}"), "config: imu.accel_psd = nan is outside (0, 1000]");
  EXPECT_EQ(text_error("timing: {max_gap_s: .inf}"), "config: timing.max_gap_s = inf is outside (0, 86400]");
  EXPECT_EQ(text_error("imu: {max_accel_mps2: -1}"), "config: imu.max_accel_mps2 = -1 is outside (0, 10000]");
  EXPECT_EQ(text_error("timing: {max_predict_step_s: 1e-300}"),
            "config: timing.max_predict_step_s = 1e-300 is outside [0.001, 1]");
  EXPECT_EQ(text_error("compass: {magnetic_variation_deg: 1e300}"),
            "config: compass.magnetic_variation_deg = 1e+300 is outside [-180, 180]");
}

TEST(ConfigYaml, PathsThatCannotBeReadAreNamedErrors) {
  const std::string dir = std::string(USV_FUSION_TEST_DATA_DIR);
  EXPECT_EQ(file_error(dir), "config: cannot read '" + dir + "': Is a directory");
  EXPECT_EQ(file_error("/nonexistent/usv.yaml"), "config: cannot read '/nonexistent/usv.yaml': No such file or directory");
  EXPECT_EQ(file_error("/dev/zero"), "config: '/dev/zero' is larger than 1048576 bytes");
  EXPECT_NE(file_error(dir + "/bad_input/config/deep_nesting.yaml").find("is not valid YAML: nested too deeply"),
            std::string::npos);
  EXPECT_NE(file_error(dir + "/bad_input/config/not_yaml.yaml").find("is not valid YAML: yaml-cpp: error at line 3"),
            std::string::npos);
  std::ostringstream err;
  EXPECT_FALSE(load_config_or_report(dir, "prog", err));
  EXPECT_EQ(err.str(), "prog: config: cannot read '" + dir + "': Is a directory\n");
}
#else
TEST(ConfigYaml, Unavailable) { GTEST_SKIP() << "built without yaml-cpp"; }
#endif
