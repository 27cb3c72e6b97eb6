#include "common/lipm/simulate.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>

namespace walk::lipm {

double Push::deltaV(double g) const { return fraction * std::sqrt(2.0 * g * drop_height) * direction; }

std::string Push::directionName() const {
  return std::string(direction > 0 ? "+" : "-") + (axis == Axis::X ? "x" : "y");
}

void Push::setDirection(const std::string& name) {
  if (name == "+y" || name == "1") {
    axis = Axis::Y;
    direction = 1;
  } else if (name == "-y" || name == "-1") {
    axis = Axis::Y;
    direction = -1;
  } else if (name == "+x") {
    axis = Axis::X;
    direction = 1;
  } else if (name == "-x") {
    axis = Axis::X;
    direction = -1;
  } else {
    throw std::invalid_argument("push direction '" + name + "': expected +y, -y, +x, -x (or 1 / -1 for +y / -y)");
  }
}

void Push::validate() const {
  std::ostringstream os;
  if (!std::isfinite(fraction) || fraction < 0.0 || fraction > 2.0)
    os << "push.fraction = " << fraction << " out of range [0, 2]";
  else if (!std::isfinite(time) || time < 0.0)
    os << "push.time = " << time << " s must be >= 0";
  else if (direction != 1 && direction != -1)
    os << "push.direction = " << direction << " must be 1 or -1";
  else if (axis != Axis::X && axis != Axis::Y)
    os << "push axis = " << static_cast<int>(axis) << " must be x or y";
  else if (!std::isfinite(drop_height) || drop_height < 0.0 || drop_height > 10.0)
    os << "push.drop_height = " << drop_height << " m out of range [0, 10] m";
  if (!os.str().empty()) throw std::invalid_argument(os.str());
}

namespace {
double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const auto i = static_cast<std::size_t>(std::floor(pos));
  const std::size_t j = std::min(i + 1, v.size() - 1);
  return v[i] + (pos - static_cast<double>(i)) * (v[j] - v[i]);
}
double margin(double z, double lo, double hi) { return std::min(z - lo, hi - z); }
}  // namespace

std::string RunSummary::toJson() const {
  std::ostringstream os;
  os << std::setprecision(9);
  os << "{\"scheme\":\"" << scheme << "\",\"min_margin_inset\":" << min_margin_inset
     << ",\"min_margin_true\":" << min_margin_true << ",\"min_margin_inset_y\":" << min_margin_inset_y
     << ",\"min_margin_true_y\":" << min_margin_true_y << ",\"max_com_abs_y\":" << max_com_abs_y
     << ",\"solve_us_median\":" << solve_us_median << ",\"solve_us_p99\":" << solve_us_p99
     << ",\"solve_us_max\":" << solve_us_max << ",\"iterations_mean\":" << iterations_mean
     << ",\"relaxed_ticks\":" << relaxed_ticks << ",\"failed_ticks\":" << failed_ticks << ",\"ticks\":" << ticks
     << ",\"com_in_final_support\":" << (com_in_final_support ? "true" : "false")
     << ",\"survived\":" << (survived ? "true" : "false") << "}";
  return os.str();
}

RunSummary summarize(const std::string& scheme, const std::vector<TickRecord>& ticks, const Box& final_support) {
  RunSummary s;
  s.scheme = scheme;
  s.ticks = static_cast<int>(ticks.size());
  s.min_margin_inset = s.min_margin_true = s.min_margin_inset_y = s.min_margin_true_y = 1e9;
  std::vector<double> us;
  us.reserve(ticks.size());
  double it_sum = 0;
  for (const auto& r : ticks) {
    const double mi_y = margin(r.cop_y, r.bounds.y_min, r.bounds.y_max);
    const double mt_y = margin(r.cop_y, r.bounds_true.y_min, r.bounds_true.y_max);
    const double mi_x = margin(r.cop_x, r.bounds.x_min, r.bounds.x_max);
    const double mt_x = margin(r.cop_x, r.bounds_true.x_min, r.bounds_true.x_max);
    s.min_margin_inset_y = std::min(s.min_margin_inset_y, mi_y);
    s.min_margin_true_y = std::min(s.min_margin_true_y, mt_y);
    s.min_margin_inset = std::min({s.min_margin_inset, mi_y, mi_x});
    s.min_margin_true = std::min({s.min_margin_true, mt_y, mt_x});
    s.max_com_abs_y = std::max(s.max_com_abs_y, std::abs(r.y(0)));
    us.push_back(r.solve_us);
    it_sum += r.iterations;
    if (r.status == MpcStatus::Relaxed) ++s.relaxed_ticks;
    if (r.status == MpcStatus::Failed || r.status == MpcStatus::InvalidInput) ++s.failed_ticks;
  }
  if (ticks.empty()) s.min_margin_inset = s.min_margin_true = s.min_margin_inset_y = s.min_margin_true_y = 0;
  s.solve_us_median = percentile(us, 0.5);
  s.solve_us_p99 = percentile(us, 0.99);
  s.solve_us_max = us.empty() ? 0.0 : *std::max_element(us.begin(), us.end());
  s.iterations_mean = ticks.empty() ? 0.0 : it_sum / static_cast<double>(ticks.size());
  if (!ticks.empty()) {
    const auto& last = ticks.back();
    s.com_in_final_support = last.x(0) >= final_support.x_min && last.x(0) <= final_support.x_max &&
                             last.y(0) >= final_support.y_min && last.y(0) <= final_support.y_max;
  }
  const bool all_finite = std::all_of(ticks.begin(), ticks.end(), [](const TickRecord& r) {
    return std::isfinite(r.cop_x) && std::isfinite(r.cop_y);
  });
  s.survived = all_finite && !ticks.empty() && s.min_margin_true >= -1e-9 && s.com_in_final_support;
  return s;
}

