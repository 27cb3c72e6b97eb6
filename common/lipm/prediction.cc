#include "common/lipm/prediction.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace walk::lipm {

void predictionMatrices(const LipmParams& p, int N, double T0, double T, Eigen::Ref<Eigen::MatrixXd> Px,
                        Eigen::Ref<Eigen::MatrixXd> Pu) {
  if (N < 1) throw std::invalid_argument("prediction horizon N must be >= 1, got " + std::to_string(N));
  if (!(std::isfinite(T0) && T0 > 0.0) || !(std::isfinite(T) && T > 0.0))
    throw std::invalid_argument("prediction intervals must be finite and > 0 s, got T0=" + std::to_string(T0) +
                                " T=" + std::to_string(T));
  if (Px.rows() != N || Px.cols() != 3 || Pu.rows() != N || Pu.cols() != N)
    throw std::invalid_argument("prediction matrices must be N x 3 and N x N with N=" + std::to_string(N));
  const Eigen::RowVector3d C = copRow(p);
  const Eigen::Matrix3d AT = transitionMatrix(T);
  // Row i of C A(T)^i, built by recursion (no closed form needed for Px).
  Eigen::RowVector3d CAi = C;
  const Eigen::Matrix3d A0 = transitionMatrix(T0);
  const Eigen::Vector3d B0 = jerkInputVector(T0);
  const double h_g = p.hOverG();
  Pu.setZero();
  for (int i = 0; i < N; ++i) {
    Px.row(i) = CAi * A0;
    Pu(i, 0) = CAi * B0;
    CAi = CAi * AT;
  }
  for (int k = 0; k < N - 1; ++k) {
    const double kk = static_cast<double>(k);
    const double v = (1.0 + 3.0 * kk + 3.0 * kk * kk) * T * T * T / 6.0 - T * h_g;
    for (int l = 1; l + k < N; ++l) Pu(l + k, l) = v;
  }
}

void firstIntervalRow(const LipmParams& p, double tau, Eigen::Ref<Eigen::RowVector3d> px, double& pu) {
  const Eigen::RowVector3d C = copRow(p);
  px = C * transitionMatrix(tau);
  pu = C * jerkInputVector(tau);
}

}  // namespace walk::lipm
