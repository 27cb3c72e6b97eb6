#include "common/lipm/mpc.hpp"

#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "common/lipm/prediction.hpp"

namespace walk::lipm {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

bool finite(const State& s) { return s.allFinite(); }

// Row of the CoP prediction at time tau (from now) on a horizon with interval lengths d[0..n-1]:
// z(tau) = px . xhat + pu . jerks. Setup-only.
void predictRowAt(const LipmParams& p, const std::vector<double>& d, double tau, Eigen::Ref<Eigen::RowVector3d> px,
                  Eigen::Ref<Eigen::RowVectorXd> pu) {
  const int n = static_cast<int>(d.size());
  Eigen::Matrix3d Sx = Eigen::Matrix3d::Identity();
  Eigen::MatrixXd Su = Eigen::MatrixXd::Zero(3, n);
  double t = 0.0;
  for (int i = 0; i < n; ++i) {
    const double len = std::min(d[static_cast<std::size_t>(i)], tau - t);
    if (len <= 1e-12) break;
    const Eigen::Matrix3d A = transitionMatrix(len);
    Sx = A * Sx;
    Su = A * Su;
    Su.col(i) += jerkInputVector(len);
    t += len;
    if (len < d[static_cast<std::size_t>(i)]) break;
  }
  const Eigen::RowVector3d C = copRow(p);
  px = C * Sx;
  pu = C * Su;
}
}  // namespace

const char* to_string(Scheme s) {
  switch (s) {
    case Scheme::Tracking: return "tracking";
    case Scheme::Preview: return "preview";
    case Scheme::Qp: return "qp";
    case Scheme::Adaptive: return "adaptive";
  }
  return "unknown";
}

Scheme parseScheme(const std::string& name) {
  if (name == "tracking") return Scheme::Tracking;
  if (name == "preview") return Scheme::Preview;
  if (name == "qp") return Scheme::Qp;
  if (name == "adaptive") return Scheme::Adaptive;
  throw std::invalid_argument("unknown scheme '" + name + "': expected tracking, preview, qp or adaptive");
}

const char* to_string(MpcStatus s) {
  switch (s) {
    case MpcStatus::Ok: return "ok";
    case MpcStatus::Relaxed: return "relaxed";
    case MpcStatus::InvalidInput: return "invalid_input";
    case MpcStatus::NoSchedule: return "no_schedule";
    case MpcStatus::Failed: return "failed";
  }
  return "unknown";
}

MpcParams MpcParams::defaults(Scheme s) {
  MpcParams p;
  p.scheme = s;
  if (s == Scheme::Qp) {
    p.T = 0.1;
    p.N = 16;
  } else if (s == Scheme::Adaptive) {
    // The qp scheme's 1.6 s horizon on a finer grid: with T = 0.1 s the CoP, cubic and continuous
    // on each interval, cannot move between the feet fast enough to use the last 15-25% of the
    // physical push limit (README, adaptive sweep).
    p.T = 0.05;
    p.N = 32;
  } else {
    p.T = 0.005;
    p.N = 300;
  }
  return p;
}

void MpcParams::validate() const {
  lipm.validate();
  std::ostringstream os;
  if (!std::isfinite(control_period) || control_period < 1e-4 || control_period > 0.1)
    os << "mpc.control_period = " << control_period << " s out of range [1e-4, 0.1] s";
  else if (!std::isfinite(inset) || inset < 0.0 || inset > 0.1)
    os << "mpc.inset = " << inset << " m out of range [0, 0.1] m";
  if (!os.str().empty()) throw std::invalid_argument(os.str());
  if (scheme == Scheme::Qp || scheme == Scheme::Adaptive) {
    if (scheme == Scheme::Adaptive) limits.validate();
    if (!std::isfinite(T) || T < control_period - 1e-12 || T > 0.5)
      os << "mpc.T = " << T << " s out of range [control_period, 0.5] s for the qp scheme";
    else if (N < 2 || N > 200)
      os << "mpc.N = " << N << " out of range [2, 200] for the qp scheme";
    else if (std::fabs(T / control_period - std::round(T / control_period)) > 1e-6)
      os << "mpc.T = " << T << " s must be a whole multiple of control_period = " << control_period << " s";
    else if (N * T > 10.0)
      os << "qp horizon N*T = " << N * T << " s exceeds 10 s";
    else if (plant_period < 0.0 || (plant_period > 0.0 && (plant_period > control_period + 1e-12 ||
             std::fabs(control_period / plant_period - std::round(control_period / plant_period)) > 1e-6)))
      os << "mpc.plant_period = " << plant_period << " s must be 0 or divide control_period = " << control_period << " s";
    if (!os.str().empty()) throw std::invalid_argument(os.str());
  } else {
    PreviewParams{T, N, r_over_q}.validate();
  }
}

