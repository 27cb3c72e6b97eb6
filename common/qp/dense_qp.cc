#include "common/qp/dense_qp.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace walk::qp {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Directions r_j below this fraction of max |r| are rounding noise in the ratio test.
constexpr double kRatioTestTolerance = 1e-13;

struct Givens {
  double c;
  double s;
};

// Rotation mapping (a, b) to (h, 0).
inline Givens makeGivens(double a, double b, double* h) {
  if (b == 0.0) {
    *h = a;
    return {1.0, 0.0};
  }
  const double r = std::sqrt(a * a + b * b);
  *h = r;
  return {a / r, b / r};
}

// [M_i M_j] <- [c M_i + s M_j, -s M_i + c M_j]
inline void rotateColumns(Eigen::MatrixXd& M, int i, int j, const Givens& G) {
  double* a = M.col(i).data();
  double* b = M.col(j).data();
  const Eigen::Index rows = M.rows();
  for (Eigen::Index k = 0; k < rows; ++k) {
    const double t = a[k];
    a[k] = G.c * t + G.s * b[k];
    b[k] = -G.s * t + G.c * b[k];
  }
}

std::string dims(Eigen::Index r, Eigen::Index c) {
  return std::to_string(r) + " x " + std::to_string(c);
}

}  // namespace

const char* to_string(Status s) {
  switch (s) {
    case Status::Solved: return "Solved";
    case Status::Infeasible: return "Infeasible";
    case Status::MaxIterations: return "MaxIterations";
    case Status::InvalidInput: return "InvalidInput";
    case Status::NotSetUp: return "NotSetUp";
  }
  return "Unknown";
}

DenseQp::DenseQp(int n, int m, Settings settings) : n_(n), m_(m), settings_(settings) {
  if (n < 1) {
    throw std::invalid_argument("DenseQp: expected n >= 1 variables, got n = " + std::to_string(n));
  }
  if (m < 0) {
    throw std::invalid_argument("DenseQp: expected m >= 0 constraint rows, got m = " +
                                std::to_string(m));
  }
  if (settings.max_iterations < 1) {
    throw std::invalid_argument("DenseQp: expected Settings::max_iterations >= 1, got " +
                                std::to_string(settings.max_iterations));
  }
  if (!(settings.primal_tolerance > 0.0) || !(settings.dual_tolerance > 0.0) ||
      !(settings.linear_dependence_tolerance > 0.0) ||
      !(settings.linear_dependence_tolerance < 1.0)) {
    throw std::invalid_argument(
        "DenseQp: expected primal_tolerance > 0, dual_tolerance > 0 and 0 < "
        "linear_dependence_tolerance < 1, got " +
        std::to_string(settings.primal_tolerance) + ", " +
        std::to_string(settings.dual_tolerance) + ", " +
        std::to_string(settings.linear_dependence_tolerance));
  }
  if (settings.refactorization_period < 0) {
    throw std::invalid_argument("DenseQp: expected Settings::refactorization_period >= 0, got " +
                                std::to_string(settings.refactorization_period));
  }
  H_.setZero(n, n);
  J0_.setZero(n, n);
  J_.setZero(n, n);
  R_.setZero(n, n);
  N_.setZero(n, n);
  b_.setZero(n);
  u_.setZero(n);
  x_.setZero(n);
  lambda_.setZero(m);
  Cx_.setZero(m);
  np_.setZero(n);
  d_.setZero(n);
  z_.setZero(n);
  r_.setZero(n);
  w_.setZero(n);
  v_.setZero(n);
  res_.setZero(n);
  rows_.assign(static_cast<std::size_t>(n), -1);
  signs_.assign(static_cast<std::size_t>(n), 0);
  equality_.assign(static_cast<std::size_t>(n), 0);
  row_state_.assign(static_cast<std::size_t>(m), 0);
  cand_rows_.assign(static_cast<std::size_t>(n), -1);
  cand_signs_.assign(static_cast<std::size_t>(n), 0);
}

