#pragma once
// Prediction matrices of eqs. (8)-(9): Z = Px xhat + Pu Xdddot, for a horizon of N intervals whose
// first interval lasts T0 and the others T (T0 = T gives the paper's uniform horizon).
//
// Row i (0-based) predicts the CoP at the end of interval i, i.e. at time T0 + i T from now.
// Column l holds the effect of the jerk of interval l.

#include <Eigen/Core>

#include "common/lipm/lipm_model.hpp"

namespace walk::lipm {

/// Fills Px (N x 3) and Pu (N x N). Preconditions (checked, std::invalid_argument): N >= 1,
/// 0 < T0, 0 < T, all finite, Px and Pu sized N x 3 and N x N.
///
/// With k = i - l intervals of length T between the end of interval l and sample i, the entries
/// follow from iterating (3):
///   Px(i,:) = C A(T)^i A(T0)
///   Pu(i,0) = C A(T)^i B(T0)
///   Pu(i,l) = C A(T)^(i-l) B(T) = (1 + 3k + 3k^2) T^3/6 - T h/g     for 1 <= l <= i.
/// For T0 = T the bottom-left entry (i = N-1, k = N-1) is (1 - 3N + 3N^2) T^3/6 - T h/g. The paper's
/// eq. (8) prints (1 + 3N + 3N^2), which is the recursion's value for N+1 intervals: an index
/// misprint. We follow the recursion (and test every entry against it).
void predictionMatrices(const LipmParams& p, int N, double T0, double T, Eigen::Ref<Eigen::MatrixXd> Px,
                        Eigen::Ref<Eigen::MatrixXd> Pu);

/// Predicts the CoP at an arbitrary time tau in [0, T0] of the first interval, given the first jerk:
/// z(tau) = C A(tau) xhat + C B(tau) j0. Returns the two rows (state row, jerk coefficient).
void firstIntervalRow(const LipmParams& p, double tau, Eigen::Ref<Eigen::RowVector3d> px, double& pu);

}  // namespace walk::lipm