struct Mpc::QpAxis {
  QpAxis(int n, int m, qp::Settings s)
      : solver(n, m, (s.check_matrix = false, s)), C(Eigen::MatrixXd::Zero(m, n)), g(Eigen::VectorXd::Zero(n)), lb(m), ub(m), lb0(m), ub0(m) {
    solver.setHessian(Eigen::MatrixXd::Identity(n, n));
  }
  qp::DenseQp solver;
  Eigen::MatrixXd C;
  Eigen::VectorXd g, lb, ub, lb0, ub0;
};

Mpc::Mpc(const MpcParams& params) : params_(params) {
  params_.validate();
  const bool grid = params_.scheme == Scheme::Qp || params_.scheme == Scheme::Adaptive;
  const int n_h = grid ? params_.N + 1 : std::min(params_.N, 30) + 1;
  horizon_.t.assign(static_cast<std::size_t>(n_h), 0.0);
  horizon_.x.assign(static_cast<std::size_t>(n_h), State::Zero());
  horizon_.y.assign(static_cast<std::size_t>(n_h), State::Zero());
  horizon_.cop_x.assign(static_cast<std::size_t>(n_h), 0.0);
  horizon_.cop_y.assign(static_cast<std::size_t>(n_h), 0.0);
  if (params_.scheme == Scheme::Qp) {
    buildQpTables();
  } else if (params_.scheme == Scheme::Adaptive) {
    AdaptiveParams ap;
    ap.lipm = params_.lipm;
    ap.limits = params_.limits;
    ap.weights = params_.adaptive;
    ap.T = params_.T;
    ap.N = params_.N;
    ap.control_period = params_.control_period;
    ap.plant_period = params_.plant_period > 0.0 ? params_.plant_period : params_.control_period;
    ap.inset = params_.inset;
    ap.qp = params_.qp;
    adaptive_ = std::make_unique<AdaptiveMpc>(ap);
  } else {
    gains_ = std::make_unique<PreviewGains>(params_.lipm, PreviewParams{params_.T, params_.N, params_.r_over_q});
    zref_x_.resize(params_.N);
    preview_err_.resize(params_.N, 2);
    preview_jerks_.resize(params_.N, 2);
    zref_y_.resize(params_.N);
  }
}

Mpc::~Mpc() = default;

int Mpc::constraintRows() const { return rows_; }
const qp::DenseQp* Mpc::solver(Axis a) const {
  if (!qx_) return nullptr;
  return a == Axis::X ? &qx_->solver : &qy_->solver;
}
const Eigen::MatrixXd& Mpc::lastC(Axis a) const { return a == Axis::X ? qx_->C : qy_->C; }
const Eigen::VectorXd& Mpc::lastLb(Axis a) const { return a == Axis::X ? qx_->lb : qy_->lb; }
const Eigen::VectorXd& Mpc::lastUb(Axis a) const { return a == Axis::X ? qx_->ub : qy_->ub; }

