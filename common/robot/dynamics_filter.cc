#include "common/robot/dynamics_filter.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>
#include <sstream>
#include <stdexcept>

namespace walk::robot {
namespace {

// n = a / b when it is a whole number >= 1 (to 1e-6), else 0.
int wholeRatio(double a, double b) {
  if (!(a > 0.0) || !(b > 0.0) || !std::isfinite(a) || !std::isfinite(b)) return 0;
  const double r = a / b;
  const long n = std::lround(r);
  return n >= 1 && std::abs(r - static_cast<double>(n)) < 1e-6 ? static_cast<int>(n) : 0;
}

void validate(const DynamicsFilterSettings& s, double dt) {
  std::ostringstream os;
  if (wholeRatio(s.period, dt) == 0)
    os << "dynamics filter: period " << s.period << " s must be a whole number of control periods (" << dt << " s)";
  else if (wholeRatio(s.preview, s.period) == 0 || wholeRatio(s.preview, s.period) > 2000)
    os << "dynamics filter: preview " << s.preview << " s must be a whole number (1 to 2000) of periods (" << s.period
       << " s)";
  else if (!(s.r_over_q > 0.0) || !std::isfinite(s.r_over_q))
    os << "dynamics filter: R/Q " << s.r_over_q << " must be > 0";
  else if (!(s.warmup >= 0.0) || !std::isfinite(s.warmup))
    os << "dynamics filter: warmup " << s.warmup << " s must be >= 0";
  else if (!(s.max_correction > 0.0))
    os << "dynamics filter: max_correction " << s.max_correction << " m must be > 0";
  else if (!(s.max_error > 0.0))
    os << "dynamics filter: max_error " << s.max_error << " m must be > 0";
  else if (!(s.com_height > 0.0) || !std::isfinite(s.com_height))
    os << "dynamics filter: com_height " << s.com_height << " m must be > 0";
  else if (!(s.residual_gain >= 0.0 && s.residual_gain <= 1.0))
    os << "dynamics filter: residual_gain " << s.residual_gain << " must be in [0, 1]";
  else if (!(s.residual_time >= 0.0) || !std::isfinite(s.residual_time))
    os << "dynamics filter: residual_time " << s.residual_time << " s must be > 0 (or 0: the default)";
  if (!os.str().empty()) throw std::invalid_argument(os.str());
}

}  // namespace

DynamicsFilter::DynamicsFilter(const DynamicsFilterSettings& settings, const lipm::LipmParams& lipm, double dt)
    : settings_(settings), dt_(dt), h_over_g_(lipm.hOverG()) {
  lipm.validate();
  validate(settings, dt);
  n_ = wholeRatio(settings.preview, settings.period);
  // The cart-table model over one period, its CoP output, and the discrete Riccati equation
  // P = A'PA - A'PB (R + B'PB)^-1 B'PA + C'QC (Q = 1, R = R/Q), iterated to its fixed point.
  const Eigen::Matrix3d a = lipm::transitionMatrix(settings.period);
  const Eigen::Vector3d b = lipm::jerkInputVector(settings.period);
  const Eigen::RowVector3d c(1.0, 0.0, -h_over_g_);
  const double r = settings.r_over_q;
  Eigen::Matrix3d p = c.transpose() * c;
  bool converged = false;
  for (int it = 0; it < 100000 && !converged; ++it) {
    const double s = r + b.dot(p * b);
    const Eigen::RowVector3d pb_a = (p * b).transpose() * a;  // B'PA
    const Eigen::Matrix3d next = a.transpose() * p * a - pb_a.transpose() * pb_a / s + c.transpose() * c;
    converged = (next - p).norm() <= 1e-12 * next.norm();
    p = next;
  }
  if (!converged || !p.allFinite())
    throw std::invalid_argument("dynamics filter: the Riccati iteration did not converge (R/Q " +
                                std::to_string(r) + ")");
  const double s = r + b.dot(p * b);
  k_ = (p * b).transpose() * a / s;
  const Eigen::Matrix3d ac = a - b * k_;
  radius_ = ac.eigenvalues().cwiseAbs().maxCoeff();
  // f_j = (R + B'PB)^-1 B' (Ac')^(j-1) C'Q
  f_.resize(n_);
  Eigen::Vector3d g = c.transpose();
  for (int j = 0; j < n_; ++j) {
    f_(j) = b.dot(g) / s;
    g = ac.transpose() * g;
  }
  // Past the window the reference is taken to stay at its last sample: the gains of the samples
  // beyond (a geometric tail, |eigenvalues of Ac| < 1) go onto the last one. Without it a window of
  // 0.8 s holds a CoM at rest 13% short of a constant reference (sum f < K's first entry).
  for (int j = 0; j < 100000 && g.norm() > 1e-15 * c.norm(); ++j) {
    f_(n_ - 1) += b.dot(g) / s;
    g = ac.transpose() * g;
  }
  per_ = wholeRatio(settings.period, dt);
  warmup_ticks_ = static_cast<int>(std::lround(settings.warmup / dt));
  s_.window.assign(static_cast<std::size_t>(n_), Eigen::Vector2d::Zero());
  s_.recent.assign(static_cast<std::size_t>(n_ * per_ + 1), Eigen::Vector2d::Zero());
  zref_x_.resize(n_);
  zref_y_.resize(n_);
  // Sample i of the window is for (i + 1) periods ahead.
  fade_.resize(n_);
  const double fade_time = settings.residual_time > 0.0 ? settings.residual_time : settings.lookahead ? 0.05 : 0.02;
  for (int i = 0; i < n_; ++i) fade_(i) = std::exp(-(i + 1) * settings.period / fade_time);
  reset();
}

void DynamicsFilter::reset() {
  s_.x.setZero();
  s_.y.setZero();
  s_.jerk.setZero();
  s_.bias.setZero();
  for (auto& w : s_.window) w.setZero();
  for (auto& r : s_.recent) r.setZero();
  s_.head = s_.recent_head = s_.phase = 0;
  s_.ticks = s_.rejected = 0;
  out_ = ComCorrection();
}

void DynamicsFilter::save(State& s) const { s = s_; }
void DynamicsFilter::restore(const State& s) { s_ = s; }

void DynamicsFilter::observe(const Eigen::Vector2d& residual) {
  if (settings_.residual_gain <= 0.0) return;
  if (!residual.allFinite() || residual.cwiseAbs().maxCoeff() > settings_.max_error) return;
  // The uncorrected motion's error now, to first order: the corrected reference's residual less
  // what the correction's own cart-table CoP put there; its difference from what the lookahead
  // foresaw for now is what the window has missed.
  const Eigen::Vector2d missed = residual - out_.cop - errorNow();
  s_.bias = (1.0 - settings_.residual_gain) * s_.bias + settings_.residual_gain * missed;
  for (int a = 0; a < 2; ++a) s_.bias(a) = std::clamp(s_.bias(a), -settings_.max_error, settings_.max_error);
}

Eigen::Vector2d DynamicsFilter::errorNow() const { return s_.recent[static_cast<std::size_t>(s_.recent_head)]; }

const ComCorrection& DynamicsFilter::tick(const Eigen::Vector2d& error) {
  Eigen::Vector2d e = error;
  if (!e.allFinite() || e.cwiseAbs().maxCoeff() > settings_.max_error) {
    e.setZero();
    ++s_.rejected;
  }
  if (s_.ticks < warmup_ticks_) e.setZero();
  ++s_.ticks;
  // The per-tick history: after this, its oldest entry is the sample for this tick's time.
  s_.recent[static_cast<std::size_t>(s_.recent_head)] = e;
  s_.recent_head = (s_.recent_head + 1) % static_cast<int>(s_.recent.size());
  if (s_.phase == 0) {
    // The window slides by one period: the sample for now leaves, e (now + N period) enters.
    s_.window[static_cast<std::size_t>(s_.head)] = e;
    s_.head = (s_.head + 1) % n_;
    for (int i = 0; i < n_; ++i) {
      const Eigen::Vector2d w = s_.window[static_cast<std::size_t>((s_.head + i) % n_)] + fade_(i) * s_.bias;
      zref_x_(i) = -w.x();
      zref_y_(i) = -w.y();
    }
    s_.jerk = Eigen::Vector2d(-k_.dot(s_.x) + f_.dot(zref_x_), -k_.dot(s_.y) + f_.dot(zref_y_));
  }
  s_.phase = (s_.phase + 1) % per_;
  out_.position = Eigen::Vector2d(s_.x(0), s_.y(0));
  out_.velocity = Eigen::Vector2d(s_.x(1), s_.y(1));
  out_.acceleration = Eigen::Vector2d(s_.x(2), s_.y(2));
  out_.cop = out_.position - h_over_g_ * out_.acceleration;
  s_.x = lipm::integrate(s_.x, s_.jerk.x(), dt_);
  s_.y = lipm::integrate(s_.y, s_.jerk.y(), dt_);
  // A guard against a runaway (a bad sample stream): the correction stays within max_correction.
  const double m = settings_.max_correction;
  for (lipm::State* a : {&s_.x, &s_.y})
    if (std::abs((*a)(0)) > m) {
      (*a)(0) = std::copysign(m, (*a)(0));
      (*a)(1) = (*a)(2) = 0.0;
    }
  return out_;
}

}  // namespace walk::robot