void DenseQp::setHessian(const Eigen::MatrixXd& H) {
  if (H.rows() != n_ || H.cols() != n_) {
    throw std::invalid_argument("DenseQp::setHessian: expected H of size " + dims(n_, n_) +
                                ", got " + dims(H.rows(), H.cols()));
  }
  if (!H.allFinite()) {
    throw std::invalid_argument("DenseQp::setHessian: expected finite H, got NaN or inf entries");
  }
  const double scale = std::max(H.cwiseAbs().maxCoeff(), std::numeric_limits<double>::min());
  const double asym = (H - H.transpose()).cwiseAbs().maxCoeff();
  if (asym > 1e-12 * scale) {
    throw std::invalid_argument(
        "DenseQp::setHessian: expected symmetric H, got max |H - H'| = " + std::to_string(asym) +
        " for max |H| = " + std::to_string(scale));
  }
  const Eigen::MatrixXd Hs = 0.5 * (H + H.transpose());
  Eigen::LLT<Eigen::MatrixXd> llt(Hs);
  if (llt.info() != Eigen::Success) {
    throw std::invalid_argument(
        "DenseQp::setHessian: expected positive definite H, got a matrix whose Cholesky "
        "factorization fails (smallest eigenvalue " +
        std::to_string(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(Hs).eigenvalues()(0)) + ")");
  }
  const Eigen::MatrixXd L = llt.matrixL();
  const double dmin = L.diagonal().minCoeff();
  const double dmax = L.diagonal().maxCoeff();
  if (!(dmin > 1e-8 * dmax)) {
    throw std::invalid_argument(
        "DenseQp::setHessian: expected well-conditioned positive definite H, got Cholesky "
        "pivots ranging from " +
        std::to_string(dmin) + " to " + std::to_string(dmax));
  }
  H_ = Hs;
  J0_ = L.transpose().triangularView<Eigen::Upper>().solve(
      Eigen::MatrixXd::Identity(n_, n_));
  hessian_set_ = true;
  resetWarmStart();
}

void DenseQp::resetWarmStart() {
  for (int k = 0; k < q_; ++k) row_state_[static_cast<std::size_t>(rows_[k])] = 0;
  q_ = 0;
  factorization_valid_ = false;
  reuse_count_ = 0;
}

ActiveConstraint DenseQp::activeConstraint(int k) const {
  if (k < 0 || k >= q_) return {-1, Bound::Lower};
  const auto i = static_cast<std::size_t>(k);
  const Bound b = equality_[i] ? Bound::Equality : (signs_[i] > 0 ? Bound::Lower : Bound::Upper);
  return {rows_[i], b};
}

bool DenseQp::validInput(const Eigen::Ref<const Eigen::VectorXd>& g,
                         const Eigen::Ref<const Eigen::MatrixXd>& C,
                         const Eigen::Ref<const Eigen::VectorXd>& lb,
                         const Eigen::Ref<const Eigen::VectorXd>& ub) const {
  if (g.size() != n_ || C.rows() != m_ || C.cols() != n_ || lb.size() != m_ ||
      ub.size() != m_) {
    return false;
  }
  if (!g.allFinite() || (settings_.check_matrix && !C.allFinite())) return false;
  for (int i = 0; i < m_; ++i) {
    const double l = lb[i];
    const double u = ub[i];
    if (std::isnan(l) || std::isnan(u) || l == kInf || u == -kInf || l > u) return false;
  }
  return true;
}

void DenseQp::loadNormal(const Eigen::Ref<const Eigen::MatrixXd>& C, int row, int sign) {
  const double s = static_cast<double>(sign);
  for (int j = 0; j < n_; ++j) np_[j] = s * C(row, j);
}

