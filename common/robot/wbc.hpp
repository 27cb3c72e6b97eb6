#pragma once
// Whole-body controller: differential inverse kinematics with the floating base for the CoM,
// both feet (6D) and the trunk orientation, integrated into joint references, plus inverse
// dynamics feed-forward with the contact wrenches m (g + CoM acceleration) distributed over the
// stance feet. The references drive the plant's joint servos.
//
// The IK integrates its own reference configuration (it starts from the measured one at
// reset()); balance comes from the CoM reference (the MPC), not from this controller, unless
// the optional stabilizer is on; trackCop (CoP tracking) makes the contact CoP follow a desired one.
// Setup-only: constructor, reset, setPlan. Loop: step, trackCop (about 70-170 us per tick on this machine;
// work buffers are sized at construction: nothing is allocated outside Simbody, whose kinematics
// and dynamics allocate internally, 321 times a step: robot_no_alloc_test, README "Tests").

#include <vector>

#include <Eigen/Dense>
#include <Eigen/Geometry>

#include <memory>

#include "common/lipm/plant_period.hpp"
#include "common/robot/cop_tracking.hpp"
#include "common/robot/dynamics_filter.hpp"
#include "common/robot/robot_config.hpp"
#include "common/robot/robot_model.hpp"

namespace walk::robot {

enum class Side { Left = 0, Right = 1 };

/// One planned step: the foot `side` lifts off at `liftoff_time`, lands flat at `position`
/// (sole centre on the ground, world) with `yaw` at `touchdown_time` [s].
struct Footstep {
  Side side = Side::Left;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  double yaw = 0.0;
  double liftoff_time = 0.0;
  double touchdown_time = 0.0;
};

struct FootstepPlan {
  std::vector<Footstep> steps;  ///< in time order; steps of one foot must not overlap
};

/// CoM reference [m, m/s, m/s^2], world.
struct ComReference {
  Eigen::Vector3d position = Eigen::Vector3d(0, 0, 0.8);
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
  Eigen::Vector3d acceleration = Eigen::Vector3d::Zero();
};

struct WbcSettings {
  double dt = kPlantPeriod;      ///< [s] control period (one plant tick)
  double com_gain = 100.0;       ///< [1/s] IK CoM error gain
  double foot_gain = 100.0;      ///< [1/s] IK foot pose error gain
  double trunk_gain = 100.0;     ///< [1/s] IK trunk orientation error gain
  double damping = 1e-8;         ///< damped least squares regularization
  double swing_height = 0.05;    ///< [m] swing foot clearance
  double gravity = 9.81;         ///< [m/s^2]
  /// Contact wrenches of the feed-forward inverse dynamics: false, the ones the reference needs
  /// (the cart-table ZMP's total force split over the feet in contact); true, the ones the ankle
  /// sensors measure (feedForwardWithMeasuredWrenches after step).
  bool measured_wrenches = false;
  /// Optional CoM stabilizer: adds stabilizer_gain * (reference - measured) to the CoM
  /// reference (x, y). Off by default; the MPC does balance.
  bool stabilizer = false;
  double stabilizer_gain = 1.0;
  double stabilizer_filter_time = 0.02;  ///< [s] first-order low-pass on the measured CoM
  /// CoP tracking (trackCop after step): gains of the ankle admittance and foot force-difference
  /// control that make the contact CoP follow a desired CoP.
  CopTrackingSettings cop;
  /// Dynamics filter (DynamicsFilter): the planned motion is evaluated `preview` ahead by a
  /// second controller (the lookahead, WbcInput::lookahead_com) and the whole model's CoP error
  /// there corrects the CoM reference.
  DynamicsFilterSettings dynamics_filter;
};

/// Measured state for one tick (RobotModel conventions for the base).
struct WbcInput {
  double time = 0.0;       ///< [s]
  Eigen::VectorXd q;       ///< nq: base pose from the estimator, joints from the encoders
  Eigen::VectorXd v;       ///< nv
  ComReference com;
  Eigen::Vector3d measured_com = Eigen::Vector3d::Zero();  ///< used by the stabilizer only
  /// Dynamics filter only: a plan is followed (the filter evaluates the planned motion ahead);
  /// otherwise it takes a zero error.
  bool lookahead_valid = false;
};

struct WbcOutput {
  std::vector<double> q_ref;   ///< [rad]
  std::vector<double> qd_ref;  ///< [rad/s]
  std::vector<double> tau_ff;  ///< [N m]
  int stance = 2;              ///< 0 left, 1 right, 2 double support
  Eigen::Vector3d zmp = Eigen::Vector3d::Zero();  ///< ZMP used for the wrench distribution
  /// CoP of the whole model moving along the reference (q, v and the acceleration of this tick):
  /// the paper's Fig. 2 "CoP evaluated with the whole dynamical model" (RobotModel::wholeBodyCop).
  Eigen::Vector3d model_cop = Eigen::Vector3d::Zero();
  /// The approximation (1) on the same motion's CoM (its difference from model_cop is Fig. 2's);
  /// with the dynamics filter, on that CoM less the filter's correction: the cart-table CoP of
  /// the plan, which the whole model's CoP should meet.
  Eigen::Vector3d model_lipm_cop = Eigen::Vector3d::Zero();
  /// Dynamics filter: the whole model's CoP the uncorrected motion has at this tick, as the
  /// lookahead evaluated it `preview` earlier (model_lipm_cop + that error); without a lookahead
  /// (the adaptive scheme) model_cop less the correction's cart-table CoP; model_cop otherwise.
  Eigen::Vector3d model_cop_uncorrected = Eigen::Vector3d::Zero();
  ComCorrection com_correction;  ///< the dynamics filter's CoM correction at this tick (zero when off)
  long model_cop_undefined = 0;  ///< ticks whose reference needed no upward force (model_cop kept)
  double ik_error = 0.0;       ///< norm of the task error of the reference configuration
};

/// Foot pose and velocity targets from a plan (flat feet, swing clearance).
struct FootTarget {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
  Eigen::Vector3d acceleration = Eigen::Vector3d::Zero();
  double yaw = 0.0;
  double yaw_rate = 0.0;
  double yaw_acceleration = 0.0;
  bool in_contact = true;
};

/// A quintic on [t0, t0 + T] from a position, velocity and acceleration at t0 to another at the
/// end; held at its end state after. Loop-safe.
struct Quintic {
  double t0 = 0.0, T = 1.0;
  double c[6] = {0, 0, 0, 0, 0, 0};  ///< in tau = (t - t0) / T
  static Quintic between(double t0, double t1, double p0, double v0, double a0, double p1, double v1, double a1);
  void at(double t, double& p, double& v, double& a) const;
};

/// A swing re-planned in flight (WholeBodyController::replan): x, y and yaw by quintics from the
/// reference's position, velocity and acceleration at the re-plan to the new foothold at rest at
/// the new touchdown; the height as on the plan's swing, z0 + sigma(s) (z1 - z0) + h b(s) (the
/// lift-off's and the foothold's heights, sigma the swing's smoothstep, h b the bump), on a
/// re-timed phase s(t), a quintic from the phase's value, rate and acceleration at the re-plan to
/// s = 1 at the new touchdown (sigma', sigma'', b' and b'' vanish at s = 1, so the foot lands at
/// rest). Continuous in position, velocity and acceleration at the re-plan.
struct SwingReplan {
  bool active = false;
  double t0 = 0.0, t1 = 0.0;    ///< [s] re-plan and new touchdown
  Quintic x, y, yaw, phase;
  double height = 0.0;
  double z0 = 0.0, z1 = 0.0;    ///< [m] the sole's height at lift-off and at the foothold
  /// A landing's settle (WholeBodyController::landOnContact): the foot is on the ground from t0;
  /// x, y, yaw and the height `z` come to rest by quintics from their state at t0 by t1.
  bool settle = false;
  Quintic z;
  FootTarget at(double t) const;
};

/// Target of one foot at time t: on the ground at its last landing (or `initial`), or on the
/// swing arc of the step in progress (quintic in x, y, yaw; z rises by `height` s^3 (1-s)^3 64).
FootTarget footTarget(const FootstepPlan& plan, Side side, const Eigen::Vector3d& initial,
                      double initial_yaw, double t, double height);

class WholeBodyController {
 public:
  WholeBodyController(const RobotConfig& config, const WbcSettings& settings = WbcSettings());

