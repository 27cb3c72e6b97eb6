#include "common/lipm/adaptive.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace walk::lipm {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kTol = 1e-7;  // [s] a point this close to a phase boundary lies on it

// State rows at time tau (from now) on a horizon with interval lengths d: xhat(tau) = Sx xhat +
// Su jerks (eq. (3) iterated). Setup-only.
void stateAt(const std::vector<double>& d, double tau, Eigen::Matrix3d& Sx, Eigen::MatrixXd& Su) {
  const int n = static_cast<int>(d.size());
  Sx.setIdentity();
  Su.setZero(3, n);
  double t = 0.0;
  for (int i = 0; i < n && tau - t > 1e-12; ++i) {
    const double len = std::min(d[static_cast<std::size_t>(i)], tau - t);
    const Eigen::Matrix3d A = transitionMatrix(len);
    Sx = A * Sx;
    Su = A * Su;
    Su.col(i) += jerkInputVector(len);
    t += len;
  }
}
}  // namespace

// A foot in a phase: known (var < 0, at x/y) or the foothold variable F_var (x/y its value on the
// previous plan, for the centring target).
struct FootRef {
  int var = -1;
  bool left = true;
  double x = 0, y = 0;
  double at(Axis a) const { return a == Axis::X ? x : y; }
};

struct AdaptiveMpc::Timeline {
  struct Phase {
    double t0 = 0, t1 = 0;
    bool single = false;
    FootRef a, b;  // single: a = stance; double: a = older, b = newer
    bool forward = true;
  };
  std::array<Phase, 12> ph;
  int n = 0;
  std::array<double, 3> touchdown{};
  std::array<FootRef, 3> prev{};  // the foot each foothold is placed from
  int used = 0;
  void add(double t0, double t1, bool single, const FootRef& a, const FootRef& b, bool fwd = true) {
    if (n >= static_cast<int>(ph.size())) return;
    ph[static_cast<std::size_t>(n++)] = Phase{t0, t1, single, a, b, fwd};
  }
  // The phase whose bounds hold at ts; on a boundary between single and double support the
  // single support's (the CoP is continuous, and that box is inside the double support's).
  const Phase& at(double ts) const {
    int i = 0;
    while (i + 1 < n && ts >= ph[static_cast<std::size_t>(i)].t1) ++i;
    const Phase& q = ph[static_cast<std::size_t>(i)];
    if (!q.single) {
      if (i > 0 && std::fabs(ts - q.t0) < kTol && ph[static_cast<std::size_t>(i - 1)].single)
        return ph[static_cast<std::size_t>(i - 1)];
      if (i + 1 < n && std::fabs(ts - q.t1) < kTol && ph[static_cast<std::size_t>(i + 1)].single)
        return ph[static_cast<std::size_t>(i + 1)];
    }
    return q;
  }
};

