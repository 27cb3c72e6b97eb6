#pragma once
// The cart-table (3D linear inverted pendulum) model of the paper, section II, one axis at a time.
//
// State of one horizontal axis:  xhat = [x, xdot, xddot]  (CoM position [m], velocity [m/s],
// acceleration [m/s^2]); input: the CoM jerk [m/s^3], held constant over an interval.

#include <Eigen/Core>

namespace walk::lipm {

/// Physical constants of the cart-table model. Immutable once built.
struct LipmParams {
  double gravity = 9.81;    ///< g [m/s^2]
  double com_height = 0.8;  ///< h_CoM [m], constant (the paper's simplifying assumption)

  /// h_CoM / g [s^2]. Eq. (1): z = x - (h_CoM / g) xddot.
  double hOverG() const { return com_height / gravity; }
  /// Throws std::invalid_argument naming the field if a value is not finite and positive.
  void validate() const;
};

using State = Eigen::Vector3d;

/// A(T) of eq. (3): exact integration of a constant jerk over T seconds.
Eigen::Matrix3d transitionMatrix(double T);
/// B(T) of eq. (3).
Eigen::Vector3d jerkInputVector(double T);
/// The CoP row of eq. (1): z = C xhat with C = [1, 0, -h/g].
/// Note: eq. (4) as printed reads [1 0 h/g]; eq. (1) and the first column of eq. (8) both give
/// -h/g, which is what the recursion needs. The sign in (4) is a misprint.
Eigen::RowVector3d copRow(const LipmParams& p);

/// CoP of a state, eq. (1). Real-time safe.
inline double cop(const LipmParams& p, const State& s) { return s(0) - p.hOverG() * s(2); }

/// Advances a state by `dt` seconds under constant `jerk`, eq. (3). Real-time safe.
State integrate(const State& s, double jerk, double dt);

}  // namespace walk::lipm
