#pragma once

#include <Eigen/Dense>

#include <cmath>
#include <limits>
#include <random>

// Random QP instances shared by the solver tests and the benchmark.
namespace walk::qp::testing {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct Problem {
  Eigen::MatrixXd H;
  Eigen::VectorXd g;
  Eigen::MatrixXd C;
  Eigen::VectorXd lb;
  Eigen::VectorXd ub;
};

inline Eigen::MatrixXd randomMatrix(int r, int c, std::mt19937& rng) {
  std::normal_distribution<double> nd(0.0, 1.0);
  Eigen::MatrixXd A(r, c);
  for (int j = 0; j < c; ++j)
    for (int i = 0; i < r; ++i) A(i, j) = nd(rng);
  return A;
}

inline Eigen::VectorXd randomVector(int n, std::mt19937& rng) {
  return randomMatrix(n, 1, rng).col(0);
}

// Symmetric positive definite with eigenvalues roughly in [0.5, 3].
inline Eigen::MatrixXd randomSpd(int n, std::mt19937& rng) {
  const Eigen::MatrixXd A = randomMatrix(n, n, rng);
  return A * A.transpose() / n + 0.5 * Eigen::MatrixXd::Identity(n, n);
}

// Feasible by construction: all bounds bracket C x_f for a random x_f. The first n_eq rows are
// equalities; the others are two-sided, lower-only, upper-only or free, at random. g_scale
// and margin_scale (distance of the bounds from C x_f) control how many constraints end up active.
inline Problem randomFeasibleProblem(int n, int m, int n_eq, std::mt19937& rng,
                                     double g_scale = 5.0, double margin_scale = 1.0) {
  Problem p;
  p.H = randomSpd(n, rng);
  p.g = g_scale * randomVector(n, rng);
  p.C = randomMatrix(m, n, rng);
  const Eigen::VectorXd xf = 0.3 * randomVector(n, rng);
  const Eigen::VectorXd c = p.C * xf;
  std::uniform_real_distribution<double> margin(0.0, margin_scale);
  std::uniform_int_distribution<int> kind(0, 9);
  p.lb.resize(m);
  p.ub.resize(m);
  for (int i = 0; i < m; ++i) {
    if (i < n_eq) {
      p.lb[i] = p.ub[i] = c[i];
      continue;
    }
    const int k = kind(rng);
    p.lb[i] = c[i] - margin(rng);
    p.ub[i] = c[i] + margin(rng);
    if (k < 2) p.lb[i] = -kInf;
    else if (k < 4) p.ub[i] = kInf;
    else if (k == 4) {
      p.lb[i] = -kInf;
      p.ub[i] = kInf;
    }
  }
  return p;
}

inline double objective(const Problem& p, const Eigen::VectorXd& x) {
  return 0.5 * x.dot(p.H * x) + p.g.dot(x);
}

}  // namespace walk::qp::testing