void Mpc::buildQpTables() {
  const int N = params_.N;
  M_ = static_cast<int>(std::lround(params_.T / params_.control_period));
  const int n_fine = M_ - 1;
  const int n_mid = params_.midpoint_constraints ? N - 1 : 0;
  const int n_sub = params_.plant_period > 0.0
                        ? static_cast<int>(std::lround(params_.control_period / params_.plant_period)) - 1
                        : 0;
  lrows_ = N + n_fine + n_mid + n_sub;
  // Solver rows: the N grid samples, one row for the first interval (its fine and plant-tick rows
  // depend on the first jerk alone, so together they are one interval on it), the midpoints.
  rows_ = N + 1 + n_mid;
  const double dt = params_.control_period, T = params_.T;
  px_.resize(static_cast<std::size_t>(M_));
  pu_.resize(static_cast<std::size_t>(M_));
  tau_.resize(static_cast<std::size_t>(M_));
  slot_kind_.resize(static_cast<std::size_t>(M_));
  sqrtT0_.resize(static_cast<std::size_t>(M_));
  for (int p = 0; p < M_; ++p) {
    const double T0 = (M_ - p) * dt;
    std::vector<double> d;
    d.reserve(static_cast<std::size_t>(N));
    d.push_back(T0);
    while (static_cast<int>(d.size()) < N) d.push_back(T);
    auto& Px = px_[static_cast<std::size_t>(p)];
    auto& Pu = pu_[static_cast<std::size_t>(p)];
    auto& tau = tau_[static_cast<std::size_t>(p)];
    auto& kind = slot_kind_[static_cast<std::size_t>(p)];
    Px = Eigen::MatrixXd::Zero(lrows_, 3);
    Pu = Eigen::MatrixXd::Zero(lrows_, N);
    tau = Eigen::VectorXd::Constant(lrows_, kNaN);
    kind = Eigen::VectorXi::Zero(lrows_);
    int r = 0;
    for (int i = 0; i < N; ++i, ++r) tau(r) = T0 + i * T;
    for (int f = 0; f < n_fine; ++f, ++r) {
      kind(r) = 1;
      const int q = f + 1;  // tick position inside the interval
      if (q > p) tau(r) = (q - p) * dt;
    }
    for (int i = 1; i <= n_mid; ++i, ++r) {
      kind(r) = 2;
      tau(r) = T0 + (i - 0.5) * T;
    }
    for (int m = 1; m <= n_sub; ++m, ++r) {
      kind(r) = 3;
      tau(r) = m * params_.plant_period;
    }
    for (r = 0; r < lrows_; ++r) {
      if (std::isnan(tau(r))) continue;
      Eigen::RowVector3d rx;
      Eigen::RowVectorXd ru(N);
      predictRowAt(params_.lipm, d, tau(r), rx, ru);
      Px.row(r) = rx;
      Pu.row(r) = ru;
    }
    // Scaled variables y_i = sqrt(d_i) j_i: cost sum d_i j_i^2 = |y|^2.
    for (int i = 0; i < N; ++i) Pu.col(i) /= std::sqrt(d[static_cast<std::size_t>(i)]);
    sqrtT0_[static_cast<std::size_t>(p)] = std::sqrt(T0);
  }
  qx_ = std::make_unique<QpAxis>(N, rows_, params_.qp);
  qy_ = std::make_unique<QpAxis>(N, rows_, params_.qp);
  row_slot_.assign(static_cast<std::size_t>(lrows_), 0);
  first_c_.assign(static_cast<std::size_t>(n_fine + n_sub), 0.0);
  first_lo_x_ = first_hi_x_ = first_lo_y_ = first_hi_y_ = first_c_;
  col_slot_.assign(static_cast<std::size_t>(N), 0);
}

