#include "common/robot/robot_config.hpp"

#include <yaml-cpp/yaml.h>

#include "common/robot/robot_description.hpp"

#ifndef WALK_MODELS_DIR
#error "WALK_MODELS_DIR must be defined by the build"
#endif

namespace walk::robot {
namespace {

std::string need(const YAML::Node& n, const std::string& key, const std::string& file) {
  if (!n[key] || !n[key].IsScalar())
    throw ModelError(file + ": expected a string value for key '" + key + "'");
  return n[key].as<std::string>();
}

FootConfig foot(const YAML::Node& root, const std::string& key, const std::string& file) {
  const YAML::Node n = root[key];
  if (!n || !n.IsMap()) throw ModelError(file + ": expected a map for key '" + key + "'");
  return {need(n, "sole_frame", file), need(n, "ankle_frame", file), need(n, "link", file)};
}

}  // namespace

RobotConfig loadRobotConfig(const std::string& yaml_path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(yaml_path);
  } catch (const std::exception& e) {
    throw ModelError("cannot load robot config '" + yaml_path + "': " + e.what());
  }
  RobotConfig c;
  std::string urdf = need(root, "urdf", yaml_path);
  if (!urdf.empty() && urdf[0] != '/') {
    const auto slash = yaml_path.find_last_of('/');
    if (slash != std::string::npos) urdf = yaml_path.substr(0, slash + 1) + urdf;
  }
  c.urdf_path = urdf;
  c.left = foot(root, "left_foot", yaml_path);
  c.right = foot(root, "right_foot", yaml_path);
  c.trunk_frame = need(root, "trunk_frame", yaml_path);
  c.imu_frame = need(root, "imu_frame", yaml_path);
  const YAML::Node p = root["start_posture"];
  if (!p || !p.IsMap()) throw ModelError(yaml_path + ": expected a map for key 'start_posture'");
  for (const auto& kv : p) {
    try {
      c.start_posture[kv.first.as<std::string>()] = kv.second.as<double>();
    } catch (const std::exception&) {
      throw ModelError(yaml_path + ": start_posture." + kv.first.as<std::string>() +
                       " must be a number [rad]");
    }
  }
  return c;
}

std::string defaultRobotConfigPath() { return std::string(WALK_MODELS_DIR) + "/hrp2like.yaml"; }

}  // namespace walk::robot
