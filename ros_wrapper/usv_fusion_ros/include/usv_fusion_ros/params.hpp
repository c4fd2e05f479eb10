#pragma once
// The node's parameters. Two kinds, both in the node's private namespace:
//   - the library's configuration, key for key through its schema (engine/config/schema.hpp):
//     ~<section>/<key> is the YAML file's <section>: <key>:, e.g. ~gps/std_m_at_hdop1, with the
//     schema's type, default and range. `rosparam load config/usv_fusion.yaml ~` therefore
//     configures the node exactly as the file configures the daemon and fuse_log;
//   - the front end's own settings (frames, rate, conventions): NodeParams, top-level scalars such
//     as ~publish_tf.
// A parameter that is neither, a value of the wrong type or outside its range is an error naming it.
#include <ros/node_handle.h>
#include <ros/param.h>
#include <xmlrpcpp/XmlRpcValue.h>

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <optional>
#include <set>
#include <string>
#include <type_traits>

#include <usv_fusion/engine/config/engine_config.hpp>
#include <usv_fusion/engine/config/schema.hpp>
#include <usv_fusion/engine/config/validation.hpp>
#include <usv_fusion/engine/config/yaml.hpp>

#include "usv_fusion_ros/conversions.hpp"

namespace usv_fusion_ros {

using usv_fusion::ConfigError;

struct NodeParams {
  Frames frames;                        // ~odom_frame (odom), ~base_frame (base_link)
  std::string map_frame = "map";        // ~map_frame
  std::string utm_frame = "utm";        // ~utm_frame
  bool publish_tf = true;               // ~publish_tf: odom -> base_link
  bool publish_map_tf = false;          // ~publish_map_tf: map -> odom, identity (the pose is already geo-referenced)
  bool publish_utm_tf = false;          // ~publish_utm_tf: utm -> map at the ENU origin (REP-105)
  double frequency = 50.0;              // ~frequency [Hz]: odometry, tf and fix/filtered
  double diagnostics_period_s = 1.0;    // ~diagnostic_period [s] (diagnostic_updater's name)
  HeadingConvention heading = HeadingConvention::enu;  // ~heading_convention: "enu" or "compass"
  bool use_nmea_sentence = false;       // ~use_nmea_sentence: subscribe to nmea_sentence (std_msgs/String)
  bool nmea_lenient_checksum = false;   // ~nmea_lenient_checksum: accept sentences without '*hh'
};

/// The node's own top-level parameter names (everything else at the top level is an error).
inline const std::set<std::string>& node_param_names() {
  static const std::set<std::string> k = {
      "odom_frame", "base_frame", "map_frame", "utm_frame", "publish_tf", "publish_map_tf", "publish_utm_tf",
      "frequency", "diagnostic_period", "diagnostics_period", "heading_convention", "use_nmea_sentence", "nmea_lenient_checksum",
      "datum_latitude", "datum_longitude"};
  return k;
}

inline std::string strip_slash(std::string frame) {
  while (!frame.empty() && frame.front() == '/') frame.erase(frame.begin());
  return frame;
}

namespace detail {

inline bool is_number(const XmlRpc::XmlRpcValue& v) {
  return v.getType() == XmlRpc::XmlRpcValue::TypeDouble || v.getType() == XmlRpc::XmlRpcValue::TypeInt;
}
inline double number(XmlRpc::XmlRpcValue& v) {
  return v.getType() == XmlRpc::XmlRpcValue::TypeInt ? static_cast<double>(static_cast<int>(v)) : static_cast<double>(v);
}

/// rosparam reads YAML 1.1, in which "1e-3" (no dot) is a string, not a float; yaml-cpp, which the
/// daemon and fuse_log use, reads it as the number. The same file must configure all three, so a
/// string that is entirely one finite number is taken as that number.
inline bool number_in_string(XmlRpc::XmlRpcValue& v, double& out) {
  if (v.getType() != XmlRpc::XmlRpcValue::TypeString) return false;
  const std::string& s = static_cast<std::string&>(v);
  if (s.empty()) return false;
  char* end = nullptr;
  const double d = std::strtod(s.c_str(), &end);
  if (end != s.c_str() + s.size() || !std::isfinite(d)) return false;
  out = d;
  return true;
}

/// One parameter into `out`, keeping `out` when absent; a wrong type throws, naming "~name".
template <class T> void read(XmlRpc::XmlRpcValue& v, const std::string& name, T& out) {
  if constexpr (std::is_same_v<T, bool>) {
    if (v.getType() != XmlRpc::XmlRpcValue::TypeBoolean) throw ConfigError("parameter '~" + name + "' must be true or false");
    out = static_cast<bool>(v);
  } else if constexpr (std::is_same_v<T, int>) {
    if (v.getType() != XmlRpc::XmlRpcValue::TypeInt) throw ConfigError("parameter '~" + name + "' must be an integer");
    out = static_cast<int>(v);
  } else if constexpr (std::is_same_v<T, double>) {
    if (number_in_string(v, out)) return;
    if (!is_number(v)) throw ConfigError("parameter '~" + name + "' must be a number");
    out = number(v);
  } else {
    if (v.getType() != XmlRpc::XmlRpcValue::TypeString) throw ConfigError("parameter '~" + name + "' must be a string");
    out = static_cast<std::string>(v);
  }
}

inline bool schema_has(const std::string& section, const std::string& key) {
  bool known = false;
  usv_fusion::EngineConfig c;
  usv_fusion::visit_config(c, [&](const usv_fusion::KeyInfo& k, const auto&) {
    known = known || (section == k.section && (key.empty() || key == k.key));
  });
  return known;
}

/// A robot_localization key (ekf_localization_node, navsat_transform_node) pasted into this
/// node's parameters: what to use instead; empty when `key` is not one of them.
inline std::string robot_localization_hint(const std::string& key) {
  static const std::pair<const char*, const char*> k[] = {
      {"two_d_mode", "the filter is always planar: remove it"},
      {"base_link_frame", "use ~base_frame"},
      {"world_frame", "use ~odom_frame (the pose is published in it; ~publish_map_tf adds map -> odom)"},
      {"sensor_timeout", "use ~gps/timeout_s, ~compass/timeout_s and ~imu/timeout_s"},
      {"print_diagnostics", "diagnostics are always published: use ~diagnostic_period for their period"},
      {"transform_time_offset", "no equivalent: remove it"},
      {"transform_timeout", "no equivalent: remove it"},
      {"publish_acceleration", "no equivalent: remove it"},
      {"debug", "no equivalent: remove it"},
      {"debug_out_file", "no equivalent: remove it"},
      {"process_noise_covariance", "the noise model is the library's: ~imu/..., ~gps/..., ~compass/..."},
      {"initial_estimate_covariance", "the noise model is the library's: ~imu/..., ~gps/..., ~compass/..."},
      {"magnetic_declination_radians", "use ~compass/magnetic_variation_deg (degrees)"},
      {"yaw_offset", "use ~heading_convention ('enu' or 'compass')"},
      {"zero_altitude", "the filter is planar: remove it"},
      {"broadcast_utm_transform", "use ~publish_utm_tf"},
      {"broadcast_cartesian_transform", "use ~publish_utm_tf"},
      {"broadcast_utm_transform_as_parent_frame", "use ~publish_utm_tf (utm is the parent, as REP-105)"},
      {"publish_filtered_gps", "fix/filtered is always published: remove it"},
      {"use_odometry_yaw", "remap the heading topic to your heading source"},
      {"wait_for_datum", "use ~datum_latitude and ~datum_longitude, or datum: [lat, lon, yaw]"},
      {"delay", "no equivalent: remove it"},
  };
  for (const auto& [name, hint] : k)
    if (key == name) return hint;
  // imu0, odom0, pose0, twist0 and their _config, _queue_size, ... keys
  for (const char* input : {"imu", "odom", "pose", "twist"}) {
    const std::size_t n = std::char_traits<char>::length(input);
    if (key.size() > n && key.compare(0, n, input) == 0 && std::isdigit(static_cast<unsigned char>(key[n])))
      return "remap this node's topics (fix, vel, heading, imu/data) to your drivers' instead";
  }
  return "";
}

inline ConfigError unknown_parameter(const std::string& key, const std::string& why = "") {
  const std::string hint = robot_localization_hint(key);
  if (!hint.empty()) return ConfigError("unknown parameter '~" + key + "': robot_localization's, not this node's; " + hint);
  return ConfigError("unknown parameter '~" + key + "'" + why);
}

/// robot_localization's datum: [lat, lon, yaw]. The yaw is the robot's heading at the datum,
/// which this node measures itself (its frames' x axis is East): it must be a number, unused.
inline void read_datum_list(XmlRpc::XmlRpcValue& v, double& lat, double& lon) {
  const char* form = "~datum must be a section (use_configured, lat_deg, lon_deg, alt_m) or a list [lat, lon] or [lat, lon, yaw]";
  if (v.size() != 2 && v.size() != 3) throw ConfigError(form);
  double d[3] = {0, 0, 0};
  for (int i = 0; i < v.size(); ++i) {
    if (!number_in_string(v[i], d[i])) {
      if (!is_number(v[i])) throw ConfigError(form);
      d[i] = number(v[i]);
    }
    if (!std::isfinite(d[i])) throw ConfigError(form);
  }
  lat = d[0];
  lon = d[1];
}

}  // namespace detail

/// The node's private namespace (as the parameter server holds it) -> the library's configuration
/// and the node's settings. Throws ConfigError naming the first bad parameter.
inline void load_params(XmlRpc::XmlRpcValue all, usv_fusion::EngineConfig& engine, NodeParams& node) {
  engine = usv_fusion::EngineConfig{};
  node = NodeParams{};
  if (all.getType() != XmlRpc::XmlRpcValue::TypeStruct) all = XmlRpc::XmlRpcValue();  // no parameters at all
  // Names first: a typo is an error, not a silent default.
  if (all.getType() == XmlRpc::XmlRpcValue::TypeStruct) {
    for (auto& kv : all) {
      if (kv.first == "datum" && kv.second.getType() == XmlRpc::XmlRpcValue::TypeArray) continue;  // below
      if (kv.second.getType() == XmlRpc::XmlRpcValue::TypeStruct) {
        if (!detail::schema_has(kv.first, ""))
          throw detail::unknown_parameter(kv.first, " (not a section of the library's configuration)");
        for (auto& k : kv.second)
          if (!detail::schema_has(kv.first, k.first)) throw ConfigError("unknown parameter '~" + kv.first + "/" + k.first + "'");
      } else if (!node_param_names().count(kv.first)) {
        throw detail::unknown_parameter(kv.first);
      }
    }
  }
  auto has = [&](const std::string& k) { return all.getType() == XmlRpc::XmlRpcValue::TypeStruct && all.hasMember(k); };

  const bool datum_list = has("datum") && all["datum"].getType() == XmlRpc::XmlRpcValue::TypeArray;
  // The library's keys, through its schema.
  usv_fusion::visit_config(engine, [&](const usv_fusion::KeyInfo& k, auto& value) {
    if (!has(k.section) || all[k.section].getType() != XmlRpc::XmlRpcValue::TypeStruct || !all[k.section].hasMember(k.key)) return;
    detail::read(all[k.section][k.key], std::string(k.section) + "/" + k.key, value);
  });
  // ~datum_latitude/~datum_longitude, when set, override the datum section (its alt_m stays): the
  // ENU origin is then there instead of at the first confirmed fix.
  if (has("datum_latitude") != has("datum_longitude"))
    throw ConfigError("set both ~datum_latitude and ~datum_longitude, or neither");
  if (has("datum_latitude")) {
    engine.datum.use_configured = true;
    detail::read(all["datum_latitude"], "datum_latitude", engine.datum.lat_deg);
    detail::read(all["datum_longitude"], "datum_longitude", engine.datum.lon_deg);
  }
  if (datum_list) {
    if (has("datum_latitude")) throw ConfigError("set ~datum as a list or ~datum_latitude/~datum_longitude, not both");
    engine.datum.use_configured = true;
    detail::read_datum_list(all["datum"], engine.datum.lat_deg, engine.datum.lon_deg);
  }
  if (const std::string err = usv_fusion::validate(engine); !err.empty())
    throw ConfigError("parameter " + err + " (as ~section/key)");

  // The node's own settings.
  auto get = [&](const char* key, auto& out) {
    if (has(key)) detail::read(all[key], key, out);
  };
  get("odom_frame", node.frames.odom);
  get("base_frame", node.frames.base);
  get("map_frame", node.map_frame);
  get("utm_frame", node.utm_frame);
  node.frames.odom = strip_slash(node.frames.odom);
  node.frames.base = strip_slash(node.frames.base);
  node.map_frame = strip_slash(node.map_frame);
  node.utm_frame = strip_slash(node.utm_frame);
  if (node.frames.odom.empty() || node.frames.base.empty() || node.frames.odom == node.frames.base)
    throw ConfigError("~odom_frame and ~base_frame must be two different, non-empty frame names");
  get("publish_tf", node.publish_tf);
  get("publish_map_tf", node.publish_map_tf);
  get("publish_utm_tf", node.publish_utm_tf);
  get("use_nmea_sentence", node.use_nmea_sentence);
  get("nmea_lenient_checksum", node.nmea_lenient_checksum);
  get("frequency", node.frequency);
  if (!(std::isfinite(node.frequency) && node.frequency > 0.0 && node.frequency <= 1000.0))
    throw ConfigError("~frequency must be in (0, 1000] Hz");
  // diagnostic_updater's ~diagnostic_period; ~diagnostics_period is the name this node used first.
  if (has("diagnostic_period") && has("diagnostics_period"))
    throw ConfigError("set ~diagnostic_period only (~diagnostics_period is its old name)");
  get("diagnostics_period", node.diagnostics_period_s);
  get("diagnostic_period", node.diagnostics_period_s);
  if (!(std::isfinite(node.diagnostics_period_s) && node.diagnostics_period_s > 0.0))
    throw ConfigError("~diagnostic_period must be positive");
  std::string conv = "enu";
  get("heading_convention", conv);
  if (conv == "enu") node.heading = HeadingConvention::enu;
  else if (conv == "compass") node.heading = HeadingConvention::compass;
  else throw ConfigError("~heading_convention must be 'enu' (REP-103) or 'compass' (nmea_navsat_driver), not '" + conv + "'");
}

/// Reads the private namespace from the parameter server.
inline void load_params(const ros::NodeHandle& pnh, usv_fusion::EngineConfig& engine, NodeParams& node) {
  XmlRpc::XmlRpcValue all;
  ros::param::get(pnh.getNamespace(), all);
  load_params(all, engine, node);
}

/// Writes every key of the configuration in force back as ~section/key, so that `rosparam get ~`
/// shows the values the node runs with, defaults included.
inline void publish_config(const ros::NodeHandle& pnh, const usv_fusion::EngineConfig& engine) {
  usv_fusion::visit_config(engine, [&](const usv_fusion::KeyInfo& k, const auto& value) {
    pnh.setParam(std::string(k.section) + "/" + k.key, value);
  });
}

}  // namespace usv_fusion_ros
