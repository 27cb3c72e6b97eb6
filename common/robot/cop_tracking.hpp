#pragma once
// CoP tracking: a stabilizer that makes the CoP of the contact forces follow a desired CoP (on
// the robot, the MPC's planned LIPM CoP), measured with the ankle force/torque sensors, after
// Kajita et al. 2010, "Biped walking stabilization based on linear inverted pendulum tracking"
// (IROS), sections III.B-D:
//  - distribution: the desired CoP is split into a normal-force share and a CoP per foot on the
//    ground. In single support the stance foot takes it all. In double support, along the segment
//    between the sole centres: a desired CoP within one sole's reach (the sole less a margin) loads
//    that foot alone, so a foot about to lift carries nothing when it lifts; between the two
//    reaches each foot presses at its inner edge and the share moves linearly from one foot to
//    the other. Each foot's CoP is kept inside its sole minus the margin;
//  - ankle admittance ("damping control"): each loaded foot's target orientation turns at a rate
//    proportional to its ankle torque error, Fz_i (p_desired,i - p_measured,i), so the stiff ankle
//    servo presses the sole down where the desired CoP is:
//        d(pitch_i)/dt =  k_a (Fz_i / W) e_x,i - pitch_i / T_a
//        d(roll_i)/dt  = -k_a (Fz_i / W) e_y,i - roll_i / T_a        (foot axes)
//    with W the robot's weight: scaled by the measured load, the CoP moves at the same rate on a
//    lightly and a fully loaded foot (an ankle of stiffness K moves a foot's CoP by K dtheta / Fz_i);
//  - foot force-difference control: in double support the two target heights move apart, lifting
//    the foot that carries more than its share:
//        d(dz)/dt = -k_f ((F_L,des - F_L) - (F_R,des - F_R)) - dz / T_f,  lift_L = dz / 2 = -lift_R.
// Offsets leak back to zero (T_a, T_f), and fast (T_air) for a foot the plan has in the air or that
// carries less than `contact_fraction` of the weight, so a foot lifts off and lands with none.
// The outputs are foot pose offsets relative to the trunk; WholeBodyController maps them onto the
// leg joints' servo references. Eigen only. Setup-only: constructor, reset. Loop-safe: update.

#include <Eigen/Dense>

namespace walk::robot {

struct CopTrackingSettings {
  double ankle_gain = 100.0;      ///< k_a [rad/(s m)]: foot rotation rate per metre of CoP error at full load
  double ankle_leak = 0.2;        ///< T_a [s]
  double force_gain = 1e-3;       ///< k_f [m/(s N)]: height-difference rate per newton of force-difference error
  double force_leak = 0.2;        ///< T_f [s]
  double air_leak = 0.03;         ///< T_air [s]: decay of the offsets of a foot in the air
  double max_rotation = 0.15;     ///< [rad] per axis
  double max_lift = 0.03;         ///< [m] |dz|
  double sole_margin = 0.015;     ///< [m] a foot's desired CoP stays this far inside its sole
  double contact_fraction = 0.03; ///< a foot is loaded above this fraction of the weight
  /// T_c [s]: the CoM offset (below) returns to zero with this time constant.
  double com_leak = 1e3;
  /// k_t [m/(s N)]: early touchdown. A foot the plan has in the air that carries load (it touched
  /// down before its time, on a compliant ground or a sagging stance leg) rises at k_t times its
  /// normal force, so it rests on the ground with almost none until the plan puts it down; the
  /// offset then leaks back over touch_leak, handing the load over gradually. 0: off.
  double touch_gain = 1e-2;
  double touch_leak = 0.05;       ///< [s]
  double max_com_offset = 1.0;    ///< [m] per axis
};

/// One foot this tick: the reference's sole and ankle (world) and the measured ground reaction.
struct CopFootInput {
  bool planned_contact = true;                          ///< the footstep plan has the foot down
  Eigen::Vector3d sole = Eigen::Vector3d::Zero();       ///< sole centre on the ground [m]
  double yaw = 0.0;                                     ///< [rad]
  Eigen::Vector3d ankle = Eigen::Vector3d::Zero();      ///< ankle sensor origin [m]
  Eigen::Vector3d force = Eigen::Vector3d::Zero();      ///< ground reaction force on the foot [N]
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();     ///< its moment about the ankle [N m]
};

/// One foot's offsets (foot axes: x forward, y left) and what they were computed from.
struct CopFootOutput {
  double roll = 0.0, pitch = 0.0;            ///< [rad] target rotation about the foot's x, y
  double roll_rate = 0.0, pitch_rate = 0.0;  ///< [rad/s]
  double lift = 0.0, lift_rate = 0.0;        ///< [m], [m/s] target height offset (+ up)
  bool loaded = false;                       ///< the foot carries at least contact_fraction W
  double share = 0.0;                        ///< desired fraction of the normal force
  Eigen::Vector2d desired_cop = Eigen::Vector2d::Zero();   ///< [m] world
  Eigen::Vector2d measured_cop = Eigen::Vector2d::Zero();  ///< [m] world (sole centre if unloaded)
};

struct CopTrackingOutput {
  CopFootOutput foot[2];                                   ///< left, right
  /// [m] world x, y: where the CoM reference is moved to (see CopTracking).
  Eigen::Vector2d com_offset = Eigen::Vector2d::Zero();
  Eigen::Vector2d measured_cop = Eigen::Vector2d::Zero();  ///< [m] both loaded feet (0 if none)
  bool any_loaded = false;
};

/// CoP of a ground reaction (force f, moment m about point a, world axes) on the plane z = ground_z:
/// the point of that plane about which its horizontal moment vanishes. f.z() must be > 0.
Eigen::Vector2d copOfWrench(const Eigen::Vector3d& f, const Eigen::Vector3d& m, const Eigen::Vector3d& a,
                            double ground_z);

class CopTracking {
 public:
  /// weight [N] (W above), dt [s] the control period, half_sole [m] half length and width of a
  /// sole. Throws std::invalid_argument on non-positive values or a margin that leaves no sole.
  CopTracking(const CopTrackingSettings& settings, double weight, double dt, const Eigen::Vector2d& half_sole);
  /// Offsets back to zero. Setup-only.
  void reset();
  /// One control tick: integrates the offsets with the measurement of this tick. Loop-safe.
  /// `com_height` [m]: the CoM's height above the ground.
  /// `engaged` false: nothing is fed back, every offset leaks back to zero with its time constant
  /// (the CoM offset stays), what a controller without a plan to follow uses to let go smoothly.
  const CopTrackingOutput& update(const Eigen::Vector2d& desired_cop, const CopFootInput feet[2], double com_height,
                                  bool engaged = true);
  const CopTrackingOutput& output() const { return out_; }
  /// Hands the CoM offset over to the caller (it is zero after): a reference that takes it on
  /// keeps the same CoM target. Loop-safe.
  Eigen::Vector2d takeComOffset() {
    const Eigen::Vector2d o = out_.com_offset;
    out_.com_offset.setZero();
    return o;
  }
  const CopTrackingSettings& settings() const { return settings_; }

 private:
  CopTrackingSettings settings_;
  double weight_, dt_;
  Eigen::Vector2d half_sole_;
  double dz_ = 0.0;  // lift_L - lift_R
  double touch_[2] = {0.0, 0.0};  // early-touchdown lift per foot
  CopTrackingOutput out_;
};

}  // namespace walk::robot
