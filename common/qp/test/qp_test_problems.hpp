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

// One axis of a LIPM MPC with jerk inputs (section V of the paper): state (c, c', c''),
// CoP z = c - (h/g) c''. Minimizes 1/2 |velocities|^2 + 1/2 r |jerks|^2 over N samples of
// period T subject to zmin <= CoP <= zmax. Built independently of the MPC library.
struct LipmQp {
  int N;
  double T;
  double h_over_g;
  Eigen::Matrix3d A;
  Eigen::Vector3d B;
  Eigen::MatrixXd Pzs, Pzu, Pvs, Pvu, H;

  LipmQp(int n, double period, double r = 1e-6, double height = 0.8, double gravity = 9.81)
      : N(n), T(period), h_over_g(height / gravity) {
    A << 1, T, T * T / 2, 0, 1, T, 0, 0, 1;
    B << T * T * T / 6, T * T / 2, T;
    Pzs.resize(N, 3);
    Pvs.resize(N, 3);
    Pzu = Eigen::MatrixXd::Zero(N, N);
    Pvu = Eigen::MatrixXd::Zero(N, N);
    for (int i = 1; i <= N; ++i) {
      Pzs.row(i - 1) << 1, i * T, i * i * T * T / 2 - h_over_g;
      Pvs.row(i - 1) << 0, 1, i * T;
      for (int j = 1; j <= i; ++j) {
        const double d = i - j;
        Pzu(i - 1, j - 1) = (1 + 3 * d + 3 * d * d) * T * T * T / 6 - T * h_over_g;
        Pvu(i - 1, j - 1) = (1 + 2 * d) * T * T / 2;
      }
    }
    H = Pvu.transpose() * Pvu + r * Eigen::MatrixXd::Identity(N, N);
  }
  Eigen::VectorXd gradient(const Eigen::Vector3d& x) const {
    return Pvu.transpose() * (Pvs * x);
  }
  // CoP bounds of the QP for state x at time t0: a support region of `width` whose centre
  // sways as amplitude * sin(2 pi t / period_s), all in m and s.
  void bounds(const Eigen::Vector3d& x, double t0, double amplitude, double width,
              double period_s, Eigen::VectorXd& lb, Eigen::VectorXd& ub) const {
    const Eigen::VectorXd zfree = Pzs * x;
    lb.resize(N);
    ub.resize(N);
    for (int i = 0; i < N; ++i) {
      const double t = t0 + (i + 1) * T;
      const double centre = amplitude * std::sin(2.0 * M_PI * t / period_s);
      lb[i] = centre - 0.5 * width - zfree[i];
      ub[i] = centre + 0.5 * width - zfree[i];
    }
  }
};

}  // namespace walk::qp::testing
