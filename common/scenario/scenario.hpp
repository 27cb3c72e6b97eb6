#pragma once
// Scenario files (YAML): one description of a run that every process reads its part of.
//
//   name: canonical-qp-push
//   duration: 10.0                # [s]
//   mpc:   {scheme: qp, T: 0.1, N: 16, rq: 1.0e-6, dt: 0.005, inset: 0.04,
//           acceleration: model}   # CoM acceleration fed back: model (qp default) or measured
//   adaptive: {jerk: 1, centring: 100, footstep: 1.0e5, timing: 1000, hysteresis: 0.02,
//              freeze: 0.08}  # the adaptive scheme's cost weights (lipm::AdaptiveWeights)
//   lipm:  {gravity: 9.81, com_height: 0.8}
//   walk:  {steps: 6, step_length: 0.2, step_width: 0.2, single_support: 0.7,
//           double_support: 0.1, start_time: 2.5, end_time: 10.0,
//           foot_length: 0.24, foot_width: 0.14, first_stance: right}
//   push:  {fraction: 0.33, time: 2.5, direction: +y, model: impulse, drop_height: 0.5,
//           duration: 0.01}       # direction: +y, -y, +x, -x (1 / -1: +y / -y)
//   limits: {lateral_min: 0.12, lateral_max: 0.40, step_forward: 0.30, step_backward: 0.30,
//            single_support_min: 0.3, single_support_max: 1.0, single_support_step: 0.05,
//            double_support: 0.1}  # kinematic limits of footstep and timing adaptation
//   plant: {type: lipm, mode: lockstep, robot_mass: 58.0}
//
// Every key is optional (defaults are the canonical walk of DESIGN.md with the qp scheme and no
// push); unknown keys are errors, so a typo never goes unnoticed.

#include <string>

#include "common/lipm/kinematic_limits.hpp"
#include "common/lipm/simulate.hpp"

namespace walk::scenario {

struct PushSpec {
  lipm::Push push;               ///< fraction, time, direction, drop height
  std::string model = "impulse"; ///< impulse | impactor
  double duration = 0.01;        ///< [s] contact time of the impulse model
};

struct PlantSpec {
  std::string type = "lipm";     ///< lipm (reduced plant) | robot (Simbody)
  std::string mode = "lockstep"; ///< lockstep | realtime
  double robot_mass = 58.0;      ///< [kg] used to turn a push fraction into a mass
  /// robot: walk-wbc's CoP tracking, on | off (README, "CoP tracking": on, preview and adaptive
  /// follow their planned CoP to 0.5 cm RMS but survive smaller pushes; off by default).
  std::string cop_tracking = "off";
};

struct Scenario {
  std::string name = "canonical";
  std::string source;            ///< file it was read from ("" for defaults)
  double duration = 10.0;
  lipm::MpcParams mpc = lipm::MpcParams::defaults(lipm::Scheme::Qp);
  lipm::WalkParams walk;
  PushSpec push;
  PlantSpec plant;
  lipm::KinematicLimits limits;  ///< the walk must keep to them (validate)

  lipm::LipmRunConfig lipmRun() const;
  /// Throws std::invalid_argument naming the field, the value and the allowed range.
  void validate() const;
};

/// Thrown for any problem with a scenario file: message "FILE: field: problem".
struct ScenarioError : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

Scenario loadScenarioFile(const std::string& path);
/// Whether walk-wbc tracks the planned CoP: plant.cop_tracking on, on the robot.
bool copTracking(const PlantSpec& plant);
/// What mpc.acceleration: auto means: the model's CoM acceleration for qp and adaptive on the robot,
/// and for preview there when its CoP is tracked; the measured one otherwise
/// (lipm::MpcParams::model_acceleration). Call it again after changing the scheme or the plant of a
/// loaded scenario.
bool autoModelAcceleration(lipm::Scheme scheme, const PlantSpec& plant);
/// Switches `s` to another scheme and keeps the rest: the new scheme's defaults (T, N, R/Q, ...),
/// but the scenario's model, inset, control period and kinematic limits, and mpc.acceleration
/// resolved as auto for the new scheme. The same scheme leaves `s` as it is.
void switchScheme(Scenario& s, lipm::Scheme scheme);
/// The scenario as YAML that parseScenario reads back to the same values.
std::string toYaml(const Scenario& s);
/// `origin` names the text in messages.
Scenario parseScenario(const std::string& yaml_text, const std::string& origin = "<string>");
/// Scenario with the paper's defaults for a scheme (T, N per scheme).
Scenario defaultScenario(lipm::Scheme scheme);

}  // namespace walk::scenario
