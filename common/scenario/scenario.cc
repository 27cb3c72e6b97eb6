#include "common/scenario/scenario.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

namespace walk::scenario {

namespace {

[[noreturn]] void fail(const std::string& origin, const std::string& field, const std::string& what) {
  throw ScenarioError(origin + ": " + field + ": " + what);
}

void checkKeys(const YAML::Node& n, const std::string& origin, const std::string& section,
               const std::set<std::string>& allowed) {
  if (!n.IsMap()) fail(origin, section, "expected a mapping");
  for (const auto& kv : n) {
    if (!kv.first.IsScalar()) {
      fail(origin, section.empty() ? "(top level)" : section,
           "expected plain key names, got a " + std::string(kv.first.IsMap() ? "mapping" : kv.first.IsSequence() ? "sequence" : "null") +
               " as a key");
    }
    const std::string key = kv.first.as<std::string>();
    if (!allowed.count(key)) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      fail(origin, section.empty() ? key : section + "." + key, "unknown key (allowed: " + list + ")");
    }
  }
}

template <typename T>
void read(const YAML::Node& n, const char* key, T& out, const std::string& origin, const std::string& section) {
  const YAML::Node v = n[key];
  if (!v) return;
  try {
    out = v.as<T>();
  } catch (const YAML::Exception&) {
    std::ostringstream os;
    os << "cannot read '" << YAML::Dump(v) << "' as " << (std::is_same_v<T, std::string> ? "a string"
                                                             : std::is_integral_v<T> ? "an integer" : "a number");
    fail(origin, section + "." + key, os.str());
  }
}

}  // namespace

lipm::LipmRunConfig Scenario::lipmRun() const {
  lipm::LipmRunConfig c;
  c.mpc = mpc;
  c.mpc.limits = limits;
  c.walk = walk;
  c.push = push.push;
  c.duration = duration;
  return c;
}

// The longest run a scenario may ask for [s]: two hours (deploy/soak.sh runs up to an hour).
constexpr double kMaxDuration = 7200.0;

void Scenario::validate() const {
  if (!std::isfinite(duration) || duration <= 0.0 || duration > kMaxDuration)
    throw std::invalid_argument("duration = " + std::to_string(duration) + " s out of range (0, " +
                                std::to_string(static_cast<int>(kMaxDuration)) + "] s");
  mpc.validate();
  walk.validate();
  push.push.validate();
  limits.checkWalk(walk);
  if (push.model != "impulse" && push.model != "impactor")
    throw std::invalid_argument("push.model = '" + push.model + "': expected impulse or impactor");
  if (!std::isfinite(push.duration) || push.duration < 1e-3 || push.duration > 0.2)
    throw std::invalid_argument("push.duration = " + std::to_string(push.duration) + " s out of range [0.001, 0.2] s");
  if (plant.type != "lipm" && plant.type != "robot")
    throw std::invalid_argument("plant.type = '" + plant.type + "': expected lipm or robot");
  if (plant.mode != "lockstep" && plant.mode != "realtime")
    throw std::invalid_argument("plant.mode = '" + plant.mode + "': expected lockstep or realtime");
  if (!std::isfinite(plant.robot_mass) || plant.robot_mass <= 1.0 || plant.robot_mass > 1000.0)
    throw std::invalid_argument("plant.robot_mass = " + std::to_string(plant.robot_mass) + " kg out of range (1, 1000]");
  if (plant.cop_tracking != "on" && plant.cop_tracking != "off")
    throw std::invalid_argument("plant.cop_tracking = '" + plant.cop_tracking + "': expected on or off");
}

Scenario defaultScenario(lipm::Scheme scheme) {
  Scenario s;
  s.mpc = lipm::MpcParams::defaults(scheme);
  s.name = std::string("canonical-") + lipm::to_string(scheme);
  return s;
}

