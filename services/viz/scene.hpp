#pragma once
// The 3D scene of a walk as Foxglove's well-known types (idl/foxglove_types.idl): what walk-viz
// publishes on viz/scene and viz/tf. Everything is drawn in the world frame ("world": x forward,
// y left, z up, the origin on the ground between the initial feet), so a viewer needs no
// transform to place it; viz/tf carries world <- each robot body for tools that want the tree.
//
// Entities of every SceneUpdate (always all of them, so a viewer replaces each one in place):
//   robot            a cube per URDF visual box (cylinders, spheres likewise), posed by forward
//                    kinematics of ground truth's base pose and the encoders (empty without a robot)
//   soles            each sole's outline on the ground: dark where it is in contact
//   support_polygon  the convex hull of the soles in contact, outline and fill
//   com              the CoM (ground truth) and its ground projection, joined by a line; the
//                    estimator's CoM smaller
//   cop              measured CoP (estimator), contact-force CoP (ground truth), planned CoP (MPC,
//                    now) and the planned CoP and CoM over the MPC's horizon
//   cop_limits       the current support phase's CoP bounds (the feet) and the MPC's inset bounds
//   footsteps        every planned footstep's sole outline
//   push             an arrow ending at the impact point, 0.05 m per N s of impulse, during the
//                    impact (empty otherwise)
//   status           a text: time, tick, scheme and solver status

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "foxglove_types.h"
#include "common/robot/robot_model.hpp"
#include "walk_types.h"

namespace walk::viz {

/// The latest sample of every topic the scene is drawn from (any may be missing).
struct SceneInputs {
  std::optional<msg::GroundTruth> truth;      ///< required: its time and tick stamp the scene
  std::optional<msg::PlantState> state;       ///< encoders (robot only)
  std::optional<msg::ComState> com;
  std::optional<msg::ComPlan> plan;
  std::optional<msg::FootstepPlan> steps;
  std::optional<msg::Perturbation> push;
  double push_time = 0.0;  ///< [s] plant time of the impact (the request's, or its arrival if "now")
};

struct SceneSettings {
  double inset = 0.04;              ///< [m] the MPC's CoP limits inside the feet
  double contact_height = 0.005;    ///< [m] a sole lower than this is in contact (robot)
  double arrow_per_impulse = 0.05;  ///< [m / (N s)] push arrow length
  double min_push_shown = 0.02;     ///< [s] the arrow stays at least this long (one 50 Hz frame)
};

/// A sole on the ground plane: centre, yaw and size.
struct Sole {
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  double yaw = 0.0;
  double length = 0.24;
  double width = 0.14;
  double height = 0.0;  ///< [m] above the ground
  bool contact = false;
  /// Corners counter-clockwise, world xy.
  std::array<Eigen::Vector2d, 4> corners() const;
};

/// Convex hull of points, counter-clockwise, no collinear points (Andrew's monotone chain).
std::vector<Eigen::Vector2d> convexHull(std::vector<Eigen::Vector2d> points);

/// Where the feet are at time t by the footstep plan alone (the reduced plant): each side at its
/// last touchdown (or its initial position), in contact unless a step of that side is in the air.
std::array<Sole, 2> plannedSoles(const msg::FootstepPlan& plan, double t);

/// Builds the scene. With a robot (the RobotConfig constructor) the links and soles come from
/// forward kinematics; without one (the reduced plant) the soles come from the footstep plan.
/// Not loop code: allocates freely (walk-viz runs at 50 Hz beside the control loop).
class SceneBuilder {
 public:
  explicit SceneBuilder(const SceneSettings& settings);
  SceneBuilder(const SceneSettings& settings, const robot::RobotConfig& robot);
  ~SceneBuilder();
  SceneBuilder(SceneBuilder&&) noexcept;

  bool hasRobot() const { return model_ != nullptr; }
  /// The soles at the inputs' time (index 0 left, 1 right); empty size if neither source is there.
  std::vector<Sole> soles(const SceneInputs& in);
  /// The scene, stamped with `stamp` (wall clock: what the recording's log times use).
  foxglove::SceneUpdate scene(const SceneInputs& in, const foxglove::Time& stamp);
  /// world <- base and world <- every robot body (after scene() or soles() posed the robot).
  foxglove::FrameTransforms transforms(const SceneInputs& in, const foxglove::Time& stamp);

 private:
  foxglove::SceneEntity robotEntity(const SceneInputs& in, const foxglove::Time& stamp) const;
  foxglove::SceneEntity pushEntity(const SceneInputs& in, double t, const foxglove::Time& stamp) const;
  foxglove::SceneEntity statusEntity(const SceneInputs& in, double t, const foxglove::Time& stamp) const;
  bool poseRobot(const SceneInputs& in);

  SceneSettings settings_;
  std::unique_ptr<robot::RobotModel> model_;
  std::vector<int> shape_frames_;   ///< frame of each description().visuals entry
  std::vector<int> body_frames_;    ///< frame of each body's own link
  std::array<int, 2> sole_frames_{{-1, -1}};
  std::array<Eigen::Vector2d, 2> sole_size_;
  std::vector<int> joint_of_state_;  ///< model joint of each PlantState joint (by name)
  Eigen::VectorXd q_, v_;
};

foxglove::Time toTime(double seconds);

}  // namespace walk::viz
