// Prediction matrices (8)-(9) against the recursion (3)-(4) simulated step by step.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>

#include "common/lipm/lipm_model.hpp"
#include "common/lipm/prediction.hpp"

namespace walk::lipm {
namespace {

// Independent reference: simulate each interval with the raw formulas of (3), no matrices.
Eigen::VectorXd simulateCops(const LipmParams& p, const State& x0, const Eigen::VectorXd& jerks, double T0, double T) {
  const int N = static_cast<int>(jerks.size());
  Eigen::VectorXd z(N);
  double x = x0(0), v = x0(1), a = x0(2);
  for (int i = 0; i < N; ++i) {
    const double d = i == 0 ? T0 : T;
    const double j = jerks(i);
    x = x + v * d + a * d * d / 2 + j * d * d * d / 6;
    v = v + a * d + j * d * d / 2;
    a = a + j * d;
    z(i) = x - p.com_height / p.gravity * a;
  }
  return z;
}

TEST(Prediction, UniformMatricesMatchRecursionEntryByEntry) {
  LipmParams p;
  for (int N : {1, 2, 16, 300}) {
    const double T = 1.5 / N;
    Eigen::MatrixXd Px(N, 3), Pu(N, N);
    predictionMatrices(p, N, T, T, Px, Pu);
    // Column l of Pu is the response to a unit jerk at interval l; Px columns the response to
    // unit initial states.
    for (int c = 0; c < 3; ++c) {
      State x0 = State::Zero();
      x0(c) = 1.0;
      const Eigen::VectorXd z = simulateCops(p, x0, Eigen::VectorXd::Zero(N), T, T);
      for (int i = 0; i < N; ++i) EXPECT_NEAR(Px(i, c), z(i), 1e-9 * (1 + std::abs(z(i)))) << "N=" << N;
    }
    for (int l = 0; l < N; ++l) {
      Eigen::VectorXd j = Eigen::VectorXd::Zero(N);
      j(l) = 1.0;
      const Eigen::VectorXd z = simulateCops(p, State::Zero(), j, T, T);
      for (int i = 0; i < N; ++i) ASSERT_NEAR(Pu(i, l), z(i), 1e-12) << "N=" << N << " i=" << i << " l=" << l;
    }
  }
}

TEST(Prediction, PaperFirstEntriesAndBottomLeftMisprint) {
  LipmParams p;
  const int N = 20;
  const double T = 0.075, hg = p.com_height / p.gravity;
  Eigen::MatrixXd Px(N, 3), Pu(N, N);
  predictionMatrices(p, N, T, T, Px, Pu);
  EXPECT_NEAR(Px(0, 0), 1.0, 1e-15);
  EXPECT_NEAR(Px(0, 1), T, 1e-15);
  EXPECT_NEAR(Px(0, 2), T * T / 2 - hg, 1e-15);
  EXPECT_NEAR(Px(N - 1, 2), N * N * T * T / 2 - hg, 1e-12);
  EXPECT_NEAR(Pu(0, 0), T * T * T / 6 - T * hg, 1e-15);
  // The recursion gives (1 - 3N + 3N^2) T^3/6 - T h/g at the bottom left, not (1 + 3N + 3N^2).
  const double n = N;
  EXPECT_NEAR(Pu(N - 1, 0), (1 - 3 * n + 3 * n * n) * T * T * T / 6 - T * hg, 1e-12);
  EXPECT_GT(std::abs(Pu(N - 1, 0) - ((1 + 3 * n + 3 * n * n) * T * T * T / 6 - T * hg)), 1e-3);
  // Lower triangular Toeplitz.
  for (int i = 0; i < N; ++i)
    for (int l = 0; l < N; ++l) {
      if (l > i) {
        EXPECT_EQ(Pu(i, l), 0.0);
      } else if (i > 0 && l > 0) {
        EXPECT_NEAR(Pu(i, l), Pu(i - 1, l - 1), 1e-15);
      }
    }
}

TEST(Prediction, ShortFirstIntervalMatchesRecursion) {
  LipmParams p{9.81, 0.8};
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  for (double T0 : {0.005, 0.03, 0.1}) {
    const int N = 16;
    const double T = 0.1;
    Eigen::MatrixXd Px(N, 3), Pu(N, N);
    predictionMatrices(p, N, T0, T, Px, Pu);
    for (int trial = 0; trial < 5; ++trial) {
      State x0(u(rng), u(rng), u(rng));
      Eigen::VectorXd j(N);
      for (int i = 0; i < N; ++i) j(i) = 10 * u(rng);
      const Eigen::VectorXd z_ref = simulateCops(p, x0, j, T0, T);
      const Eigen::VectorXd z = Px * x0 + Pu * j;
      EXPECT_LT((z - z_ref).cwiseAbs().maxCoeff(), 1e-12) << "T0=" << T0;
    }
  }
}

TEST(Prediction, FirstIntervalRowMatchesIntegration) {
  LipmParams p;
  State x0(0.1, -0.3, 2.0);
  Eigen::RowVector3d px;
  double pu = 0;
  firstIntervalRow(p, 0.013, px, pu);
  const State x1 = integrate(x0, 4.0, 0.013);
  EXPECT_NEAR(px.dot(x0) + pu * 4.0, cop(p, x1), 1e-14);
}

TEST(Prediction, BadArgumentsThrow) {
  LipmParams p;
  Eigen::MatrixXd Px(3, 3), Pu(3, 3);
  EXPECT_THROW(predictionMatrices(p, 0, 0.1, 0.1, Px, Pu), std::invalid_argument);
  EXPECT_THROW(predictionMatrices(p, 3, -0.1, 0.1, Px, Pu), std::invalid_argument);
  EXPECT_THROW(predictionMatrices(p, 3, 0.1, std::nan(""), Px, Pu), std::invalid_argument);
  EXPECT_THROW(predictionMatrices(p, 4, 0.1, 0.1, Px, Pu), std::invalid_argument);
  EXPECT_THROW((LipmParams{9.81, -1}.validate()), std::invalid_argument);
}

}  // namespace
}  // namespace walk::lipm