Scenario parseScenario(const std::string& text, const std::string& origin) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    fail(origin, "(syntax)", std::string("YAML error at line ") + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  Scenario s;
  s.source = origin;
  if (!root || root.IsNull()) return s;
  checkKeys(root, origin, "", {"name", "duration", "mpc", "adaptive", "lipm", "walk", "push", "plant", "limits"});
  read(root, "name", s.name, origin, "");
  read(root, "duration", s.duration, origin, "");
  std::string acceleration = "auto";
  if (const auto m = root["mpc"]) {
    checkKeys(m, origin, "mpc", {"scheme", "T", "N", "rq", "dt", "inset", "midpoints", "acceleration"});
    std::string scheme = lipm::to_string(s.mpc.scheme);
    read(m, "scheme", scheme, origin, "mpc");
    try {
      s.mpc = lipm::MpcParams::defaults(lipm::parseScheme(scheme));
    } catch (const std::invalid_argument& e) {
      fail(origin, "mpc.scheme", e.what());
    }
    read(m, "T", s.mpc.T, origin, "mpc");
    read(m, "N", s.mpc.N, origin, "mpc");
    read(m, "rq", s.mpc.r_over_q, origin, "mpc");
    read(m, "dt", s.mpc.control_period, origin, "mpc");
    read(m, "inset", s.mpc.inset, origin, "mpc");
    read(m, "midpoints", s.mpc.midpoint_constraints, origin, "mpc");
    read(m, "acceleration", acceleration, origin, "mpc");
    if (acceleration != "model" && acceleration != "measured" && acceleration != "auto")
      fail(origin, "mpc.acceleration", "'" + acceleration + "': expected auto, measured or model");
  }
  if (const auto a = root["adaptive"]) {
    // The adaptive scheme's cost weights (lipm::AdaptiveWeights); after mpc, which resets them.
    auto& w = s.mpc.adaptive;
    const std::pair<const char*, double*> keys[] = {{"jerk", &w.jerk},       {"centring", &w.centring},
                                                    {"footstep", &w.footstep}, {"timing", &w.timing},
                                                    {"hysteresis", &w.hysteresis}, {"freeze", &w.freeze}};
    std::set<std::string> names;
    for (const auto& [key, v] : keys) names.insert(key);
    checkKeys(a, origin, "adaptive", names);
    for (const auto& [key, v] : keys) {
      read(a, key, *v, origin, "adaptive");
      if (!(*v >= 0.0) || !std::isfinite(*v)) fail(origin, std::string("adaptive.") + key, "must be finite and >= 0");
    }
  }
  if (const auto l = root["lipm"]) {
    checkKeys(l, origin, "lipm", {"gravity", "com_height"});
    read(l, "gravity", s.mpc.lipm.gravity, origin, "lipm");
    read(l, "com_height", s.mpc.lipm.com_height, origin, "lipm");
  }
  if (const auto w = root["walk"]) {
    checkKeys(w, origin, "walk",
              {"steps", "step_length", "step_width", "single_support", "double_support", "start_time", "end_time",
               "foot_length", "foot_width", "first_stance"});
    read(w, "steps", s.walk.steps, origin, "walk");
    read(w, "step_length", s.walk.step_length, origin, "walk");
    read(w, "step_width", s.walk.step_width, origin, "walk");
    read(w, "single_support", s.walk.single_support, origin, "walk");
    read(w, "double_support", s.walk.double_support, origin, "walk");
    read(w, "start_time", s.walk.start_time, origin, "walk");
    read(w, "end_time", s.walk.end_time, origin, "walk");
    read(w, "foot_length", s.walk.foot_length, origin, "walk");
    read(w, "foot_width", s.walk.foot_width, origin, "walk");
    std::string first = "right";
    read(w, "first_stance", first, origin, "walk");
    if (first == "right") s.walk.first_stance = lipm::Stance::Right;
    else if (first == "left") s.walk.first_stance = lipm::Stance::Left;
    else fail(origin, "walk.first_stance", "'" + first + "': expected left or right");
  }
  if (const auto p = root["push"]) {
    checkKeys(p, origin, "push", {"fraction", "time", "direction", "model", "drop_height", "duration"});
    read(p, "fraction", s.push.push.fraction, origin, "push");
    read(p, "time", s.push.push.time, origin, "push");
    if (p["direction"]) {
      std::string name;
      read(p, "direction", name, origin, "push");
      try {
        s.push.push.setDirection(name);
      } catch (const std::invalid_argument& e) {
        fail(origin, "push.direction", e.what());
      }
    }
    read(p, "model", s.push.model, origin, "push");
    read(p, "drop_height", s.push.push.drop_height, origin, "push");
    read(p, "duration", s.push.duration, origin, "push");
  }
  if (const auto l = root["limits"]) {
    checkKeys(l, origin, "limits",
              {"lateral_min", "lateral_max", "step_forward", "step_backward", "single_support_min",
               "single_support_max", "single_support_step", "double_support"});
    auto& k = s.limits;
    read(l, "lateral_min", k.lateral_min, origin, "limits");
    read(l, "lateral_max", k.lateral_max, origin, "limits");
    read(l, "step_forward", k.step_forward, origin, "limits");
    read(l, "step_backward", k.step_backward, origin, "limits");
    read(l, "single_support_min", k.single_support_min, origin, "limits");
    read(l, "single_support_max", k.single_support_max, origin, "limits");
    read(l, "single_support_step", k.single_support_step, origin, "limits");
    read(l, "double_support", k.double_support, origin, "limits");
  }
  s.mpc.limits = s.limits;  // the adaptive scheme keeps to them
  if (const auto p = root["plant"]) {
    checkKeys(p, origin, "plant", {"type", "mode", "robot_mass", "cop_tracking"});
    read(p, "type", s.plant.type, origin, "plant");
    read(p, "mode", s.plant.mode, origin, "plant");
    read(p, "robot_mass", s.plant.robot_mass, origin, "plant");
    read(p, "cop_tracking", s.plant.cop_tracking, origin, "plant");
  }
  try {
    s.validate();
  } catch (const ScenarioError&) {
    throw;
  } catch (const std::invalid_argument& e) {
    throw ScenarioError(origin + ": " + e.what());
  }
  s.mpc.model_acceleration =
      acceleration == "model" || (acceleration == "auto" && autoModelAcceleration(s.mpc.scheme, s.plant));
  return s;
}

