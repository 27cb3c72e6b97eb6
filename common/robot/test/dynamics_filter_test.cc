// The dynamics filter's preview controller (robot::DynamicsFilter) against independent
// references: its LQ gains against the paper's receding-horizon gains (11) over a long horizon
// (a batch least-squares solution, lipm::PreviewGains), and its correction's cart-table CoP,
// recomputed here from the correction's position and acceleration, against the error it answers.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/lipm/preview.hpp"
#include "common/robot/dynamics_filter.hpp"

namespace walk::robot {
namespace {

constexpr double kDt = 0.001;

lipm::LipmParams lipm08() {
  lipm::LipmParams l;
  l.gravity = 9.81;
  l.com_height = 0.8;
  return l;
}

TEST(DynamicsFilter, GainsAreTheLongHorizonLimitOfThePapersPreviewGains) {
  DynamicsFilterSettings s;
  s.enabled = true;
  const DynamicsFilter f(s, lipm08(), kDt);
  ASSERT_EQ(f.windowSize(), 320);  // 1.6 s at 5 ms
  EXPECT_LT(f.closedLoopRadius(), 1.0);
  // (11) over N = 2000 intervals (10 s): the receding horizon is then long enough that its first
  // jerk is the infinite-horizon one.
  lipm::PreviewParams p;
  p.T = s.period;
  p.N = 2000;
  p.r_over_q = s.r_over_q;
  const lipm::PreviewGains g(lipm08(), p);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(f.feedbackGain()(i), g.kx()(i), 1e-4 * std::abs(g.kx()(i))) << i;
  for (int j = 0; j + 1 < f.windowSize(); ++j)
    EXPECT_NEAR(f.previewGains()(j), g.ku()(j), 1e-4 * std::abs(g.ku()(0))) << j;
  // The last one carries the reference held past the window: the rest of (11)'s gains.
  EXPECT_NEAR(f.previewGains()(f.windowSize() - 1), g.ku().tail(2000 - f.windowSize() + 1).sum(),
              1e-4 * std::abs(g.ku()(0)));
}

// A swing leg's error, in the shape the robot shows: a bump on x (3 cm, 40 ms wide, at 2 s) and
// a smaller one of the other sign on y.
Eigen::Vector2d bump(double t) {
  const double u = (t - 2.0) / 0.04;
  return Eigen::Vector2d(0.03 * std::exp(-0.5 * u * u), -0.01 * std::exp(-0.5 * u * u));
}

TEST(DynamicsFilter, CorrectionsCopCancelsTheErrorItWasToldOfAhead) {
  DynamicsFilterSettings s;
  s.enabled = true;
  DynamicsFilter f(s, lipm08(), kDt);
  const double hg = 0.8 / 9.81;
  double sq_res = 0.0, sq_err = 0.0, max_res = 0.0;
  Eigen::Vector2d last = Eigen::Vector2d::Zero();
  for (int k = 0; k < 6000; ++k) {
    const double t = k * kDt;
    // At tick k the sample is the error at t + preview.
    const ComCorrection& c = f.tick(bump(t + s.preview));
    const Eigen::Vector2d cop = c.position - hg * c.acceleration;  // the correction's cart-table CoP
    const Eigen::Vector2d res = cop + bump(t);                      // what is left of the error
    if (t > 1.0) {
      sq_res += res.squaredNorm();
      sq_err += bump(t).squaredNorm();
      max_res = std::max(max_res, res.norm());
    }
    // What the lookahead told preview earlier is this tick's error.
    EXPECT_NEAR((f.errorNow() - (t >= s.preview + s.warmup ? bump(t) : Eigen::Vector2d::Zero())).norm(), 0.0, 1e-12)
        << t;
    last = c.position;
  }
  const double ratio = std::sqrt(sq_res / sq_err);
  std::printf("residual RMS %.1f%% of the error's, max %.2f mm of 31.6 mm\n", 100 * ratio, 1e3 * max_res);
  // Measured: 6.6% and 2.2 mm with the defaults (1.6 s, R/Q 1e-6); 0.2% with R/Q 1e-8, which
  // walks the robot less well (README). Without the filter the residual is the error itself.
  EXPECT_LT(ratio, 0.08);
  EXPECT_LT(max_res, 0.0025);
  // And the correction comes back to nothing once the error is over.
  EXPECT_LT(last.norm(), 1e-4);
}

// An error the lookahead does not foresee (the closed loop's own motion: on the robot the
// preview plan's 5 Hz sway after the last landing): a 3 cm, 5 Hz sinusoid on y and a 2 cm bump on
// x, told to the filter only as it happens, through observe(). The reference: a whole model whose
// CoP leaves (1) by exactly that error, the correction acting by the cart-table model, so the
// residual is error + the correction's cart-table CoP, computed here independently of the filter.
struct Unforeseen {
  double start = 1.0, end = 3.0;
  Eigen::Vector2d operator()(double t) const {
    if (t < start || t > end) return Eigen::Vector2d::Zero();
    const double u = (t - 2.0) / 0.04;
    return Eigen::Vector2d(0.02 * std::exp(-0.5 * u * u), 0.03 * std::sin(2 * M_PI * 5.0 * (t - start)));
  }
};

// Runs 5 s; returns the residual's largest |component| and its RMS over the error's, both over
// 1.3-3 s (after the first period), and the correction at the end.
struct Residual {
  double max = 0.0, rms_ratio = 0.0, last = 0.0;
};
Residual residualOfUnforeseen(double gain) {
  DynamicsFilterSettings s;
  s.enabled = true;
  s.residual_gain = gain;
  DynamicsFilter f(s, lipm08(), kDt);
  const Unforeseen error;
  const double hg = 0.8 / 9.81;
  Residual out;
  double sq_res = 0.0, sq_err = 0.0;
  for (int k = 0; k < 5000; ++k) {
    const double t = k * kDt;
    const ComCorrection& c = f.tick(Eigen::Vector2d::Zero());  // the lookahead saw nothing
    const Eigen::Vector2d cop = c.position - hg * c.acceleration;
    const Eigen::Vector2d res = error(t) + cop;
    if (t >= 1.3 && t <= error.end) {
      out.max = std::max(out.max, res.cwiseAbs().maxCoeff());
      sq_res += res.squaredNorm();
      sq_err += error(t).squaredNorm();
    }
    f.observe(res);
    out.last = c.position.norm();
  }
  out.rms_ratio = std::sqrt(sq_res / sq_err);
  return out;
}

TEST(DynamicsFilter, ResidualFeedbackCancelsWhatTheLookaheadDidNotForesee) {
  const Residual off = residualOfUnforeseen(0.0), on = residualOfUnforeseen(1.0);
  std::printf("unforeseen 3 cm at 5 Hz: residual max %.2f mm, RMS %.0f%% of the error's without the feedback; "
              "%.2f mm, %.0f%% with it\n",
              1e3 * off.max, 100 * off.rms_ratio, 1e3 * on.max, 100 * on.rms_ratio);
  EXPECT_NEAR(off.max, 0.03, 1e-4);  // nothing corrected: the error itself
  EXPECT_NEAR(off.rms_ratio, 1.0, 1e-12);
  EXPECT_EQ(off.last, 0.0);
  // Measured 16.9 mm and 55%: about half. The error is known only as it happens (1 ms late), and
  // a cart-table CoP cannot follow a reference it is not told of ahead without lag (it must move
  // the CoM the other way first); the lookahead is what cancels the rest of the error, ahead.
  EXPECT_LT(on.max, 0.6 * 0.03);
  EXPECT_LT(on.rms_ratio, 0.6);
  // Bounded, and back to nothing once the error is over.
  EXPECT_LT(on.last, 1e-4);
}

TEST(DynamicsFilter, BadSamplesCountAsZeroAndBadSettingsNameTheirKey) {
  DynamicsFilterSettings s;
  s.enabled = true;
  s.warmup = 0.0;
  DynamicsFilter f(s, lipm08(), kDt);
  f.tick(Eigen::Vector2d(std::nan(""), 0.0));
  f.tick(Eigen::Vector2d(0.0, 0.5));  // 50 cm: a lookahead gone wrong, not a model error
  EXPECT_EQ(f.rejectedSamples(), 2);
  for (int k = 0; k < 3000; ++k) f.tick(Eigen::Vector2d::Zero());
  EXPECT_EQ(f.correction().position.norm(), 0.0);
  const auto message = [&](DynamicsFilterSettings b) {
    try {
      DynamicsFilter bad(b, lipm08(), kDt);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  DynamicsFilterSettings b = s;
  b.preview = 0.0123;
  EXPECT_NE(message(b).find("preview"), std::string::npos) << message(b);
  b = s;
  b.period = 0.0025;
  EXPECT_NE(message(b).find("period"), std::string::npos) << message(b);
  b = s;
  b.r_over_q = -1.0;
  EXPECT_NE(message(b).find("R/Q"), std::string::npos) << message(b);
}

TEST(DynamicsFilter, RestoredStateRepeatsTheSameTicks) {
  DynamicsFilterSettings s;
  s.enabled = true;
  DynamicsFilter f(s, lipm08(), kDt);
  for (int k = 0; k < 1500; ++k) f.tick(bump(k * kDt + s.preview));
  DynamicsFilter::State saved;
  f.save(saved);
  std::vector<Eigen::Vector2d> a, b;
  for (int k = 1500; k < 1600; ++k) a.push_back(f.tick(bump(k * kDt + s.preview)).position);
  f.restore(saved);
  for (int k = 1500; k < 1600; ++k) b.push_back(f.tick(bump(k * kDt + s.preview)).position);
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i], b[i]) << i;
}

TEST(DynamicsFilter, NominalComOfAStandingCopStaysOverIt) {
  DynamicsFilterSettings s;
  s.enabled = true;
  const DynamicsFilter f(s, lipm08(), kDt);
  // A CoP reference: 1 s over (0, 0), then 2 s over (0.1, -0.05): the CoM ends over it, and its
  // own cart-table CoP follows the reference (the preview controller's tracking).
  std::vector<Eigen::Vector2d> cop(600, Eigen::Vector2d::Zero());
  for (std::size_t i = 200; i < cop.size(); ++i) cop[i] = Eigen::Vector2d(0.1, -0.05);
  const NominalCom c = f.track(cop);
  lipm::State x, y;
  ASSERT_TRUE(c.at(2.9, x, y));
  EXPECT_NEAR(x(0), 0.1, 1e-3);
  EXPECT_NEAR(y(0), -0.05, 1e-3);
  ASSERT_TRUE(c.at(0.5, x, y));
  EXPECT_NEAR(x(0) - 0.8 / 9.81 * x(2), 0.0, 0.01);  // before the move, it leans ahead of it
}

}  // namespace
}  // namespace walk::robot
