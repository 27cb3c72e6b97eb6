#pragma once
// ZMP preview control as receding-horizon MPC: the unconstrained QP (7)/(10), its closed form
// (11)-(12), and the closed-loop matrix (14) of the stability analysis of section III.

#include <Eigen/Core>
#include <array>
#include <complex>

#include "common/lipm/lipm_model.hpp"

namespace walk::lipm {

struct PreviewParams {
  double T = 0.005;        ///< sampling interval of the horizon [s]
  int N = 300;             ///< number of intervals (N T = 1.5 s in the paper)
  double r_over_q = 1e-6;  ///< R/Q of (6)-(7)
  /// Throws std::invalid_argument naming the field: T in [1e-4, 1] s, N in [1, 2000],
  /// r_over_q finite and > 0, N T <= 10 s.
  void validate() const;
};

/// Gains of eq. (11)-(12), precomputed once per (T, N, R/Q) (setup-only constructor):
///   jerk = -kx . xhat + ku . Zref,  with  K = (Pu' Pu + R/Q I)^-1 Pu',  kx = e'K Px,  ku = e'K,
/// where Zref holds the reference CoP at the N samples t + T, ..., t + N T. Eq. (11) prints
/// Z_k^ref; with (10) the reference is Z_{k+1}^ref, aligned with Z_{k+1}.
class PreviewGains {
 public:
  PreviewGains(const LipmParams& lipm, const PreviewParams& params);

  /// Real-time safe, no allocation: the jerk to apply now. zref must have N entries.
  double jerk(const State& xhat, const Eigen::Ref<const Eigen::VectorXd>& zref) const {
    return -kx_.dot(xhat) + ku_.dot(zref);
  }
  /// The full optimal jerk sequence of (11) (for the predicted horizon). Setup-only (allocates).
  Eigen::VectorXd jerkSequence(const State& xhat, const Eigen::VectorXd& zref) const;

  const Eigen::RowVector3d& kx() const { return kx_; }
  const Eigen::RowVectorXd& ku() const { return ku_; }
  const PreviewParams& params() const { return params_; }
  const LipmParams& lipm() const { return lipm_; }
  const Eigen::MatrixXd& Px() const { return Px_; }
  const Eigen::MatrixXd& Pu() const { return Pu_; }
  /// K = (Pu' Pu + R/Q I)^-1 Pu' of (11), N x N.
  const Eigen::MatrixXd& K() const { return K_; }

 private:
  LipmParams lipm_;
  PreviewParams params_;
  Eigen::MatrixXd Px_, Pu_, K_;
  Eigen::RowVector3d kx_;
  Eigen::RowVectorXd ku_;
};

/// The closed-loop matrix of eq. (14) when the first jerk is applied for `control_period` seconds
/// (the paper: control_period = T): A(dt) - B(dt) kx.
Eigen::Matrix3d closedLoopMatrix(const PreviewGains& gains, double control_period);

/// Moduli of the three eigenvalues of (14), sorted decreasing.
std::array<double, 3> closedLoopEigenvalueMagnitudes(const PreviewGains& gains, double control_period);

}  // namespace walk::lipm