void Mpc::setSchedule(const SupportSchedule& schedule, const State& x0, const State& y0) {
  const std::string err = SupportSchedule::check(schedule.phases());
  if (!err.empty()) throw std::invalid_argument(err);
  if (!finite(x0) || !finite(y0)) throw std::invalid_argument("initial CoM state must be finite");
  schedule_ = schedule;
  have_schedule_ = true;
  if (qx_) {
    qx_->solver.resetWarmStart();
    qy_->solver.resetWarmStart();
  }
  if (adaptive_) adaptive_->setSchedule(schedule_);
  if (params_.scheme != Scheme::Tracking) return;
  // Tracking: the whole trajectory once, by preview control on the model, before walking.
  const double dt = params_.control_period;
  const auto K = static_cast<std::size_t>(std::ceil((schedule_.endTime() + 2.0) / dt)) + 1;
  track_jx_.assign(K, 0.0);
  track_jy_.assign(K, 0.0);
  track_x_.assign(K + 1, State::Zero());
  track_y_.assign(K + 1, State::Zero());
  State x = x0, y = y0;
  for (std::size_t k = 0; k < K; ++k) {
    track_x_[k] = x;
    track_y_[k] = y;
    const double t = static_cast<double>(k) * dt;
    for (int i = 0; i < params_.N; ++i) {
      const Box& b = schedule_.boundsAt(t + (i + 1) * params_.T);
      zref_x_(i) = 0.5 * (b.x_min + b.x_max);
      zref_y_(i) = 0.5 * (b.y_min + b.y_max);
    }
    track_jx_[k] = gains_->jerk(x, zref_x_);
    track_jy_[k] = gains_->jerk(y, zref_y_);
    x = integrate(x, track_jx_[k], dt);
    y = integrate(y, track_jy_[k], dt);
  }
  track_x_[K] = x;
  track_y_[K] = y;
}

MpcStatus Mpc::step(std::int64_t tick, const State& xs, const State& ys, MpcResult& out) {
  const auto t_begin = std::chrono::steady_clock::now();
  solve_end_ = {};
  MpcStatus st;
  if (!have_schedule_) {
    st = MpcStatus::NoSchedule;
  } else if (tick < 0 || (params_.scheme != Scheme::Tracking && (!finite(xs) || !finite(ys)))) {
    st = MpcStatus::InvalidInput;
  } else {
    switch (params_.scheme) {
      case Scheme::Tracking: st = stepTracking(tick, out); break;
      case Scheme::Preview: st = stepPreview(tick, xs, ys, out); break;
      case Scheme::Adaptive: st = stepAdaptive(tick, xs, ys, out); break;
      default: st = stepQp(tick, xs, ys, out); break;
    }
  }
  if (st == MpcStatus::InvalidInput || st == MpcStatus::NoSchedule) {
    out.jerk_x = out.jerk_y = 0.0;
    out.iterations = out.active_constraints = 0;
  }
  out.status = st;
  const auto t_end = std::chrono::steady_clock::now();
  const auto t_solve = solve_end_ == std::chrono::steady_clock::time_point{} ? t_end : solve_end_;
  out.solve_us = std::chrono::duration<double, std::micro>(t_solve - t_begin).count();
  out.step_us = std::chrono::duration<double, std::micro>(t_end - t_begin).count();
  return st;
}

MpcStatus Mpc::stepTracking(std::int64_t tick, MpcResult& out) {
  const std::size_t k = std::min(static_cast<std::size_t>(tick), track_jx_.size() - 1);
  out.jerk_x = track_jx_[k];
  out.jerk_y = track_jy_[k];
  out.next_x = track_x_[k + 1];
  out.next_y = track_y_[k + 1];
  out.iterations = out.active_constraints = 0;
  if (params_.predict_horizon) {
    const int out_n = static_cast<int>(horizon_.t.size()) - 1;
    const auto step = static_cast<std::size_t>(
        std::max(1L, std::lround(params_.N * params_.T / out_n / params_.control_period)));
    for (int o = 0; o <= out_n; ++o) {
      const std::size_t kk = std::min(k + static_cast<std::size_t>(o) * step, track_x_.size() - 1);
      horizon_.t[static_cast<std::size_t>(o)] = static_cast<double>(kk) * params_.control_period;
      horizon_.x[static_cast<std::size_t>(o)] = track_x_[kk];
      horizon_.y[static_cast<std::size_t>(o)] = track_y_[kk];
      horizon_.cop_x[static_cast<std::size_t>(o)] = cop(params_.lipm, track_x_[kk]);
      horizon_.cop_y[static_cast<std::size_t>(o)] = cop(params_.lipm, track_y_[kk]);
    }
    horizon_.size = out_n + 1;
  }
  return MpcStatus::Ok;
}

