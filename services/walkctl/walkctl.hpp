#pragma once
// walkctl: a command line tool for people and scripts (DESIGN.md, "Processes").

#include <cstdint>
#include <string>

#include <walk_types.h>

namespace walk::walkctl {

/// Parameters of `walkctl walk`; defaults are the canonical walk of DESIGN.md.
struct WalkArgs {
  int steps = 6;
  double step_length = 0.2;     ///< [m]
  double step_width = 0.2;      ///< [m] distance between the feet centres
  double single_support = 0.7;  ///< [s]
  double double_support = 0.1;  ///< [s]
  double start_time = 2.5;      ///< [s] first lift-off
  double end_time = 10.0;       ///< [s] end of the final double support
  std::string first_stance = "right";
};

/// Parameters of `walkctl push`.
struct PushArgs {
  double fraction = 0.0;     ///< of the robot mass
  int dir = 1;               ///< +1: push towards +y, -1: towards -y
  std::string model = "impulse";
  double time = 0.0;         ///< [s] plant time of the impact; <= now means now
  double robot_mass = 58.0;  ///< [kg]
  double drop_height = 0.5;  ///< [m]
  double duration = 0.025;   ///< [s] contact time of the impulse model
};

/// Builds the command; throws std::invalid_argument naming the field, the value and the range.
walk::msg::WalkCommand makeWalkCommand(const WalkArgs& a, std::uint32_t id);
walk::msg::WalkCommand makeStopCommand(std::uint32_t id);
/// mass = fraction * robot_mass, impulse = mass * sqrt(2 g h), direction (0, dir, 0), body trunk.
walk::msg::Perturbation makePerturbation(const PushArgs& a, std::uint32_t id);

}  // namespace walk::walkctl