AdaptiveMpc::AdaptiveMpc(const AdaptiveParams& p) : p_(p) {
  p_.lipm.validate();
  p_.limits.validate();
  if (!(p_.T > 0) || p_.N < 2 || p_.N > 100 || !(p_.control_period > 0) ||
      std::fabs(p_.T / p_.control_period - std::round(p_.T / p_.control_period)) > 1e-6)
    throw std::invalid_argument("adaptive: T = " + std::to_string(p_.T) + " s must be a whole multiple of "
                                "control_period and N in [2, 100], got N = " + std::to_string(p_.N));
  if (!(p_.plant_period > 0) ||
      std::fabs(p_.control_period / p_.plant_period - std::round(p_.control_period / p_.plant_period)) > 1e-6)
    throw std::invalid_argument("adaptive: plant_period = " + std::to_string(p_.plant_period) +
                                " s must be > 0 and divide control_period");
  const auto& w = p_.weights;
  if (!(w.jerk > 0) || !(w.centring >= 0) || !(w.footstep > 0) || !(w.timing >= 0) || !(w.hysteresis >= 0) ||
      !(w.freeze >= 0))
    throw std::invalid_argument("adaptive weights: jerk and footstep must be > 0, the others >= 0");
  M_ = static_cast<int>(std::lround(p_.T / p_.control_period));
  N_ = p_.N;
  nv_ = N_ + 3;
  n_sub_ = static_cast<int>(std::lround(p_.control_period / p_.plant_period));
  npts_ = 2 * N_ + n_sub_;
  rows_ = 2 * (npts_ + 1) + 4;
  const double dt = p_.control_period, T = p_.T;
  const double omega = std::sqrt(p_.lipm.gravity / p_.lipm.com_height);
  const Eigen::RowVector3d C = copRow(p_.lipm);
  for (int ph = 0; ph < M_; ++ph) {
    const double T0 = (M_ - ph) * dt;
    std::vector<double> d(static_cast<std::size_t>(N_), T);
    d[0] = T0;
    Eigen::VectorXd tau(npts_);
    for (int k = 0; k < N_; ++k) tau(k) = T0 + k * T;
    tau(N_) = 0.5 * T0;
    for (int i = 1; i < N_; ++i) tau(N_ + i) = T0 + (i - 0.5) * T;
    for (int m = 1; m <= n_sub_; ++m) tau(2 * N_ + m - 1) = m * p_.plant_period;
    Eigen::MatrixXd Px(npts_, 3), Pu(npts_, N_), Su(3, N_);
    Eigen::Matrix3d Sx;
    for (int k = 0; k < npts_; ++k) {
      stateAt(d, tau(k), Sx, Su);
      Px.row(k) = C * Sx;
      Pu.row(k) = C * Su;
    }
    stateAt(d, T0 + (N_ - 1) * T, Sx, Su);
    const Eigen::RowVector3d xi_row(1.0, 1.0 / omega, 0.0);
    Eigen::RowVector3d xpx = xi_row * Sx;
    Eigen::RowVectorXd xpu = xi_row * Su;
    for (int i = 0; i < N_; ++i) {
      const double s = std::sqrt(d[static_cast<std::size_t>(i)]);
      Pu.col(i) /= s;
      xpu(i) /= s;
    }
    // Hessian of gamma |y|^2 + beta |Pu_grid y + e|^2 + delta |F - F_ref|^2 (times 2).
    Eigen::MatrixXd H = Eigen::MatrixXd::Zero(nv_, nv_);
    const auto Pg = Pu.topRows(N_);
    H.topLeftCorner(N_, N_) = 2.0 * (w.jerk * Eigen::MatrixXd::Identity(N_, N_) + w.centring * Pg.transpose() * Pg);
    H.bottomRightCorner(3, 3) = 2.0 * w.footstep * Eigen::Matrix3d::Identity();
    qp::Settings s = p_.qp;
    s.check_matrix = false;
    s.warm_start = false;
    for (auto* v : {&sx_, &sy_}) {
      v->push_back(std::make_unique<qp::DenseQp>(nv_, rows_, s));
      v->back()->setHessian(H);
    }
    px_.push_back(Px);
    pu_.push_back(Pu);
    xi_px_.push_back(xpx);
    xi_pu_.push_back(xpu);
    tau_.push_back(tau);
    sqrtT0_.push_back(std::sqrt(T0));
  }
  Cx_ = Cy_ = Eigen::MatrixXd::Zero(rows_, nv_);
  gx_ = gy_ = Eigen::VectorXd::Zero(nv_);
  lbx_ = ubx_ = lby_ = uby_ = Eigen::VectorXd::Zero(rows_);
  ex_ = ey_ = Eigen::VectorXd::Zero(N_);
  best_x_ = best_y_ = cur_x_ = cur_y_ = Eigen::VectorXd::Zero(nv_);
}

AdaptiveMpc::~AdaptiveMpc() = default;

