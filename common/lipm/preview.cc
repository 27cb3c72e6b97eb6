#include "common/lipm/preview.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "common/lipm/prediction.hpp"

namespace walk::lipm {

void PreviewParams::validate() const {
  std::ostringstream os;
  if (!std::isfinite(T) || T < 1e-4 || T > 1.0) os << "preview.T = " << T << " s out of range [1e-4, 1] s";
  else if (N < 1 || N > 2000) os << "preview.N = " << N << " out of range [1, 2000]";
  else if (!std::isfinite(r_over_q) || r_over_q <= 0.0) os << "preview.r_over_q = " << r_over_q << " must be finite and > 0";
  else if (N * T > 10.0 + 1e-9) os << "preview horizon N*T = " << N * T << " s exceeds 10 s";
  if (!os.str().empty()) throw std::invalid_argument(os.str());
}

PreviewGains::PreviewGains(const LipmParams& lipm, const PreviewParams& params) : lipm_(lipm), params_(params) {
  lipm_.validate();
  params_.validate();
  const int N = params_.N;
  Px_.resize(N, 3);
  Pu_.resize(N, N);
  predictionMatrices(lipm_, N, params_.T, params_.T, Px_, Pu_);
  Eigen::MatrixXd H = Pu_.transpose() * Pu_;
  H.diagonal().array() += params_.r_over_q;
  Eigen::LLT<Eigen::MatrixXd> llt(H);
  if (llt.info() != Eigen::Success) throw std::runtime_error("preview Hessian Pu'Pu + R/Q I is not positive definite");
  K_ = llt.solve(Pu_.transpose());
  ku_ = K_.row(0);
  kx_ = ku_ * Px_;
}

Eigen::VectorXd PreviewGains::jerkSequence(const State& xhat, const Eigen::VectorXd& zref) const {
  return -K_ * (Px_ * xhat - zref);
}

Eigen::Matrix3d closedLoopMatrix(const PreviewGains& gains, double control_period) {
  if (!std::isfinite(control_period) || control_period <= 0.0)
    throw std::invalid_argument("control period must be finite and > 0 s, got " + std::to_string(control_period));
  return transitionMatrix(control_period) - jerkInputVector(control_period) * gains.kx();
}

std::array<double, 3> closedLoopEigenvalueMagnitudes(const PreviewGains& gains, double control_period) {
  Eigen::EigenSolver<Eigen::Matrix3d> es(closedLoopMatrix(gains, control_period), false);
  std::array<double, 3> m{};
  for (int i = 0; i < 3; ++i) m[static_cast<std::size_t>(i)] = std::abs(es.eigenvalues()(i));
  std::sort(m.begin(), m.end(), std::greater<double>());
  return m;
}

}  // namespace walk::lipm
