#include "common/lipm/lipm_model.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace walk::lipm {

void LipmParams::validate() const {
  if (!std::isfinite(gravity) || gravity <= 0.0)
    throw std::invalid_argument("lipm.gravity must be finite and > 0 m/s^2, got " + std::to_string(gravity));
  if (!std::isfinite(com_height) || com_height <= 0.0)
    throw std::invalid_argument("lipm.com_height must be finite and > 0 m, got " + std::to_string(com_height));
}

Eigen::Matrix3d transitionMatrix(double T) {
  Eigen::Matrix3d A;
  A << 1.0, T, T * T / 2.0,
       0.0, 1.0, T,
       0.0, 0.0, 1.0;
  return A;
}

Eigen::Vector3d jerkInputVector(double T) {
  return Eigen::Vector3d(T * T * T / 6.0, T * T / 2.0, T);
}

Eigen::RowVector3d copRow(const LipmParams& p) { return Eigen::RowVector3d(1.0, 0.0, -p.hOverG()); }

State integrate(const State& s, double jerk, double dt) {
  return transitionMatrix(dt) * s + jerkInputVector(dt) * jerk;
}

}  // namespace walk::lipm