RunResult runLipmWalk(const LipmRunConfig& cfg, const SupportSchedule* schedule_in) {
  cfg.mpc.validate();
  cfg.push.validate();
  if (!std::isfinite(cfg.duration) || cfg.duration <= 0.0 || cfg.duration > 600.0)
    throw std::invalid_argument("duration = " + std::to_string(cfg.duration) + " s out of range (0, 600] s");
  const SupportSchedule schedule = schedule_in ? *schedule_in : makeWalk(cfg.walk);
  Mpc mpc(cfg.mpc);
  State x = State::Zero(), y = State::Zero();
  mpc.setSchedule(schedule, x, y);
  const double dt = cfg.mpc.control_period;
  const auto K = static_cast<std::int64_t>(std::llround(cfg.duration / dt));
  const std::int64_t k_push =
      cfg.push.fraction > 0.0 ? static_cast<std::int64_t>(std::ceil(cfg.push.time / dt - 1e-9)) : -1;
  const double dv = cfg.push.deltaV(cfg.mpc.lipm.gravity);
  RunResult res;
  res.ticks.reserve(static_cast<std::size_t>(K + 1));
  MpcResult out;
  const AdaptiveMpc* ad = mpc.adaptive();
  for (std::int64_t k = 0; k <= K; ++k) {
    if (k == k_push) (cfg.push.axis == Axis::X ? x : y)(1) += dv;
    const double t = static_cast<double>(k) * dt;
    TickRecord r;
    r.t = t;
    r.x = x;
    r.y = y;
    r.cop_x = cop(cfg.mpc.lipm, x);
    r.cop_y = cop(cfg.mpc.lipm, y);
    // The adaptive plan lands feet and moves touchdowns inside step(): step first, then read the
    // support in force at t from the plan.
    if (ad) mpc.step(k, x, y, out);
    r.bounds_true = ad ? ad->supportAt(t) : schedule.boundsAt(t);
    r.bounds = r.bounds_true.inset(cfg.mpc.inset);
    if (ad) {
      const auto& pl = ad->plan();
      r.left_x = pl.left[0];
      r.left_y = pl.left[1];
      r.right_x = pl.right[0];
      r.right_y = pl.right[1];
      if (pl.current_step < pl.steps) {
        r.next_x = pl.footholds[0][0];
        r.next_y = pl.footholds[0][1];
        r.ss_current = pl.single_support;
        r.ss_next = pl.next_single_support;
      }
    }
    if (k == K) {
      res.ticks.push_back(r);
      break;
    }
    if (!ad) mpc.step(k, x, y, out);
    r.jerk_x = out.jerk_x;
    r.jerk_y = out.jerk_y;
    r.status = out.status;
    r.solve_us = out.solve_us;
    r.iterations = out.iterations;
    r.active = out.active_constraints;
    res.ticks.push_back(r);
    x = integrate(x, out.jerk_x, dt);
    y = integrate(y, out.jerk_y, dt);
  }
  const Box final_support = ad ? ad->doubleSupportBox() : schedule.phases().back().bounds;
  res.summary = summarize(to_string(cfg.mpc.scheme), res.ticks, final_support);
  return res;
}

double largestSurvivablePush(LipmRunConfig cfg, int dir, double hi, double tol, int* runs) {
  cfg.push.direction = dir;
  auto survives = [&](double f) {
    cfg.push.fraction = f;
    if (runs) ++*runs;
    return runLipmWalk(cfg).summary.survived;
  };
  double lo = 0.0;
  if (survives(hi)) return hi;
  while (hi - lo > tol) {
    const double mid = 0.5 * (lo + hi);
    (survives(mid) ? lo : hi) = mid;
  }
  return lo;
}

void writeCsv(const std::string& path, const std::vector<TickRecord>& ticks) {
  std::ofstream f(path);
  if (!f) throw std::runtime_error("cannot write CSV file '" + path + "'");
  f << "t,com_y,cop_y,zmin_y,zmax_y,zmin_true_y,zmax_true_y,jerk_y,com_x,cop_x,zmin_x,zmax_x,zmin_true_x,"
       "zmax_true_x,jerk_x,comd_y,comdd_y,comd_x,comdd_x,status,solve_us,iterations,active,left_x,left_y,right_x,"
       "right_y,next_foothold_x,next_foothold_y,ss_current,ss_next\n";
  f << std::setprecision(10);
  for (const auto& r : ticks) {
    f << r.t << ',' << r.y(0) << ',' << r.cop_y << ',' << r.bounds.y_min << ',' << r.bounds.y_max << ','
      << r.bounds_true.y_min << ',' << r.bounds_true.y_max << ',' << r.jerk_y << ',' << r.x(0) << ',' << r.cop_x
      << ',' << r.bounds.x_min << ',' << r.bounds.x_max << ',' << r.bounds_true.x_min << ',' << r.bounds_true.x_max
      << ',' << r.jerk_x << ',' << r.y(1) << ',' << r.y(2) << ',' << r.x(1) << ',' << r.x(2) << ','
      << to_string(r.status) << ',' << r.solve_us << ',' << r.iterations << ',' << r.active << ',' << r.left_x
      << ',' << r.left_y << ',' << r.right_x << ',' << r.right_y << ',' << r.next_x << ',' << r.next_y << ','
      << r.ss_current << ',' << r.ss_next << '\n';
  }
  if (!f) throw std::runtime_error("error while writing CSV file '" + path + "'");
}

}  // namespace walk::lipm
