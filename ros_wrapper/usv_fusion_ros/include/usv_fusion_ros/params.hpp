#pragma once
// The node's parameters. Two kinds, both in the node's private namespace:
//   - the library's configuration, key for key: ~<section>/<key> is the YAML file's
//     <section>: <key>: (config/usv_fusion.yaml), e.g. ~gps/std_m_at_hdop1. They are read by the
//     library's own loader (config_from_yaml), so the keys, defaults, types and the "unknown key
//     is an error" rule are the library's;
//   - the front end's own settings (frames, rates, conventions): NodeParams below, top-level
//     scalars such as ~publish_tf.
// A parameter that is neither is an error naming it.
#include <ros/node_handle.h>
#include <ros/param.h>
#include <xmlrpcpp/XmlRpcValue.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>

#include <usv_fusion/config.hpp>
#include <usv_fusion/config_yaml.hpp>

#include "usv_fusion_ros/conversions.hpp"

namespace usv_fusion_ros {

struct NodeParams {
  Frames frames;                        // ~odom_frame (odom), ~base_frame (base_link)
  std::string map_frame = "map";        // ~map_frame
  std::string utm_frame = "utm";        // ~utm_frame
  bool publish_tf = true;               // ~publish_tf: odom -> base_link
  bool publish_map_tf = false;          // ~publish_map_tf: map -> odom, identity (the pose is already geo-referenced)
  bool publish_utm_tf = false;          // ~publish_utm_tf: utm -> map at the ENU origin (REP-105)
  double frequency = 50.0;              // ~frequency [Hz]: odometry, tf and fix/filtered
  double diagnostics_period_s = 1.0;    // ~diagnostics_period
  HeadingConvention heading = HeadingConvention::enu;  // ~heading_convention: "enu" or "compass"
  bool use_nmea_sentence = false;       // ~use_nmea_sentence: subscribe to nmea_sentence (std_msgs/String)
  bool nmea_lenient_checksum = false;   // ~nmea_lenient_checksum: accept sentences without '*hh'
};

/// The node's own top-level parameter names (everything else at the top level is an error).
inline const std::set<std::string>& node_param_names() {
  static const std::set<std::string> k = {
      "odom_frame", "base_frame", "map_frame", "utm_frame", "publish_tf", "publish_map_tf", "publish_utm_tf",
      "frequency", "diagnostics_period", "heading_convention", "use_nmea_sentence", "nmea_lenient_checksum",
      "datum_latitude", "datum_longitude"};
  return k;
}

inline std::string strip_slash(std::string frame) {
  while (!frame.empty() && frame.front() == '/') frame.erase(frame.begin());
  return frame;
}

/// XmlRpc (what the parameter server holds) -> YAML (what the library's loader reads). Scalars keep
/// their type: an int where the library wants a double is fine, a string or bool is a type error.
inline YAML::Node to_yaml(XmlRpc::XmlRpcValue& v) {
  switch (v.getType()) {
    case XmlRpc::XmlRpcValue::TypeBoolean: return YAML::Node(static_cast<bool>(v));
    case XmlRpc::XmlRpcValue::TypeInt: return YAML::Node(static_cast<int>(v));
    case XmlRpc::XmlRpcValue::TypeDouble: return YAML::Node(static_cast<double>(v));
    case XmlRpc::XmlRpcValue::TypeString: return YAML::Node(static_cast<std::string>(v));
    case XmlRpc::XmlRpcValue::TypeArray: {
      YAML::Node n(YAML::NodeType::Sequence);
      for (int i = 0; i < v.size(); ++i) n.push_back(to_yaml(v[i]));
      return n;
    }
    case XmlRpc::XmlRpcValue::TypeStruct: {
      YAML::Node n(YAML::NodeType::Map);
      for (auto& kv : v) n[kv.first] = to_yaml(kv.second);
      return n;
    }
    default: return YAML::Node();
  }
}

inline double as_number(XmlRpc::XmlRpcValue& v, const std::string& name) {
  if (v.getType() == XmlRpc::XmlRpcValue::TypeDouble) return static_cast<double>(v);
  if (v.getType() == XmlRpc::XmlRpcValue::TypeInt) return static_cast<int>(v);
  throw usv_fusion::ConfigError("parameter '~" + name + "' must be a number");
}

/// Every parameter of the node's private namespace, split into the library's configuration and
/// the node's own settings. Throws usv_fusion::ConfigError naming the first bad parameter.
inline void load_params(const ros::NodeHandle& pnh, usv_fusion::EngineConfig& engine, NodeParams& node) {
  XmlRpc::XmlRpcValue all;
  YAML::Node sections(YAML::NodeType::Map);
  std::optional<double> datum_lat, datum_lon;
  if (ros::param::get(pnh.getNamespace(), all) && all.getType() == XmlRpc::XmlRpcValue::TypeStruct) {
    for (auto& kv : all) {
      if (kv.second.getType() == XmlRpc::XmlRpcValue::TypeStruct) {
        sections[kv.first] = to_yaml(kv.second);  // a library section; the loader checks its name
      } else if (!node_param_names().count(kv.first)) {
        throw usv_fusion::ConfigError("unknown parameter '~" + kv.first + "'");
      } else if (kv.first == "datum_latitude") {
        datum_lat = as_number(kv.second, kv.first);
      } else if (kv.first == "datum_longitude") {
        datum_lon = as_number(kv.second, kv.first);
      }
    }
  }
  // ~datum_latitude/~datum_longitude, when set, override the datum section (its alt_m stays): the
  // ENU origin is then there instead of at the first good fix.
  if (datum_lat.has_value() != datum_lon.has_value())
    throw usv_fusion::ConfigError("set both ~datum_latitude and ~datum_longitude, or neither");
  if (datum_lat) {
    YAML::Node d = static_cast<const YAML::Node&>(sections)["datum"] ? sections["datum"] : YAML::Node(YAML::NodeType::Map);
    d["use_configured"] = true;
    d["lat_deg"] = *datum_lat;
    d["lon_deg"] = *datum_lon;
    sections["datum"] = d;
  }
  engine = usv_fusion::config_from_yaml(sections);

  auto get_string = [&](const char* key, std::string& out) {
    if (!pnh.hasParam(key)) return;
    if (!pnh.getParam(key, out)) throw usv_fusion::ConfigError(std::string("parameter '~") + key + "' must be a string");
  };
  auto get_bool = [&](const char* key, bool& out) {
    if (!pnh.hasParam(key)) return;
    if (!pnh.getParam(key, out)) throw usv_fusion::ConfigError(std::string("parameter '~") + key + "' must be true or false");
  };
  auto get_double = [&](const char* key, double& out) {
    if (!pnh.hasParam(key)) return;
    XmlRpc::XmlRpcValue v;
    pnh.getParam(key, v);
    out = as_number(v, key);
  };
  get_string("odom_frame", node.frames.odom);
  get_string("base_frame", node.frames.base);
  get_string("map_frame", node.map_frame);
  get_string("utm_frame", node.utm_frame);
  node.frames.odom = strip_slash(node.frames.odom);
  node.frames.base = strip_slash(node.frames.base);
  node.map_frame = strip_slash(node.map_frame);
  node.utm_frame = strip_slash(node.utm_frame);
  if (node.frames.odom.empty() || node.frames.base.empty() || node.frames.odom == node.frames.base)
    throw usv_fusion::ConfigError("~odom_frame and ~base_frame must be two different, non-empty frame names");
  get_bool("publish_tf", node.publish_tf);
  get_bool("publish_map_tf", node.publish_map_tf);
  get_bool("publish_utm_tf", node.publish_utm_tf);
  get_bool("use_nmea_sentence", node.use_nmea_sentence);
  get_bool("nmea_lenient_checksum", node.nmea_lenient_checksum);
  get_double("frequency", node.frequency);
  if (!(std::isfinite(node.frequency) && node.frequency > 0.0 && node.frequency <= 1000.0))
    throw usv_fusion::ConfigError("~frequency must be in (0, 1000] Hz");
  get_double("diagnostics_period", node.diagnostics_period_s);
  if (!(std::isfinite(node.diagnostics_period_s) && node.diagnostics_period_s > 0.0))
    throw usv_fusion::ConfigError("~diagnostics_period must be positive");
  std::string conv = "enu";
  get_string("heading_convention", conv);
  if (conv == "enu") node.heading = HeadingConvention::enu;
  else if (conv == "compass") node.heading = HeadingConvention::compass;
  else throw usv_fusion::ConfigError("~heading_convention must be 'enu' (REP-103) or 'compass' (nmea_navsat_driver), not '" + conv + "'");
}

}  // namespace usv_fusion_ros