  /// Starts the reference configuration at the measured q (nq); feet targets start there.
  void reset(const Eigen::VectorXd& q);
  void setPlan(const FootstepPlan& plan);
  /// Loop-safe once the plan has the same step count (no allocation): the footstep plan as
  /// changed in flight at time t (the adaptive scheme: `plan` has the same steps in the same
  /// order, sides unchanged; footholds and times moved). A foot in the air at t whose step moved
  /// is re-targeted (SwingReplan), keeping its lift-off; within `cutoff` of its touchdown it
  /// keeps the step it is on, and a touchdown is never moved closer than `cutoff` to t. Steps not
  /// yet lifted are taken as they are. Returns false (plan unchanged) if the plan does not match
  /// the one in force (count or sides) or the dynamics filter's lookahead is on (it follows a
  /// fixed plan).
  bool replan(const FootstepPlan& plan, double t, double cutoff = 0.03);
  /// Loop-safe. A sensed touchdown: a foot the plan has in the air at t, past half of its swing,
  /// whose vertical load [N] (its ankle sensor's `ankle_fz[side]`, world z as in plant/state,
  /// plus the foot's weight) exceeds `threshold`, lands now where its target is (its step's touchdown time becomes t, its
  /// foothold the target's position, height included, and yaw): the swing ends on the ground
  /// that stopped it, instead of pressing on towards the planned foothold until the planned
  /// time (which lifts the robot off its stance foot: the hops of an early touchdown). With
  /// `settle` and `settle_z` 0 the target stops there at once, as the ground stopped the foot (a
  /// step in the reference's velocity: the whole model's CoP of the reference spikes at that
  /// tick). Otherwise it comes to rest from its position, velocity and acceleration at t by
  /// quintics, x, y and yaw within `settle` seconds (some v settle / 2 further), the height within
  /// `settle_z`, where the step lands (README, "The fourth scheme on the robot": what each does to
  /// survival and the CoP). Returns whether a foot landed. Not with the dynamics filter's
  /// lookahead (a fixed plan).
  bool landOnContact(const double ankle_fz[2], double t, double threshold, double settle = 0.0,
                     double settle_z = 0.0);
  const FootstepPlan& plan() const { return plan_; }
  const SwingReplan& swingReplan(Side side) const { return replan_[static_cast<int>(side)]; }
  /// One control tick. Throws std::invalid_argument on wrong input sizes (setup mistake).
  const WbcOutput& step(const WbcInput& input);
  /// After step: the feed-forward torques again, with the contact wrenches the ankle sensors
  /// measure (force and torque about the sensor, world axes, as in plant/state). Each foot's
  /// ground reaction is its sensor's plus the foot's weight (a static foot); a foot carrying
  /// less than 1% of the weight carries none. Loop-safe.
  const WbcOutput& feedForwardWithMeasuredWrenches(const Eigen::Vector3d force[2], const Eigen::Vector3d torque[2]);
  /// After step: the servo references of this tick with the CoP tracking's foot offsets (see
  /// CopTracking) mapped onto the leg joints, q_ref += J_leg^-1 [rotation; lift] (qd_ref stays
  /// the IK's: the offsets' rates are the CoP error times a gain, and the servos' damping on them
  /// would feed the error through at once: unstable with the 1 ms delay), J_leg the 6 x 6 block of the sole Jacobian over that leg's joints at the
  /// reference configuration. `desired_cop` [m, world]: where the contact CoP should be (the MPC's
  /// planned CoP); force/torque: the ankle sensors' wrenches as for feedForwardWithMeasuredWrenches;
  /// imu_orientation: the IMU's (world <- IMU), for the swing foot in single support: its pose
  /// relative to the trunk is turned back by the trunk's measured rotation from the reference,
  /// about the stance sole, so that it follows its path in the world.
  /// `engaged` false (no plan to follow): the offsets leak back to zero (CopTracking::update).
  /// Advances the tracking's state by one tick: call once per tick. Loop-safe.
  const WbcOutput& trackCop(const Eigen::Vector2d& desired_cop, const Eigen::Vector3d force[2],
                            const Eigen::Vector3d torque[2], const Eigen::Quaterniond& imu_orientation,
                            bool engaged = true);
  const CopTrackingOutput& copTracking() const { return cop_tracking_.output(); }
  /// The CoP tracking's CoM offset, handed over to the caller's CoM reference (CopTracking::takeComOffset).
  Eigen::Vector2d takeComOffset() { return cop_tracking_.takeComOffset(); }
  /// The dynamics filter (nullptr when off) and its lookahead controller.
  const DynamicsFilter* dynamicsFilter() const { return filter_.get(); }
  const WholeBodyController* lookahead() const { return lookahead_.get(); }