MpcStatus Mpc::stepPreview(std::int64_t tick, const State& xs, const State& ys, MpcResult& out) {
  const double t = static_cast<double>(tick) * params_.control_period;
  for (int i = 0; i < params_.N; ++i) {
    const Box& b = schedule_.boundsAt(t + (i + 1) * params_.T);
    zref_x_(i) = 0.5 * (b.x_min + b.x_max);
    zref_y_(i) = 0.5 * (b.y_min + b.y_max);
  }
  out.jerk_x = gains_->jerk(xs, zref_x_);
  out.jerk_y = gains_->jerk(ys, zref_y_);
  out.next_x = integrate(xs, out.jerk_x, params_.control_period);
  out.next_y = integrate(ys, out.jerk_y, params_.control_period);
  out.iterations = out.active_constraints = 0;
  solve_end_ = std::chrono::steady_clock::now();
  if (params_.predict_horizon) {
    // The open-loop plan of (11), sampled on at most horizon_.t.size() - 1 points.
    const int out_n = static_cast<int>(horizon_.t.size()) - 1;
    const int every = std::max(1, (params_.N + out_n - 1) / out_n);
    State x = xs, y = ys;
    horizon_.t[0] = t;
    horizon_.x[0] = x;
    horizon_.y[0] = y;
    horizon_.cop_x[0] = cop(params_.lipm, x);
    horizon_.cop_y[0] = cop(params_.lipm, y);
    int o = 0;
    // The whole jerk sequence of (11) at once, both axes: J = -K (Px xhat - Zref). One pass over
    // K (N x N; N = 300 for the paper's preview), no allocation.
    preview_err_.col(0).noalias() = gains_->Px() * Eigen::Vector3d(xs);
    preview_err_.col(1).noalias() = gains_->Px() * Eigen::Vector3d(ys);
    preview_err_.col(0) -= zref_x_;
    preview_err_.col(1) -= zref_y_;
    // Two matrix-vector products (a matrix-matrix one would allocate GEMM blocking space).
    preview_jerks_.col(0).noalias() = gains_->K() * preview_err_.col(0);
    preview_jerks_.col(1).noalias() = gains_->K() * preview_err_.col(1);
    for (int i = 0; i < params_.N; ++i) {
      x = integrate(x, -preview_jerks_(i, 0), params_.T);
      y = integrate(y, -preview_jerks_(i, 1), params_.T);
      if ((i + 1) % every == 0 && o + 1 <= out_n) {
        ++o;
        horizon_.t[static_cast<std::size_t>(o)] = t + (i + 1) * params_.T;
        horizon_.x[static_cast<std::size_t>(o)] = x;
        horizon_.y[static_cast<std::size_t>(o)] = y;
        horizon_.cop_x[static_cast<std::size_t>(o)] = cop(params_.lipm, x);
        horizon_.cop_y[static_cast<std::size_t>(o)] = cop(params_.lipm, y);
      }
    }
    horizon_.size = o + 1;
  }
  return MpcStatus::Ok;
}

