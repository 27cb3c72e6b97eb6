// Preview control: closed form (11) against a direct solve of (10) built from the recursion (3)-(4); eigenvalues of (14) against the
// decay of a simulated closed loop.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>

#include "common/lipm/preview.hpp"
#include "common/lipm/test/recursion_reference.hpp"

namespace walk::lipm {
namespace {

TEST(Preview, ClosedFormMatchesDirectLeastSquares) {
  LipmParams lp;
  for (int N : {15, 30, 100}) {
    PreviewParams pp{1.5 / N, N, 1e-6};
    PreviewGains g(lp, pp);
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(-0.2, 0.2);
    State x0(u(rng), u(rng), u(rng));
    Eigen::VectorXd zref(N);
    for (int i = 0; i < N; ++i) zref(i) = u(rng);
    // Independent: (10) as a stacked least-squares problem whose prediction rows come from the
    // recursion (3)-(4) simulated step by step (not the code's Px, Pu), solved by QR.
    const Eigen::VectorXd X = reference::PreviewLeastSquares(lp, pp.T, N, pp.r_over_q).solve(x0, zref);
    const Eigen::VectorXd X11 = g.jerkSequence(x0, zref);
    EXPECT_LT((X - X11).cwiseAbs().maxCoeff(), 1e-6 * (1 + X.cwiseAbs().maxCoeff())) << "N=" << N;
    EXPECT_NEAR(g.jerk(x0, zref), X(0), 1e-6 * (1 + std::abs(X(0))));
  }
}

TEST(Preview, EigenvaluesPredictSimulatedDecay) {
  LipmParams lp;
  for (auto [T, N, dt] : {std::tuple{0.005, 300, 0.005}, std::tuple{0.1, 15, 0.1}, std::tuple{0.1, 15, 0.005}}) {
    PreviewGains g(lp, PreviewParams{T, N, 1e-6});
    const auto mags = closedLoopEigenvalueMagnitudes(g, dt);
    // Simulate the closed loop with zero reference: |x_k|^(1/k) tends to the spectral radius
    // (power iteration: renormalise each step and accumulate the log growth).
    State x(0.05, 0.1, 0.0);
    const int K = 4000, K0 = 1000;
    double log_growth = 0;
    for (int k = 0; k < K; ++k) {
      x = integrate(x, g.jerk(x, Eigen::VectorXd::Zero(N)), dt);
      if (k >= K0) log_growth += std::log(x.norm());
      x /= x.norm();
    }
    const double rate = std::exp(log_growth / (K - K0));
    EXPECT_NEAR(rate, mags[0], 2e-3) << "T=" << T << " N=" << N << " dt=" << dt;
    EXPECT_LT(mags[0], 1.0);
  }
}

TEST(Preview, ShortHorizonIsUnstable) {
  // Section III: stability depends on the horizon length N T at R/Q = 1e-6; a short horizon fails.
  LipmParams lp;
  PreviewGains g(lp, PreviewParams{0.005, 20, 1e-6});  // N T = 0.1 s
  const auto mags = closedLoopEigenvalueMagnitudes(g, 0.005);
  EXPECT_GT(mags[0], 1.0);
  // An unstable closed loop also diverges in simulation.
  State x(0.01, 0.0, 0.0);
  for (int k = 0; k < 2000; ++k) x = integrate(x, g.jerk(x, Eigen::VectorXd::Zero(20)), 0.005);
  EXPECT_GT(x.norm(), 1.0);
}

TEST(Preview, BadParamsThrowWithField) {
  LipmParams lp;
  try {
    PreviewGains g(lp, PreviewParams{0.005, 0, 1e-6});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("preview.N"), std::string::npos);
  }
  EXPECT_THROW(PreviewGains(lp, PreviewParams{-1, 10, 1e-6}), std::invalid_argument);
  EXPECT_THROW(PreviewGains(lp, PreviewParams{0.005, 10, 0.0}), std::invalid_argument);
}

}  // namespace
}  // namespace walk::lipm
