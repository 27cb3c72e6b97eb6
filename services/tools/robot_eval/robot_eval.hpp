#pragma once
// Evaluation of a recorded run on the robot (MCAP of walk-launch): what the reduced-plant
// evaluation cannot see.
//   - the ground-truth CoP against the true support: the convex hull of the soles in contact,
//     placed by the ground-truth base pose and the joint encoders of the same tick;
//   - Fig. 2 of the paper: the LIPM CoP the MPC planned at every tick (the plan's horizon[0]
//     integrated with its jerk, as walk-wbc does) against the CoP of the whole model moving along
//     the controller's reference (the paper's comparison: model error only), and against the
//     ground-truth CoP of the contact forces (model error plus the controller's tracking error);
//   - the estimator's CoM position and velocity against ground truth;
//   - the final foot positions against the footstep plan (the adaptive scheme: as the last
//     plan adapted it).
// Impact windows (a perturbation's time to time + duration + impact_window) are excluded from
// the CoP and estimator figures; so is the first `start_transient` of the run from the Fig. 2
// difference (the contact settling when the servos take the first command). A CoP within
// `edge_tolerance` outside the hull counts as on its edge (the foot rolling on a sole edge).

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "services/tools/recording/recording.hpp"

namespace walk::sim {

struct RobotTick {
  std::uint64_t tick = 0;
  double t = 0;
  bool have_state = false, have_estimate = false, have_plan = false;
  Eigen::Vector3d com = Eigen::Vector3d::Zero(), com_vel = Eigen::Vector3d::Zero();  ///< ground truth
  Eigen::Vector2d cop = Eigen::Vector2d::Zero();                                      ///< ground truth
  Eigen::Vector2d lipm_cop = Eigen::Vector2d::Zero();   ///< planned by the MPC (cart-table)
  Eigen::Vector2d lipm_com = Eigen::Vector2d::Zero();
  bool have_model_cop = false;
  /// CoP of the whole model moving along walk-wbc's reference of this tick (wbc/diagnostics).
  Eigen::Vector2d model_cop = Eigen::Vector2d::Zero();
  /// Cart-table CoP of the same reference's CoM motion (the LIPM evaluated on what the model does).
  Eigen::Vector2d model_lipm_cop = Eigen::Vector2d::Zero();
  /// walk-wbc's dynamics filter: the whole model's CoP the uncorrected motion has (= model_cop
  /// when the filter is off).
  Eigen::Vector2d model_cop_uncorrected = Eigen::Vector2d::Zero();
  Eigen::Vector3d est_com = Eigen::Vector3d::Zero(), est_vel = Eigen::Vector3d::Zero();
  Eigen::Vector2d est_cop = Eigen::Vector2d::Zero();
  Eigen::Vector2d bound_min = Eigen::Vector2d::Zero(), bound_max = Eigen::Vector2d::Zero();  ///< plan's box
  double support_margin = 0;   ///< [m] signed distance of the CoP inside the hull of the soles in contact
  int feet_in_contact = 0;
  double fz[2] = {0, 0};        ///< [N] ground reaction per foot from the ankle sensors
  double truth_fz[2] = {0, 0};  ///< [N] ground truth: the normal force on each sole
  int est_stance = -1;          ///< the estimator's stance (0 left, 1 right, 2 both; -1 none)
  bool in_impact = false;
  bool fall = false;
  double tilt = 0;
};

struct RobotEvaluation {
  std::vector<RobotTick> ticks;
  double min_support_margin = 1e9;      ///< outside impacts
  std::uint64_t ticks_outside_support = 0;
  double max_cop_vs_lipm = 0;           ///< [m] max |CoP_truth - CoP_lipm| (per axis max), outside impacts
  double max_cop_vs_lipm_time = 0;
  double rms_cop_vs_lipm = 0;
  /// The same, also excluding the swing-foot touchdowns (touchdown - 20 ms to touchdown + 60 ms).
  double max_cop_vs_lipm_between_touchdowns = 0;
  double max_cop_vs_lipm_between_touchdowns_time = 0;
  /// The paper's Fig. 2: max |CoP_whole - CoP_(1)| (per axis max) on one motion, walk-wbc's
  /// reference (the MPC's CoM plan, the feet's splines, an upright trunk): the CoP of the whole
  /// model against the approximation (1) on that motion's CoM; outside impacts and the start
  /// transient. max_cop_vs_lipm above is what the robot did (contact forces against the plan).
  double max_model_cop_vs_lipm = 0;
  double max_model_cop_vs_lipm_time = 0;
  /// The same per axis: y is the lateral position the paper's Figs. 1 and 2 draw, and its "always
  /// less than 2 cm" is said of those figures; x, sagittal, has the swing leg's forward swing.
  double max_model_cop_vs_lipm_x = 0, max_model_cop_vs_lipm_x_time = 0;
  double max_model_cop_vs_lipm_y = 0, max_model_cop_vs_lipm_y_time = 0;
  /// The same per axis outside the swing feet's touchdowns (touchdown - 20 ms to + 60 ms): a
  /// foot landed on contact (walk-wbc --land-on-contact) stops at once, and that tick's
  /// reference acceleration (the impact's) spikes the whole model's CoP.
  double max_model_cop_vs_lipm_between_touchdowns_x = 0, max_model_cop_vs_lipm_between_touchdowns_y = 0;
  double rms_model_cop_vs_lipm = 0;
  /// The same difference for the uncorrected motion (the dynamics filter's "without"), per axis.
  double max_uncorrected_cop_vs_lipm_x = 0, max_uncorrected_cop_vs_lipm_y = 0;
  std::uint64_t model_cop_ticks = 0;   ///< ticks compared
  double rms_com_position = 0;          ///< [m] estimator vs ground truth, outside impacts
  double rms_com_velocity = 0;          ///< [m/s]
  double max_com_position = 0;
  double max_com_velocity = 0;
  bool fell = false;
  double max_tilt_deg = 0;
  double min_com_height = 1e9;
  int steps_planned = 0, steps_done = 0;  ///< a step is done when that foot ends within 3 cm of its last target
  Eigen::Vector3d final_feet[2] = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  Eigen::Vector3d planned_feet[2] = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  double final_com_speed = 0;  ///< [m/s] horizontal CoM speed at the last tick
  /// Touchdown detection: for each ground-truth touchdown (a sole's normal force rises above
  /// `kTouchdownForce` after 20 ms off the ground, at most `kLiftoffForce`), the estimator's first
  /// tick with that foot in contact
  /// (from 20 ms before to 100 ms after; none: missed), and the delay.
  struct Touchdown {
    int foot = 0;
    double truth = 0, detected = -1, delay = 0;
  };
  static constexpr double kTouchdownForce = 10.0;  ///< [N] (2% of the weight: the sole carries load)
  static constexpr double kLiftoffForce = 1.0;     ///< [N]
  std::vector<Touchdown> touchdowns;
  int touchdowns_missed = 0;
  double max_touchdown_delay = 0;     ///< [s] |detected - truth|, over the touchdowns detected
  /// DESIGN.md's survival on the robot: no fall flag, tilt < 20 deg, CoM z > 0.6 m, the CoP
  /// inside the true support at every tick outside impacts, every planned step done (a walk cut
  /// short instead: at rest at the end, final_com_speed < 0.05 m/s).
  bool survived = false;
  std::string reason;  ///< why not
  /// The recording ends inside a record or before its footer (a killed recorder): it is judged
  /// up to its last complete record and does not survive (the rest of the run was not seen).
  bool truncated = false;
  std::string truncation;  ///< the reader's reason, with the file offset
  std::string toJson() const;
};

/// Reads the MCAP; throws std::runtime_error when the file cannot be read, is not MCAP or has no
/// ground truth (the message names the file).
/// `robot_config` "" = the default robot. The LIPM CoP of a tick comes from the last plan at most
/// 0.1 s old (none after the MPC stopped). `cut_short`: the walk was stopped on purpose (the MPC
/// died and the controller brought the robot to rest): the planned steps are not required.
RobotEvaluation evaluateRobotRecording(const std::string& mcap_path, const std::string& robot_config = "",
                                       double impact_window = 0.05, double start_transient = 0.05,
                                       double edge_tolerance = 5e-4, bool cut_short = false);
/// The same on a recording already read (services/tools/recording): every file of the run.
RobotEvaluation evaluateRobot(const recording::Recording& rec, const std::string& robot_config = "",
                              double impact_window = 0.05, double start_transient = 0.05, double edge_tolerance = 5e-4,
                              bool cut_short = false);

/// Fig. 2: CoM thick, CoPs thin (ground truth and the MPC's LIPM CoP), the plan's bounds dashed;
/// lateral and sagittal.
void plotFig2(const RobotEvaluation& e, const std::string& png, const std::string& title);

/// One row per tick.
void writeCsv(const RobotEvaluation& e, const std::string& path);

}  // namespace walk::sim
