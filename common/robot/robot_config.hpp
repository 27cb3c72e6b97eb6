#pragma once
// Robot semantics beside the URDF (a YAML file): which frames are the soles, ankle sensors,
// trunk and IMU, and the standing start posture. The start posture is defined only there.

#include <map>
#include <string>

namespace walk::robot {

struct FootConfig {
  std::string sole_frame;   ///< frame on the sole plane, at the sole centre, z up
  std::string ankle_frame;  ///< frame at the ankle force/torque sensor
  std::string link;         ///< link whose <collision> box is the sole
};

struct RobotConfig {
  std::string urdf_path;    ///< absolute, or relative to the YAML file as written
  FootConfig left;
  FootConfig right;
  std::string trunk_frame;
  std::string imu_frame;
  std::map<std::string, double> start_posture;  ///< [rad] joint name -> angle; absent joints 0
};

/// Loads the YAML; the URDF path is resolved relative to the YAML's folder. Throws ModelError
/// naming the file and the missing or malformed key.
RobotConfig loadRobotConfig(const std::string& yaml_path);

/// The default robot: sim/models/hrp2like.yaml of this source tree.
std::string defaultRobotConfigPath();

}  // namespace walk::robot