bool copTracking(const PlantSpec& plant) { return plant.type == "robot" && plant.cop_tracking == "on"; }

bool autoModelAcceleration(lipm::Scheme scheme, const PlantSpec& plant) {
  // Preview on the robot: with the measured acceleration its plan restarts at the measured CoP
  // every control period, a sawtooth that a tracked CoP chases; untracked, that feedback is what
  // holds the robot (README, "CoP tracking").
  if (plant.type != "robot") return false;
  return scheme == lipm::Scheme::Qp || scheme == lipm::Scheme::Adaptive ||
         (scheme == lipm::Scheme::Preview && copTracking(plant));
}

void switchScheme(Scenario& s, lipm::Scheme scheme) {
  if (scheme == s.mpc.scheme) return;
  const lipm::MpcParams keep = s.mpc;
  s.mpc = lipm::MpcParams::defaults(scheme);
  s.mpc.lipm = keep.lipm;
  s.mpc.inset = keep.inset;
  s.mpc.control_period = keep.control_period;
  s.mpc.limits = keep.limits;
  s.mpc.model_acceleration = autoModelAcceleration(scheme, s.plant);
}

std::string toYaml(const Scenario& s) {
  std::ostringstream o;
  o.precision(17);
  o << "name: " << s.name << "\n";
  o << "duration: " << s.duration << "\n";
  o << "mpc: {scheme: " << lipm::to_string(s.mpc.scheme) << ", T: " << s.mpc.T << ", N: " << s.mpc.N
    << ", rq: " << s.mpc.r_over_q << ", dt: " << s.mpc.control_period << ", inset: " << s.mpc.inset
    << ", midpoints: " << (s.mpc.midpoint_constraints ? "true" : "false")
    << ", acceleration: " << (s.mpc.model_acceleration ? "model" : "measured") << "}\n";
  const auto& aw = s.mpc.adaptive;
  o << "adaptive: {jerk: " << aw.jerk << ", centring: " << aw.centring << ", footstep: " << aw.footstep
    << ", timing: " << aw.timing << ", hysteresis: " << aw.hysteresis << ", freeze: " << aw.freeze << "}\n";
  o << "lipm: {gravity: " << s.mpc.lipm.gravity << ", com_height: " << s.mpc.lipm.com_height << "}\n";
  const auto& w = s.walk;
  o << "walk: {steps: " << w.steps << ", step_length: " << w.step_length << ", step_width: " << w.step_width
    << ", single_support: " << w.single_support << ", double_support: " << w.double_support
    << ", start_time: " << w.start_time << ", end_time: " << w.end_time << ", foot_length: " << w.foot_length
    << ", foot_width: " << w.foot_width << ", first_stance: " << (w.first_stance == lipm::Stance::Left ? "left" : "right")
    << "}\n";
  o << "push: {fraction: " << s.push.push.fraction << ", time: " << s.push.push.time
    << ", direction: " << s.push.push.directionName() << ", model: " << s.push.model
    << ", drop_height: " << s.push.push.drop_height << ", duration: " << s.push.duration << "}\n";
  const auto& k = s.limits;
  o << "limits: {lateral_min: " << k.lateral_min << ", lateral_max: " << k.lateral_max
    << ", step_forward: " << k.step_forward << ", step_backward: " << k.step_backward
    << ", single_support_min: " << k.single_support_min << ", single_support_max: " << k.single_support_max
    << ", single_support_step: " << k.single_support_step << ", double_support: " << k.double_support << "}\n";
  o << "plant: {type: " << s.plant.type << ", mode: " << s.plant.mode << ", cop_tracking: " << s.plant.cop_tracking
    << ", robot_mass: " << s.plant.robot_mass
    << "}\n";
  return o.str();
}

Scenario loadScenarioFile(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw ScenarioError(path + ": cannot open scenario file");
  std::stringstream ss;
  ss << f.rdbuf();
  return parseScenario(ss.str(), path);
}

}  // namespace walk::scenario