namespace walk::robot {

bool NominalCom::at(double t, lipm::State& xs, lipm::State& ys) const {
  if (x.empty()) return false;
  const double u = std::max(t, 0.0) / period;
  const std::size_t i = static_cast<std::size_t>(u);
  if (i + 1 >= x.size()) {
    xs = lipm::State(x.back()(0), 0.0, 0.0);
    ys = lipm::State(y.back()(0), 0.0, 0.0);
    return true;
  }
  const double dt = t - static_cast<double>(i) * period;
  xs = lipm::integrate(x[i], jerk[i].x(), dt);
  ys = lipm::integrate(y[i], jerk[i].y(), dt);
  return true;
}

NominalCom DynamicsFilter::track(const std::vector<Eigen::Vector2d>& cop) const {
  NominalCom c;
  c.period = settings_.period;
  if (cop.empty()) return c;
  const Eigen::Matrix3d a = lipm::transitionMatrix(settings_.period);
  const Eigen::Vector3d b = lipm::jerkInputVector(settings_.period);
  const std::size_t n = cop.size();
  lipm::State x(cop[0].x(), 0, 0), y(cop[0].y(), 0, 0);
  c.x.reserve(n);
  c.y.reserve(n);
  c.jerk.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    double rx = 0.0, ry = 0.0;
    for (int j = 0; j < n_; ++j) {
      const Eigen::Vector2d& r = cop[std::min(n - 1, i + 1 + static_cast<std::size_t>(j))];
      rx += f_(j) * r.x();
      ry += f_(j) * r.y();
    }
    const Eigen::Vector2d u(-k_.dot(x) + rx, -k_.dot(y) + ry);
    c.x.push_back(x);
    c.y.push_back(y);
    c.jerk.push_back(u);
    x = a * x + b * u.x();
    y = a * y + b * u.y();
  }
  return c;
}

}  // namespace walk::robot