MpcStatus Mpc::stepQp(std::int64_t tick, const State& xs, const State& ys, MpcResult& out) {
  const int N = params_.N;
  const int p = static_cast<int>(tick % M_);
  const std::int64_t base = tick / M_;  // absolute index of the current interval
  const double t = static_cast<double>(tick) * params_.control_period;
  const auto& Px = px_[static_cast<std::size_t>(p)];
  const auto& Pu = pu_[static_cast<std::size_t>(p)];
  const auto& tau = tau_[static_cast<std::size_t>(p)];
  const int n_fine = M_ - 1;
  const int n_sub = params_.plant_period > 0.0
                        ? static_cast<int>(std::lround(params_.control_period / params_.plant_period)) - 1
                        : 0;
  const int n_mid = rows_ - N - 1;
  // Circular slots keep each grid point's row and each interval's variable at a fixed index from
  // tick to tick, so the warm-start active set stays meaningful when the grid advances.
  for (int i = 0; i < N; ++i) col_slot_[static_cast<std::size_t>(i)] = static_cast<int>((base + i) % N);
  int r = 0;
  for (int i = 0; i < N; ++i, ++r) row_slot_[static_cast<std::size_t>(r)] = static_cast<int>((base + i) % N);
  for (int f = 0; f < n_fine; ++f, ++r) row_slot_[static_cast<std::size_t>(r)] = -1;
  for (int i = 1; i <= n_mid; ++i, ++r)
    row_slot_[static_cast<std::size_t>(r)] = N + 1 + static_cast<int>((base + i) % n_mid);
  for (int m = 0; m < n_sub; ++m, ++r) row_slot_[static_cast<std::size_t>(r)] = -1;

  double last_t = kNaN;
  Box box;
  n_first_ = 0;
  const int c0 = col_slot_[0];
  for (r = 0; r < lrows_; ++r) {
    const int s = row_slot_[static_cast<std::size_t>(r)];
    if (std::isnan(tau(r))) continue;
    const double ts = t + tau(r);
    if (ts != last_t) {
      box = schedule_.sampleBounds(ts, 1e-7).inset(params_.inset);
      last_t = ts;
    }
    const double ox = Px.row(r).dot(xs), oy = Px.row(r).dot(ys);
    if (s < 0) {
      // A first-interval row: c y0 in [lo, hi].
      const auto f = static_cast<std::size_t>(n_first_++);
      first_c_[f] = Pu(r, 0);
      first_lo_x_[f] = box.x_min - ox;
      first_hi_x_[f] = box.x_max - ox;
      first_lo_y_[f] = box.y_min - oy;
      first_hi_y_[f] = box.y_max - oy;
      continue;
    }
    for (int i = 0; i < N; ++i) {
      const double v = Pu(r, i);
      qx_->C(s, col_slot_[static_cast<std::size_t>(i)]) = v;
      qy_->C(s, col_slot_[static_cast<std::size_t>(i)]) = v;
    }
    qx_->lb0(s) = box.x_min - ox;
    qx_->ub0(s) = box.x_max - ox;
    qy_->lb0(s) = box.y_min - oy;
    qy_->ub0(s) = box.y_max - oy;
  }
  for (auto* q : {qx_.get(), qy_.get()}) {
    q->C.row(N).setZero();
    q->C(N, c0) = 1.0;
  }
  // The first-interval interval on y0 for a bound widening delta; false if empty.
  auto firstBounds = [&](bool axis_x, double delta, double& lo, double& hi) {
    lo = -kInf;
    hi = kInf;
    const auto& L = axis_x ? first_lo_x_ : first_lo_y_;
    const auto& U = axis_x ? first_hi_x_ : first_hi_y_;
    for (int f = 0; f < n_first_; ++f) {
      const auto i = static_cast<std::size_t>(f);
      const double a = (L[i] - delta) / first_c_[i], b = (U[i] + delta) / first_c_[i];
      lo = std::max(lo, std::min(a, b));
      hi = std::min(hi, std::max(a, b));
    }
    return lo <= hi;
  };

  MpcStatus status = MpcStatus::Ok;
  out.relaxed_by = 0.0;
  out.iterations = 0;
  out.active_constraints = 0;
  auto solveAxis = [&](QpAxis& q, bool axis_x, qp::Status& qs) {
    auto attempt = [&](double delta) {
      q.lb.array() = q.lb0.array() - delta;
      q.ub.array() = q.ub0.array() + delta;
      if (!firstBounds(axis_x, delta, q.lb(N), q.ub(N))) return qp::Status::Infeasible;
      return q.solver.solve(q.g, q.C, q.lb, q.ub);
    };
    qs = attempt(0.0);
    // Infeasible: widen the bounds step by step, spending the safety inset first, so the CoP
    // leaves the inset bounds as little as possible and the feet only when it must.
    const double step0 = params_.inset > 0.0 ? 0.25 * params_.inset : 0.01;
    double delta = step0;
    while (qs == qp::Status::Infeasible && delta <= 16.0 * step0 + 1e-12) {
      q.solver.resetWarmStart();
      qs = attempt(delta);
      if (qs == qp::Status::Solved) {
        status = status == MpcStatus::Failed ? status : MpcStatus::Relaxed;
        out.relaxed_by = std::max(out.relaxed_by, delta);
      }
      delta *= 2.0;
    }
    out.iterations += q.solver.info().iterations;
    out.active_constraints += q.solver.info().active_constraints;
    if (qs != qp::Status::Solved) {
      status = MpcStatus::Failed;
      return false;
    }
    return true;
  };
  const bool okx = solveAxis(*qx_, true, out.qp_status_x);
  const bool oky = solveAxis(*qy_, false, out.qp_status_y);
  const double s0 = sqrtT0_[static_cast<std::size_t>(p)];
  out.jerk_x = okx ? qx_->solver.x()(c0) / s0 : last_jx_;
  out.jerk_y = oky ? qy_->solver.x()(c0) / s0 : last_jy_;
  last_jx_ = out.jerk_x;
  last_jy_ = out.jerk_y;
  out.next_x = integrate(xs, out.jerk_x, params_.control_period);
  out.next_y = integrate(ys, out.jerk_y, params_.control_period);
  solve_end_ = std::chrono::steady_clock::now();
  if (params_.predict_horizon && okx && oky) {
    const double first = (M_ - p) * params_.control_period;
    fillHorizon(t, xs, ys, N, first, [&](int i) {
      const int c = col_slot_[static_cast<std::size_t>(i)];
      return Eigen::Vector2d(qx_->solver.x()(c), qy_->solver.x()(c));
    });
  }
  return status;
}