void AdaptiveMpc::setSchedule(const SupportSchedule& s) {
  const auto& st = s.footsteps();
  if (st.empty()) throw std::invalid_argument("adaptive scheme: the walk has no footsteps to adapt");
  const auto& phases = s.phases();
  const SupportPhase* first_ss = nullptr;
  for (const auto& ph : phases)
    if (ph.stance != Stance::Double) {
      first_ss = &ph;
      break;
    }
  if (!first_ss) throw std::invalid_argument("adaptive scheme: the walk has no single support");
  half_len_ = 0.5 * (first_ss->bounds.x_max - first_ss->bounds.x_min);
  half_wid_ = 0.5 * (first_ss->bounds.y_max - first_ss->bounds.y_min);
  steps_ = st;
  ss_nominal_.clear();
  for (const auto& f : st) ss_nominal_.push_back(f.touchdown_time - f.liftoff_time);
  ds_ = st.size() > 1 ? st[1].liftoff_time - st[0].touchdown_time : p_.limits.double_support;
  // The feet before the first step: the stance foot is the first single support's box centre;
  // the other one fills the rest of the initial double-support box.
  const Box& b0 = phases.front().bounds;
  const Box& bs = first_ss->bounds;
  const double sx = 0.5 * (bs.x_min + bs.x_max), sy = 0.5 * (bs.y_min + bs.y_max);
  const double ox = std::fabs(bs.x_min - b0.x_min) < 1e-9 ? b0.x_max - half_len_ : b0.x_min + half_len_;
  const double oy = std::fabs(bs.y_min - b0.y_min) < 1e-9 ? b0.y_max - half_wid_ : b0.y_min + half_wid_;
  const bool stance_left = first_ss->stance == Stance::Left;
  plan_ = AdaptivePlan{};
  plan_.steps = static_cast<int>(st.size());
  plan_.left = stance_left ? std::array<double, 2>{sx, sy} : std::array<double, 2>{ox, oy};
  plan_.right = stance_left ? std::array<double, 2>{ox, oy} : std::array<double, 2>{sx, sy};
  plan_.liftoff = st[0].liftoff_time;
  plan_.single_support = ss_nominal_[0];
  plan_.next_single_support = ss_nominal_.size() > 1 ? ss_nominal_[1] : 0.0;
  planned_.clear();
  for (const auto& f : st) planned_.push_back({f.x, f.y});
  landed_.assign(st.size(), {0.0, 0.0});
  for (int j = 0; j < 3; ++j)
    if (j < plan_.steps) plan_.footholds[static_cast<std::size_t>(j)] = planned_[static_cast<std::size_t>(j)];
  for (auto& v : sx_) v->resetWarmStart();
  for (auto& v : sy_) v->resetWarmStart();
  last_jx_ = last_jy_ = 0.0;
  have_ = true;
}

void AdaptiveMpc::adaptedFootsteps(std::vector<Footstep>& out) const {
  out.resize(steps_.size());
  const auto cur = static_cast<std::size_t>(std::max(plan_.current_step, 0));
  double next_liftoff = plan_.liftoff;
  for (std::size_t c = 0; c < steps_.size(); ++c) {
    Footstep& f = out[c];
    f = steps_[c];
    f.x = planned_[c][0];
    f.y = planned_[c][1];
    if (c < cur) {
      f.liftoff_time = landed_[c][0];
      f.touchdown_time = landed_[c][1];
      continue;
    }
    const double d = c == cur ? plan_.single_support : c == cur + 1 ? plan_.next_single_support : ss_nominal_[c];
    f.liftoff_time = next_liftoff;
    f.touchdown_time = next_liftoff + d;
    next_liftoff = f.touchdown_time + ds_;
  }
}