  const RobotModel& model() const { return model_; }
  const WbcOutput& output() const { return out_; }
  const Eigen::VectorXd& referenceConfiguration() const { return q_ik_; }
  const WbcSettings& settings() const { return settings_; }
  FootTarget target(Side side, double t) const;
  /// The CoP reference of the footstep plan at t (x, y) [m]: the stance sole's centre in single
  /// support; in double support moving linearly from the support before to the support after
  /// (the middle of the feet when standing before the first and after the last step, the
  /// transfers there taking `transfer` and `final_transfer` seconds).
  Eigen::Vector2d plannedCop(double t, double transfer, double final_transfer) const;
  /// Dynamics filter: the nominal CoM of the footstep plan (empty when the filter is off).
  const NominalCom& nominalCom() const { return nominal_; }

  /// What step() changes, to undo a step computed ahead of its input (walk-wbc's pipeline).
  struct Snapshot {
    Eigen::VectorXd q_ik, v_ik, v_prev;
    Eigen::Vector3d com_filtered = Eigen::Vector3d::Zero();
    bool first = true;
    std::unique_ptr<Snapshot> lookahead;  // the dynamics filter's lookahead controller
    DynamicsFilter::State filter;
    bool has_filter = false;
  };
  /// Loop-safe once `s` has been sized by a first save (no allocation).
  void save(Snapshot& s) const;
  void restore(const Snapshot& s);