template <class ScaledJerk>
void Mpc::fillHorizon(double t, const State& xs, const State& ys, int n, double first, const ScaledJerk& y_at) {
  // The QP's variables are y_i = sqrt(d_i) j_i (README, the qp scheme): the jerk over interval i
  // of length d_i (the first one `first`, then T) is y_i / sqrt(d_i), integrated by (3).
  State x = xs, y = ys;
  double th = t;
  horizon_.t[0] = t;
  horizon_.x[0] = x;
  horizon_.y[0] = y;
  horizon_.cop_x[0] = cop(params_.lipm, x);
  horizon_.cop_y[0] = cop(params_.lipm, y);
  for (int i = 0; i < n; ++i) {
    const double d = i == 0 ? first : params_.T;
    const double sd = std::sqrt(d);
    const Eigen::Vector2d v = y_at(i);
    x = integrate(x, v(0) / sd, d);
    y = integrate(y, v(1) / sd, d);
    th += d;
    const auto k = static_cast<std::size_t>(i + 1);
    horizon_.t[k] = th;
    horizon_.x[k] = x;
    horizon_.y[k] = y;
    horizon_.cop_x[k] = cop(params_.lipm, x);
    horizon_.cop_y[k] = cop(params_.lipm, y);
  }
  horizon_.size = n + 1;
}

MpcStatus Mpc::stepAdaptive(std::int64_t tick, const State& xs, const State& ys, MpcResult& out) {
  AdaptiveMpc::Output o;
  adaptive_->step(tick, xs, ys, o);
  out.jerk_x = o.jerk_x;
  out.jerk_y = o.jerk_y;
  out.qp_status_x = o.status_x;
  out.qp_status_y = o.status_y;
  out.iterations = o.iterations;
  out.active_constraints = o.active;
  out.relaxed_by = o.relaxed_by;
  out.next_x = integrate(xs, out.jerk_x, params_.control_period);
  out.next_y = integrate(ys, out.jerk_y, params_.control_period);
  solve_end_ = std::chrono::steady_clock::now();
  const MpcStatus status = !o.ok ? MpcStatus::Failed : o.relaxed_by > 0.0 ? MpcStatus::Relaxed : MpcStatus::Ok;
  if (params_.predict_horizon && o.ok) {
    const auto& vx = adaptive_->solution(Axis::X);
    const auto& vy = adaptive_->solution(Axis::Y);
    fillHorizon(static_cast<double>(tick) * params_.control_period, xs, ys, params_.N, adaptive_->firstInterval(),
                [&](int i) { return Eigen::Vector2d(vx(i), vy(i)); });
  }
  return status;
}

}  // namespace walk::lipm