Box AdaptiveMpc::doubleSupportBox() const {
  const Box a = footBox(plan_.left[0], plan_.left[1], 2 * half_len_, 2 * half_wid_);
  const Box b = footBox(plan_.right[0], plan_.right[1], 2 * half_len_, 2 * half_wid_);
  return Box{std::min(a.x_min, b.x_min), std::max(a.x_max, b.x_max), std::min(a.y_min, b.y_min),
             std::max(a.y_max, b.y_max)};
}

Box AdaptiveMpc::supportAt(double t) const {
  if (plan_.current_step < plan_.steps && t >= plan_.liftoff - 1e-9 && t < plan_.touchdown() - 1e-9) {
    const bool swing_left = steps_[static_cast<std::size_t>(plan_.current_step)].side == Stance::Left;
    const auto& f = swing_left ? plan_.right : plan_.left;
    return footBox(f[0], f[1], 2 * half_len_, 2 * half_wid_);
  }
  return doubleSupportBox();
}

bool AdaptiveMpc::buildAndSolve(int p, double t, const State& xs, const State& ys, double d1, double d2,
                                double widen, double& cost, Output& out) {
  const auto& w = p_.weights;
  const auto& tau = tau_[static_cast<std::size_t>(p)];
  const auto& Px = px_[static_cast<std::size_t>(p)];
  const auto& Pu = pu_[static_cast<std::size_t>(p)];
  const int cur = plan_.current_step, S = plan_.steps;
  const double t_end = t + tau(N_ - 1);
  // The support timeline of this candidate.
  Timeline tl;
  const FootRef L{-1, true, plan_.left[0], plan_.left[1]}, R{-1, false, plan_.right[0], plan_.right[1]};
  if (cur >= S) {
    const bool last_left = steps_.back().side == Stance::Left;
    const FootRef& older = last_left ? R : L;
    const FootRef& newer = last_left ? L : R;
    tl.add(-kInf, kInf, false, older, newer, newer.x >= older.x);
  } else {
    const bool swing_left = steps_[static_cast<std::size_t>(cur)].side == Stance::Left;
    FootRef prev = swing_left ? R : L;
    const FootRef& swing = swing_left ? L : R;
    tl.add(-kInf, plan_.liftoff, false, swing, prev, prev.x >= swing.x);
    double ss0 = plan_.liftoff, d = d1;
    for (int j = 0;; ++j) {
      const auto js = static_cast<std::size_t>(cur + j);
      tl.add(ss0, ss0 + d, true, prev, prev);
      const double td = ss0 + d;
      FootRef F{j, steps_[js].side == Stance::Left, planned_[js][0], planned_[js][1]};
      tl.touchdown[static_cast<std::size_t>(j)] = td;
      tl.prev[static_cast<std::size_t>(j)] = prev;
      if (td <= t_end + kTol) tl.used = j + 1;
      const bool fwd = F.x >= prev.x - 1e-9;
      if (cur + j == S - 1) {
        tl.add(td, kInf, false, prev, F, fwd);
        break;
      }
      tl.add(td, td + ds_, false, prev, F, fwd);
      ss0 = td + ds_;
      d = j == 0 ? d2 : ss_nominal_[js + 1];
      prev = F;
      if (j == 2 || ss0 > t_end) {
        tl.add(ss0, kInf, true, prev, prev);
        break;
      }
    }
  }
  cost = 0.0;
  for (int ax = 0; ax < 2; ++ax) {
    const Axis a = ax == 0 ? Axis::X : Axis::Y;
    const State& xh = ax == 0 ? xs : ys;
    Eigen::MatrixXd& C = ax == 0 ? Cx_ : Cy_;
    Eigen::VectorXd& lb = ax == 0 ? lbx_ : lby_;
    Eigen::VectorXd& ub = ax == 0 ? ubx_ : uby_;
    Eigen::VectorXd& g = ax == 0 ? gx_ : gy_;
    Eigen::VectorXd& e = ax == 0 ? ex_ : ey_;
    const double half = (ax == 0 ? half_len_ : half_wid_);
    const double am = std::max(0.0, std::min(half, half - p_.inset + widen));
    C.setZero();
    // Two one-sided rows per point: z - f_lo >= -am and z - f_hi <= am.
    auto point = [&](int row, double ts, const Eigen::Ref<const Eigen::RowVectorXd, 0, Eigen::InnerStride<>>& pu,
                     double oz) {
      const auto& q = tl.at(ts);
      FootRef lo = q.a, hi = q.a;
      if (!q.single) {
        if (a == Axis::Y) {
          lo = q.a.left ? q.b : q.a;
          hi = q.a.left ? q.a : q.b;
        } else {
          lo = q.forward ? q.a : q.b;
          hi = q.forward ? q.b : q.a;
        }
      }
      C.block(row, 0, 1, N_) = pu;
      C.block(row + 1, 0, 1, N_) = pu;
      lb(row) = -am - oz;
      ub(row) = kInf;
      lb(row + 1) = -kInf;
      ub(row + 1) = am - oz;
      if (lo.var >= 0) C(row, N_ + lo.var) = -1.0;
      else lb(row) += lo.at(a);
      if (hi.var >= 0) C(row + 1, N_ + hi.var) = -1.0;
      else ub(row + 1) += hi.at(a);
    };
    for (int k = 0; k < npts_; ++k) point(2 * k, t + tau(k), Pu.row(k), Px.row(k).dot(xh));
    point(2 * npts_, t_end, xi_pu_[static_cast<std::size_t>(p)], xi_px_[static_cast<std::size_t>(p)].dot(xh));
    // Kinematic rows: F_j - prev_j in the box of step cur + j.
    const int rk = 2 * npts_ + 2;
    const auto& K = p_.limits;
    for (int j = 0; j < 3; ++j) {
      const int r = rk + j;
      lb(r) = -kInf;
      ub(r) = kInf;
      if (j >= tl.used) continue;
      const bool left = steps_[static_cast<std::size_t>(cur + j)].side == Stance::Left;
      double lo = -K.step_backward, hi = K.step_forward;
      if (a == Axis::Y) {
        lo = left ? K.lateral_min : -K.lateral_max;
        hi = left ? K.lateral_max : -K.lateral_min;
      }
      C(r, N_ + j) = 1.0;
      const FootRef& pv = tl.prev[static_cast<std::size_t>(j)];
      if (pv.var >= 0) {
        C(r, N_ + pv.var) = -1.0;
      } else {
        lo += pv.at(a);
        hi += pv.at(a);
      }
      lb(r) = lo;
      ub(r) = hi;
    }
    // Freeze row: F_0 held at its chosen place in the last `freeze` seconds of the swing.
    const int rf = rk + 3;
    C(rf, N_) = 1.0;
    lb(rf) = -kInf;
    ub(rf) = kInf;
    if (plan_.frozen && cur < S) lb(rf) = ub(rf) = planned_[static_cast<std::size_t>(cur)][ax];
    // Linear term: centring at the grid samples, footholds to the walk's.
    for (int k = 0; k < N_; ++k) {
      const auto& q = tl.at(t + tau(k));
      const double c = q.single ? q.a.at(a) : 0.5 * (q.a.at(a) + q.b.at(a));
      e(k) = Px.row(k).dot(xh) - c;
    }
    for (int i = 0; i < N_; ++i) g(i) = 2.0 * w.centring * Pu.col(i).head(N_).dot(e);
    double ref_sq = 0.0;
    for (int j = 0; j < 3; ++j) {
      const double fr = cur + j < S ? (ax == 0 ? steps_[static_cast<std::size_t>(cur + j)].x
                                               : steps_[static_cast<std::size_t>(cur + j)].y)
                                    : 0.0;
      g(N_ + j) = -2.0 * w.footstep * fr;
      ref_sq += fr * fr;
    }
    qp::DenseQp& solver = ax == 0 ? *sx_[static_cast<std::size_t>(p)] : *sy_[static_cast<std::size_t>(p)];
    const qp::Status st = solver.solve(g, C, lb, ub);
    (ax == 0 ? out.status_x : out.status_y) = st;
    out.iterations += solver.info().iterations;
    out.active += solver.info().active_constraints;
    if (st != qp::Status::Solved) return false;
    const Eigen::VectorXd& v = solver.x();
    // gamma |y|^2 + beta |Pu y + e|^2 + delta |F - F_ref|^2, from the objective and its constant.
    double obj = w.jerk * v.head(N_).squaredNorm();
    double cz = 0.0;
    for (int k = 0; k < N_; ++k) {
      const double z = Pu.row(k).dot(v.head(N_)) + e(k);
      cz += z * z;
    }
    obj += w.centring * cz;
    for (int j = 0; j < 3; ++j) obj += w.footstep * v(N_ + j) * v(N_ + j) + g(N_ + j) * v(N_ + j);
    obj += w.footstep * ref_sq;
    cost += obj;
    (ax == 0 ? cur_x_ : cur_y_) = v;
  }
  const double n1 = cur < S ? ss_nominal_[static_cast<std::size_t>(cur)] : 0.0;
  const double n2 = cur + 1 < S ? ss_nominal_[static_cast<std::size_t>(cur + 1)] : 0.0;
  cost += w.timing * ((d1 - n1) * (d1 - n1) + (cur + 1 < S ? (d2 - n2) * (d2 - n2) : 0.0));
  plan_.footholds_used = tl.used;
  return true;
}

