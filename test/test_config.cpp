// EngineConfig from YAML: the shipped file equals the defaults, keys override, bad input is a named error.
#include <gtest/gtest.h>

#include <string>
#include <type_traits>
#include <vector>

#include "usv_fusion/engine.hpp"
#ifdef USV_FUSION_HAVE_YAML
#include "usv_fusion/engine/config_schema.hpp"
#include "usv_fusion/engine/config_yaml.hpp"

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
    if constexpr (!std::is_same_v<std::decay_t<decltype(v)>, bool>)
      EXPECT_TRUE(k.range.contains(static_cast<double>(v))) << k.name() << " = " << v << " outside " << k.range.to_string();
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
#else
TEST(ConfigYaml, Unavailable) { GTEST_SKIP() << "built without yaml-cpp"; }
#endif