 private:
  RobotModel model_;
  WbcSettings settings_;
  FootstepPlan plan_;
  int left_sole_ = 0, right_sole_ = 0, trunk_ = 0;
  int ankle_[2] = {0, 0};
  double foot_mass_[2] = {0.0, 0.0};
  Eigen::Vector3d ankle_to_foot_com_[2];  // foot body's CoM in the ankle frame
  Eigen::Vector3d initial_[2];
  double initial_yaw_[2] = {0.0, 0.0};
  Eigen::VectorXd q_ik_, v_ik_, v_prev_, vd_, tau_, rhs_, ik_dual_, zero_v_;
  Eigen::MatrixXd jac_, jjt_;
  Eigen::Matrix<double, 3, Eigen::Dynamic> jcom_;
  Eigen::Matrix<double, 6, Eigen::Dynamic> jframe_;
  Eigen::LDLT<Eigen::MatrixXd> ldlt_;
  std::vector<FrameWrench> wrenches_;
  WbcOutput out_;
  Eigen::Vector3d com_filtered_ = Eigen::Vector3d::Zero();
  bool first_ = true;
  CopTracking cop_tracking_;
  int leg_joints_[2][6] = {{0}};                 // joint indices of each leg (sole Jacobian columns 6 + j)
  std::vector<double> ik_q_ref_, ik_qd_ref_;     // this tick's references from the IK alone
  Eigen::Matrix<double, 6, 6> leg_jacobian_;
  bool in_contact_[2] = {true, true};            // the plan's contacts at the last step
  Eigen::Matrix3d imu_in_trunk_ = Eigen::Matrix3d::Identity();  // trunk <- IMU
  Eigen::Matrix<double, 6, 1> swing_turn_[2];    // swing foot twist back by the trunk's turn (trackCop)
  double swing_fade_ = 0.1;                      // [s] its fade once the foot is down
  double swing_fade_in_ = 0.02;                  // [s] and its onset after the lift-off
  std::unique_ptr<WholeBodyController> lookahead_;  // dynamics filter: the plan `preview` ahead
  std::unique_ptr<DynamicsFilter> filter_;
  WbcInput lookahead_in_;
  NominalCom nominal_;                           // dynamics filter: the footstep plan's nominal CoM
  SwingReplan replan_[2];                        // a swing re-targeted in flight, per foot
  FootstepPlan replan_old_;                      // replan's copy of the plan it replaces
  // landOnContact: the height of the ground as the last early landing found it (the reference
  // frame's, which the stance leg's compliance moves); the footholds not yet reached take it.
  double ground_z_ = 0.0;
  bool ground_found_ = false;
  void computeNominal();
};

}  // namespace walk::robot