void AdaptiveMpc::step(std::int64_t tick, const State& xs, const State& ys, Output& out) {
  out = Output{};
  if (!have_ || tick < 0) return;
  const double t = static_cast<double>(tick) * p_.control_period;
  const int S = plan_.steps;
  // A touchdown the sensors saw before its time (senseContact): the single support ends now.
  // A touchdown sensed before its time ends the single support now, and the double support
  // lasts that much longer: the next lift-off keeps its planned time (the walk's rhythm; starting
  // the next step early too made every later step earlier, the plans outran the CoM's sagittal
  // progress and at 9% toward +y the footholds swung wider until the robot tipped).
  double held = 0.0;
  if (sensing_ && both_down_ && plan_.current_step < S && t > plan_.liftoff + 0.5 * plan_.single_support &&
      t < plan_.touchdown() - 1e-9) {
    held = plan_.touchdown() - t;
    plan_.single_support = t - plan_.liftoff;
    ++early_touchdowns_;
  }
  // Touchdowns that are due: the foot lands where the plan put it.
  while (plan_.current_step < S && t >= plan_.touchdown() - 1e-9) {
    const auto c = static_cast<std::size_t>(plan_.current_step);
    (steps_[c].side == Stance::Left ? plan_.left : plan_.right) = planned_[c];
    const double td = plan_.touchdown();
    landed_[c] = {plan_.liftoff, td};
    ++plan_.current_step;
    plan_.liftoff = td + ds_ + held;
    held = 0.0;
    plan_.single_support = plan_.next_single_support;
    plan_.next_single_support = c + 2 < steps_.size() ? ss_nominal_[c + 2] : 0.0;
  }
  const int cur = plan_.current_step;
  plan_.frozen = cur < S && t >= plan_.touchdown() - p_.weights.freeze - 1e-9;
  const int p = static_cast<int>(tick % M_);
  T0_ = (M_ - p) * p_.control_period;
  const double d1c = plan_.single_support, d2c = plan_.next_single_support;
  const bool can_d1 = cur < S && !plan_.frozen, can_d2 = cur + 1 < S;
  const auto grid = [&](int i) {
    return std::min(p_.limits.single_support_min + i * p_.limits.single_support_step, p_.limits.single_support_max);
  };
  const int ng = static_cast<int>(std::floor(
                     (p_.limits.single_support_max - p_.limits.single_support_min) / p_.limits.single_support_step +
                     1e-9)) + 1;
  static constexpr double kWiden[] = {0.0, 0.25, 0.5, 0.75, 1.0, 1.5, 2.0, 3.0};
  double best = kInf, cur_cost = kInf, b1 = d1c, b2 = d2c;
  Output scratch;
  for (double wf : kWiden) {
    const double widen = wf * (p_.inset > 0 ? p_.inset : 0.01);
    best = kInf;
    b1 = d1c;
    b2 = d2c;
    auto eval = [&](double d1, double d2, bool is_current) {
      double c = 0.0;
      ++out.candidates;
      if (!buildAndSolve(p, t, xs, ys, d1, d2, widen, c, scratch)) return;
      if (is_current) cur_cost = c;
      if (c < best) {
        best = c;
        b1 = d1;
        b2 = d2;
        best_x_ = cur_x_;
        best_y_ = cur_y_;
      }
    };
    eval(d1c, d2c, true);
    // The current duration over the grid with the next one kept; when none is feasible, with the
    // shortest next one (a strong push wants both steps quick).
    auto passD1 = [&](double d2) {
      for (int i = 0; i < ng; ++i) {
        const double d = grid(i);
        if ((d2 == d2c && std::fabs(d - d1c) < 1e-9) ||
            plan_.liftoff + d < t + p_.weights.freeze + p_.control_period - 1e-9)
          continue;
        eval(d, d2, false);
      }
    };
    if (can_d1) {
      passD1(d2c);
      if (best == kInf && can_d2 && d2c > p_.limits.single_support_min + 1e-9) passD1(p_.limits.single_support_min);
    }
    if (can_d2) {
      const double d1b = b1;
      for (int i = 0; i < ng; ++i) {
        const double d = grid(i);
        if (std::fabs(d - d2c) < 1e-9 && std::fabs(d1b - d1c) < 1e-9) continue;
        if (std::fabs(d - b2) < 1e-9 && std::fabs(d1b - b1) < 1e-9 && best < kInf && std::fabs(d1b - d1c) > 1e-9)
          continue;
        eval(d1b, d, false);
      }
    }
    out.relaxed_by = widen;
    if (best < kInf) break;
  }
  out.iterations = scratch.iterations;
  out.active = scratch.active;
  out.status_x = scratch.status_x;
  out.status_y = scratch.status_y;
  if (best == kInf) {
    out.ok = false;
    out.jerk_x = last_jx_;
    out.jerk_y = last_jy_;
    return;
  }
  // Hysteresis: the current timing stays unless another is clearly cheaper.
  const bool keep = cur_cost < kInf && cur_cost <= best + p_.weights.hysteresis * std::fabs(cur_cost) + 1e-4;
  if (keep) {
    b1 = d1c;
    b2 = d2c;
  }
  plan_.single_support = b1;
  plan_.next_single_support = b2;
  // The chosen candidate once more: its solution and the footholds it uses.
  double c = 0.0;
  buildAndSolve(p, t, xs, ys, b1, b2, out.relaxed_by, c, scratch);
  best_x_ = cur_x_;
  best_y_ = cur_y_;
  for (int j = 0; j < 3; ++j) {
    if (cur + j >= S) break;
    const auto js = static_cast<std::size_t>(cur + j);
    if (j < plan_.footholds_used) planned_[js] = {best_x_(N_ + j), best_y_(N_ + j)};
    plan_.footholds[static_cast<std::size_t>(j)] = planned_[js];
  }
  const double s0 = sqrtT0_[static_cast<std::size_t>(p)];
  out.jerk_x = best_x_(0) / s0;
  out.jerk_y = best_y_(0) / s0;
  last_jx_ = out.jerk_x;
  last_jy_ = out.jerk_y;
  out.ok = true;
}

}  // namespace walk::lipm