bool DenseQp::addConstraint(int row, int sign, bool equality, double b, double u) {
  const int nf = n_ - q_;
  const double dn = d_.squaredNorm();
  const double tol = settings_.linear_dependence_tolerance;
  if (!(d_.tail(nf).squaredNorm() > tol * tol * dn)) return false;
  for (int i = n_ - 1; i > q_; --i) {
    double h = 0.0;
    const Givens G = makeGivens(d_[i - 1], d_[i], &h);
    d_[i - 1] = h;
    d_[i] = 0.0;
    rotateColumns(J_, i - 1, i, G);
  }
  for (int i = 0; i <= q_; ++i) R_(i, q_) = d_[i];
  N_.col(q_) = np_;
  const auto k = static_cast<std::size_t>(q_);
  rows_[k] = row;
  signs_[k] = static_cast<std::int8_t>(sign);
  equality_[k] = equality ? 1 : 0;
  b_[q_] = b;
  u_[q_] = u;
  row_state_[static_cast<std::size_t>(row)] = static_cast<std::int8_t>(sign);
  ++q_;
  return true;
}

void DenseQp::removeFromWorkingSet(int k) {
  row_state_[static_cast<std::size_t>(rows_[static_cast<std::size_t>(k)])] = 0;
  for (int j = k; j < q_ - 1; ++j) {
    for (int i = 0; i <= j + 1; ++i) R_(i, j) = R_(i, j + 1);
    N_.col(j) = N_.col(j + 1);
    const auto a = static_cast<std::size_t>(j);
    rows_[a] = rows_[a + 1];
    signs_[a] = signs_[a + 1];
    equality_[a] = equality_[a + 1];
    b_[j] = b_[j + 1];
    u_[j] = u_[j + 1];
  }
  for (int j = k; j < q_ - 1; ++j) {
    double h = 0.0;
    const Givens G = makeGivens(R_(j, j), R_(j + 1, j), &h);
    R_(j, j) = h;
    R_(j + 1, j) = 0.0;
    for (int l = j + 1; l < q_ - 1; ++l) {
      const double a = R_(j, l);
      const double b = R_(j + 1, l);
      R_(j, l) = G.c * a + G.s * b;
      R_(j + 1, l) = -G.s * a + G.c * b;
    }
    rotateColumns(J_, j, j + 1, G);
  }
  --q_;
}

void DenseQp::equalityConstrainedSolution(const Eigen::Ref<const Eigen::VectorXd>& g) {
  w_.noalias() = J_.transpose() * g;
  const int q = q_;
  const int nf = n_ - q;
  if (q == 0) {
    x_.noalias() = J_ * w_;
    x_ = -x_;
    return;
  }
  // v = R^-T b (forward substitution), x = J1 v - J2 (J2' g), u = R^-1 (v + J1' g).
  for (int j = 0; j < q; ++j) {
    double s = b_[j];
    for (int i = 0; i < j; ++i) s -= R_(i, j) * v_[i];
    v_[j] = s / R_(j, j);
  }
  x_.noalias() = J_.leftCols(q) * v_.head(q);
  if (nf > 0) x_.noalias() -= J_.rightCols(nf) * w_.tail(nf);
  for (int j = q - 1; j >= 0; --j) {
    double s = v_[j] + w_[j];
    for (int i = j + 1; i < q; ++i) s -= R_(j, i) * u_[i];
    u_[j] = s / R_(j, j);
  }
}

