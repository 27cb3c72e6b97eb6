#pragma once
// Test references built from the recursion (3)-(4) simulated step by step with the raw formulas
// of a constant jerk over an interval, no matrix of the code under test:
//   x+ = x + v d + a d^2 / 2 + j d^3 / 6,  v+ = v + a d + j d^2 / 2,  a+ = a + j d,
//   z = x - (h / g) a   (eq. (1); eq. (4) prints +h/g, a misprint).

#include <Eigen/Dense>
#include <cmath>
#include <vector>

#include "common/lipm/lipm_model.hpp"

namespace walk::lipm::reference {

/// Advances (x, v, a) by d seconds of constant jerk j.
inline void advance(double& x, double& v, double& a, double j, double d) {
  x += v * d + a * d * d / 2 + j * d * d * d / 6;
  v += a * d + j * d * d / 2;
  a += j * d;
}

/// The CoP at time tau >= 0 after the state s0, with the jerks J held over the intervals d
/// (interval i lasts d[i]; past the last interval the last jerk goes on).
inline double copAt(const LipmParams& p, const State& s0, const std::vector<double>& d, const Eigen::VectorXd& J,
                    double tau) {
  double x = s0(0), v = s0(1), a = s0(2), t = 0;
  for (std::size_t i = 0; i < d.size(); ++i) {
    const bool last = i + 1 == d.size();
    if (!last && t + d[i] < tau) {
      advance(x, v, a, J(static_cast<Eigen::Index>(i)), d[i]);
      t += d[i];
      continue;
    }
    advance(x, v, a, J(static_cast<Eigen::Index>(i)), tau - t);
    break;
  }
  return x - p.com_height / p.gravity * a;
}

/// The CoP at the times `taus` as an affine map of the initial state and the jerks,
/// z = Px s0 + Pu J, column by column from unit responses of copAt (it is linear in both).
inline void copRows(const LipmParams& p, const std::vector<double>& d, const std::vector<double>& taus,
                    Eigen::MatrixXd& Px, Eigen::MatrixXd& Pu) {
  const auto m = static_cast<Eigen::Index>(taus.size()), n = static_cast<Eigen::Index>(d.size());
  Px.resize(m, 3);
  Pu.resize(m, n);
  for (Eigen::Index r = 0; r < m; ++r) {
    const double tau = taus[static_cast<std::size_t>(r)];
    for (int c = 0; c < 3; ++c) {
      State s = State::Zero();
      s(c) = 1.0;
      Px(r, c) = copAt(p, s, d, Eigen::VectorXd::Zero(n), tau);
    }
    for (Eigen::Index c = 0; c < n; ++c) {
      Eigen::VectorXd J = Eigen::VectorXd::Zero(n);
      J(c) = 1.0;
      Pu(r, c) = copAt(p, State::Zero(), d, J, tau);
    }
  }
}

/// (10) on a uniform grid of N intervals of T (CoP samples at T, 2T, ..., NT) as a stacked
/// least-squares problem, min |Px s0 + Pu J - zref|^2 + R/Q |J|^2, solved by QR on
/// [Pu; sqrt(R/Q) I] J = [zref - Px s0; 0] (no normal equations).
class PreviewLeastSquares {
 public:
  PreviewLeastSquares(const LipmParams& p, double T, int N, double r_over_q) : N_(N) {
    const std::vector<double> d(static_cast<std::size_t>(N), T);
    std::vector<double> taus;
    for (int i = 1; i <= N; ++i) taus.push_back(i * T);
    Eigen::MatrixXd Pu;
    copRows(p, d, taus, Px_, Pu);
    Eigen::MatrixXd A(2 * N, N);
    A << Pu, std::sqrt(r_over_q) * Eigen::MatrixXd::Identity(N, N);
    qr_.compute(A);
  }
  /// The optimal jerk sequence J (N).
  Eigen::VectorXd solve(const State& s0, const Eigen::VectorXd& zref) const {
    Eigen::VectorXd b(2 * N_);
    b << zref - Px_ * s0, Eigen::VectorXd::Zero(N_);
    return qr_.solve(b);
  }
  /// With zref = 0 the first jerk is linear in the state: jerk = -kx . s0.
  Eigen::RowVector3d stateGain() const {
    Eigen::RowVector3d kx;
    for (int c = 0; c < 3; ++c) kx(c) = -solve(State::Unit(c), Eigen::VectorXd::Zero(N_))(0);
    return kx;
  }

 private:
  int N_;
  Eigen::MatrixXd Px_;
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr_;
};

}  // namespace walk::lipm::reference