void DenseQp::prepareWarmStart(const Eigen::Ref<const Eigen::MatrixXd>& C,
                               const Eigen::Ref<const Eigen::VectorXd>& lb,
                               const Eigen::Ref<const Eigen::VectorXd>& ub) {
  const int q_prev = q_;
  bool reuse = factorization_valid_ && reuse_count_ < settings_.refactorization_period;
  int nc = 0;
  for (int k = 0; k < q_prev; ++k) {
    const auto a = static_cast<std::size_t>(k);
    const int row = rows_[a];
    const int s = signs_[a];
    row_state_[static_cast<std::size_t>(row)] = 0;
    const bool finite = s > 0 ? lb[row] > -kInf : ub[row] < kInf;
    if (!finite) {
      reuse = false;
      continue;
    }
    cand_rows_[static_cast<std::size_t>(nc)] = row;
    cand_signs_[static_cast<std::size_t>(nc)] = static_cast<std::int8_t>(s);
    ++nc;
  }
  for (int k = 0; reuse && k < q_prev; ++k) {
    const auto a = static_cast<std::size_t>(k);
    const double s = static_cast<double>(signs_[a]);
    for (int j = 0; j < n_; ++j) {
      if (N_(j, k) != s * C(rows_[a], j)) {
        reuse = false;
        break;
      }
    }
  }
  if (reuse) {
    ++reuse_count_;
    for (int k = 0; k < q_; ++k) {
      const auto a = static_cast<std::size_t>(k);
      const int row = rows_[a];
      row_state_[static_cast<std::size_t>(row)] = signs_[a];
      equality_[a] = lb[row] == ub[row] ? 1 : 0;
      b_[k] = signs_[a] > 0 ? lb[row] : -ub[row];
    }
    return;
  }
  reuse_count_ = 0;
  J_ = J0_;
  q_ = 0;
  for (int c = 0; c < nc; ++c) {
    const auto a = static_cast<std::size_t>(c);
    const int row = cand_rows_[a];
    const int s = cand_signs_[a];
    loadNormal(C, row, s);
    d_.noalias() = J_.transpose() * np_;
    addConstraint(row, s, lb[row] == ub[row], s > 0 ? lb[row] : -ub[row], 0.0);
  }
  factorization_valid_ = true;
}

Status DenseQp::solve(const Eigen::Ref<const Eigen::VectorXd>& g,
                      const Eigen::Ref<const Eigen::MatrixXd>& C,
                      const Eigen::Ref<const Eigen::VectorXd>& lb,
                      const Eigen::Ref<const Eigen::VectorXd>& ub) {
  const auto t0 = std::chrono::steady_clock::now();
  const auto elapsed_us = [&t0]() {
    return std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0)
        .count();
  };
  if (!hessian_set_ || !validInput(g, C, lb, ub)) {
    info_ = Info{};
    info_.status = hessian_set_ ? Status::InvalidInput : Status::NotSetUp;
    info_.solve_time_us = elapsed_us();
    return info_.status;
  }
  info_ = Info{};
  int iterations = 0;
  const bool warm = settings_.warm_start && warm_valid_ && q_ > 0;
  if (warm) {
    prepareWarmStart(C, lb, ub);
  } else {
    resetWarmStart();
    J_ = J0_;
    factorization_valid_ = true;
  }
  warm_valid_ = true;
  info_.warm_started = warm;

  // Re-validate the warm working set: drop the most negative inequality multiplier until the
  // equality-constrained solution is dual feasible.
  equalityConstrainedSolution(g);
  while (q_ > 0) {
    int worst = -1;
    double worst_u = -settings_.dual_tolerance;
    for (int k = 0; k < q_; ++k) {
      if (!equality_[static_cast<std::size_t>(k)] && u_[k] < worst_u) {
        worst_u = u_[k];
        worst = k;
      }
    }
    if (worst < 0) break;
    removeFromWorkingSet(worst);
    ++iterations;
    equalityConstrainedSolution(g);
  }
  for (int k = 0; k < q_; ++k) {
    if (!equality_[static_cast<std::size_t>(k)]) u_[k] = std::max(u_[k], 0.0);
  }

  const double dep_tol2 =
      settings_.linear_dependence_tolerance * settings_.linear_dependence_tolerance;
  Status status = Status::Solved;
  bool cx_current = false;  // Cx_ == C x_ on exit
  while (status == Status::Solved) {
    // Most violated row outside the working set.
    Cx_.noalias() = C * x_;
    int p = -1;
    int p_sign = 0;
    double worst = settings_.primal_tolerance;
    for (int i = 0; i < m_; ++i) {
      if (row_state_[static_cast<std::size_t>(i)] != 0) continue;
      const double lo = lb[i] - Cx_[i];
      const double hi = Cx_[i] - ub[i];
      if (lo > worst) {
        worst = lo;
        p = i;
        p_sign = 1;
      }
      if (hi > worst) {
        worst = hi;
        p = i;
        p_sign = -1;
      }
    }
    if (p < 0) {
      cx_current = true;
      break;
    }
    const bool p_eq = lb[p] == ub[p];
    const double bp = p_sign > 0 ? lb[p] : -ub[p];
    loadNormal(C, p, p_sign);
    double up = 0.0;
    for (;;) {
      if (iterations >= settings_.max_iterations) {
        status = Status::MaxIterations;
        break;
      }
      d_.noalias() = J_.transpose() * np_;
      const int q = q_;
      const int nf = n_ - q;
      const double zn = nf > 0 ? d_.tail(nf).squaredNorm() : 0.0;
      const bool has_step = zn > dep_tol2 * d_.squaredNorm();
      if (has_step) z_.noalias() = J_.rightCols(nf) * d_.tail(nf);
      // r = R^-1 d1: how the working-set multipliers change per unit multiplier of p.
      double rmax = 0.0;
      for (int j = q - 1; j >= 0; --j) {
        double s = d_[j];
        for (int i = j + 1; i < q; ++i) s -= R_(j, i) * r_[i];
        r_[j] = s / R_(j, j);
        rmax = std::max(rmax, std::abs(r_[j]));
      }
      double t1 = kInf;
      int k_block = -1;
      const double r_tol = kRatioTestTolerance * rmax;
      for (int j = 0; j < q; ++j) {
        if (equality_[static_cast<std::size_t>(j)] || !(r_[j] > r_tol)) continue;
        const double ratio = std::max(u_[j], 0.0) / r_[j];
        if (ratio < t1) {
          t1 = ratio;
          k_block = j;
        }
      }
      double t2 = kInf;
      if (has_step) t2 = std::max(0.0, -(np_.dot(x_) - bp) / zn);
      if (t1 == kInf && t2 == kInf) {
        status = Status::Infeasible;
        break;
      }
      const double t = std::min(t1, t2);
      if (has_step) x_.noalias() += t * z_;
      for (int j = 0; j < q; ++j) {
        u_[j] -= t * r_[j];
        if (!equality_[static_cast<std::size_t>(j)]) u_[j] = std::max(u_[j], 0.0);
      }
      up += t;
      ++iterations;
      if (t2 <= t1) {
        addConstraint(p, p_sign, p_eq, bp, up);
        break;
      }
      removeFromWorkingSet(k_block);
    }
  }
  if (status == Status::Infeasible) warm_valid_ = false;
  info_.status = status;
  info_.iterations = iterations;
  info_.active_constraints = q_;
  if (!cx_current) Cx_.noalias() = C * x_;
  finishResiduals(g, C, lb, ub);
  info_.solve_time_us = elapsed_us();
  return status;
}

void DenseQp::finishResiduals(const Eigen::Ref<const Eigen::VectorXd>& g,
                              const Eigen::Ref<const Eigen::MatrixXd>& C,
                              const Eigen::Ref<const Eigen::VectorXd>& lb,
                              const Eigen::Ref<const Eigen::VectorXd>& ub) {
  lambda_.setZero();
  res_ = g;
  res_.noalias() += H_ * x_;
  double comp = 0.0;
  for (int k = 0; k < q_; ++k) {
    const auto a = static_cast<std::size_t>(k);
    const int row = rows_[a];
    const double s = static_cast<double>(signs_[a]);
    const double l = -s * u_[k];
    lambda_[row] = l;
    for (int j = 0; j < n_; ++j) res_[j] += l * C(row, j);
    comp = std::max(comp, std::abs(l * (s * Cx_[row] - b_[k])));
  }
  double primal = 0.0;
  for (int i = 0; i < m_; ++i) primal = std::max({primal, lb[i] - Cx_[i], Cx_[i] - ub[i]});
  info_.primal_residual = primal;
  info_.dual_residual = res_.lpNorm<Eigen::Infinity>();
  info_.complementarity = comp;
}

}  // namespace walk::qp
