#include "common/viability/viability.hpp"

#include <glpk.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>

namespace walk::viability {

using lipm::Axis;
using lipm::Stance;

const char* to_string(FootstepClass c) {
  switch (c) {
    case FootstepClass::Fixed: return "fixed footsteps";
    case FootstepClass::Steps: return "adaptive footsteps";
    case FootstepClass::StepsAndTiming: return "adaptive footsteps and timing";
  }
  return "unknown";
}

double Problem::omega() const { return std::sqrt(lipm.gravity / lipm.com_height); }

void Problem::validate() const {
  lipm.validate();
  walk.validate();
  limits.checkWalk(walk);
  auto bad = [](const char* key, double v, const std::string& range) {
    std::ostringstream os;
    os << key << " = " << v << " is out of range: expected " << range;
    throw std::invalid_argument(os.str());
  };
  if (!std::isfinite(push_time) || push_time < 0.0 || push_time > 600.0) bad("push_time", push_time, "0..600 s");
  if (!std::isfinite(slot) || slot < 0.001 || slot > 0.05) bad("slot", slot, "0.001..0.05 s");
  const double half = 0.5 * std::min(walk.foot_length, walk.foot_width);
  if (!std::isfinite(inset) || inset < 0.0 || inset >= half)
    bad("inset", inset, "[0, " + std::to_string(half) + ") m (half the sole's smaller side)");
}

Timeline Timeline::make(const lipm::WalkParams& w, const std::vector<double>& ss, double ds) {
  if (static_cast<int>(ss.size()) != w.steps)
    throw std::invalid_argument("single_support: " + std::to_string(ss.size()) + " durations for " +
                                std::to_string(w.steps) + " steps");
  for (double d : ss)
    if (!std::isfinite(d) || d <= 0.0) throw std::invalid_argument("single_support: durations must be > 0 s");
  Timeline tl;
  tl.single_support = ss;
  const double inf = std::numeric_limits<double>::infinity();
  const Stance first = w.first_stance;
  const Stance other = first == Stance::Right ? Stance::Left : Stance::Right;
  auto sideY = [&](Stance s) { return s == Stance::Left ? 0.5 * w.step_width : -0.5 * w.step_width; };
  tl.feet.push_back({other, 0.0, sideY(other), -inf});
  tl.feet.push_back({first, 0.0, sideY(first), -inf});
  double t = 0.0;
  if (w.start_time > 0.0) tl.phases.push_back({0.0, w.start_time, -1, 0, 1});
  t = w.start_time;
  double last_x = 0.0;
  for (int k = 1; k <= w.steps; ++k) {
    const Foothold& stance = tl.feet[static_cast<std::size_t>(k)];
    const double d = ss[static_cast<std::size_t>(k - 1)];
    tl.phases.push_back({t, t + d, k, 0, 0});
    t += d;
    const bool last = k == w.steps;
    const Stance side = stance.side == Stance::Left ? Stance::Right : Stance::Left;
    const double nx = last ? last_x : last_x + w.step_length;
    tl.feet.push_back({side, nx, sideY(side), t});
    last_x = nx;
    if (!last && ds > 1e-12) {
      tl.phases.push_back({t, t + ds, -1, k, k + 1});
      t += ds;
    }
  }
  const int n = static_cast<int>(tl.feet.size());
  tl.phases.push_back({w.steps > 0 ? t : 0.0, inf, -1, n - 2, n - 1});
  if (w.steps == 0 && tl.phases.size() > 1) tl.phases.erase(tl.phases.begin());
  return tl;
}

Timeline Timeline::nominal(const lipm::WalkParams& w) {
  return make(w, std::vector<double>(static_cast<std::size_t>(w.steps), w.single_support), w.double_support);
}

namespace {

double coord(const Foothold& f, Axis a) { return a == Axis::X ? f.x : f.y; }

struct GlpDeleter {
  void operator()(glp_prob* p) const { glp_delete_prob(p); }
};

/// An extra term for largestPush: the pre-push capture point and the push's sign.
struct PushTerm {
  double xi_pre = 0;
  int direction = 1;
};

/// One LP: the extreme (maximize: xi_max) of the weighted CoP sum on timeline `tl` along `axis`,
/// or with `push`, the largest dv. Footholds are variables if `free_steps` and not yet down at t0.
std::optional<Motion> solveEnd(const Problem& p, const Timeline& tl, Axis axis, bool maximize, bool free_steps,
                               const std::optional<PushTerm>& push, double* dv_out) {
  const double t0 = p.push_time, om = p.omega();
  const double half = 0.5 * (axis == Axis::X ? p.walk.foot_length : p.walk.foot_width);
  // CoP offset from a foot centre along this axis.
  const double lo = -half + p.inset, hi = half - p.inset;
  const int nf = static_cast<int>(tl.feet.size());
  std::vector<bool> fixed(static_cast<std::size_t>(nf));
  for (int i = 0; i < nf; ++i)
    fixed[static_cast<std::size_t>(i)] = !free_steps || tl.feet[static_cast<std::size_t>(i)].touchdown <= t0 + 1e-9;

  // Slots from t0 to the final support.
  Motion m;
  std::vector<int> slot_phase;
  std::vector<double> weight;
  for (std::size_t ph = 0; ph + 1 < tl.phases.size(); ++ph) {
    const double a = std::max(tl.phases[ph].t_start, t0), b = tl.phases[ph].t_end;
    if (b - a < 1e-12) continue;
    const int n = std::max(1, static_cast<int>(std::ceil((b - a) / p.slot - 1e-9)));
    for (int i = 0; i < n; ++i) {
      const double sa = a + (b - a) * i / n, sb = a + (b - a) * (i + 1) / n;
      m.slot_start.push_back(sa);
      m.slot_end.push_back(sb);
      slot_phase.push_back(static_cast<int>(ph));
      // omega * integral_{sa}^{sb} exp(-omega (s - t0)) ds
      weight.push_back(-std::exp(-om * (sa - t0)) * std::expm1(-om * (sb - sa)));
    }
  }
  const Phase& fin = tl.phases.back();
  m.t_final = std::max(fin.t_start, t0);
  const double w_final = std::exp(-om * (m.t_final - t0));
  const int ns = static_cast<int>(weight.size());

  std::unique_ptr<glp_prob, GlpDeleter> lp(glp_create_prob());
  glp_prob* P = lp.get();
  // Columns: 1..nf footholds, nf+1..nf+ns slots, nf+ns+1 the final CoP, then dv (push only).
  const int col_foot = 1, col_slot = nf + 1, col_final = nf + ns + 1, col_dv = nf + ns + 2;
  glp_add_cols(P, nf + ns + 1 + (push ? 1 : 0));
  for (int i = 0; i < nf; ++i) {
    const double v = coord(tl.feet[static_cast<std::size_t>(i)], axis);
    if (fixed[static_cast<std::size_t>(i)]) glp_set_col_bnds(P, col_foot + i, GLP_FX, v, v);
    else glp_set_col_bnds(P, col_foot + i, GLP_FR, 0.0, 0.0);
  }
  std::vector<int> ri, ci;
  std::vector<double> va;
  ri.push_back(0);
  ci.push_back(0);
  va.push_back(0.0);
  auto addRow = [&](int type, double rlo, double rhi, std::initializer_list<std::pair<int, double>> terms) {
    const int r = glp_add_rows(P, 1);
    glp_set_row_bnds(P, r, type, rlo, rhi);
    for (const auto& [c, v] : terms) {
      ri.push_back(r);
      ci.push_back(c);
      va.push_back(v);
    }
  };
  // Column bounds of a CoP column from the fixed feet's edges; rows for the variable feet.
  auto constrainCop = [&](int col, const Phase& ph) {
    int up, dn;  // feet giving the upper and the lower edge
    if (ph.stance >= 0) {
      up = dn = ph.stance;
    } else if (axis == Axis::Y) {
      up = tl.feet[static_cast<std::size_t>(ph.older)].side == Stance::Left ? ph.older : ph.newer;
      dn = up == ph.older ? ph.newer : ph.older;
    } else if (fixed[static_cast<std::size_t>(ph.older)] && fixed[static_cast<std::size_t>(ph.newer)]) {
      const bool newer_ahead = tl.feet[static_cast<std::size_t>(ph.newer)].x >= tl.feet[static_cast<std::size_t>(ph.older)].x;
      up = newer_ahead ? ph.newer : ph.older;
      dn = newer_ahead ? ph.older : ph.newer;
    } else {
      up = maximize ? ph.newer : ph.older;
      dn = maximize ? ph.older : ph.newer;
    }
    const bool fu = fixed[static_cast<std::size_t>(up)], fd = fixed[static_cast<std::size_t>(dn)];
    const double ub = coord(tl.feet[static_cast<std::size_t>(up)], axis) + hi;
    const double lb = coord(tl.feet[static_cast<std::size_t>(dn)], axis) + lo;
    if (fu && fd) glp_set_col_bnds(P, col, lb == ub ? GLP_FX : GLP_DB, lb, ub);
    else if (fu) glp_set_col_bnds(P, col, GLP_UP, 0.0, ub);
    else if (fd) glp_set_col_bnds(P, col, GLP_LO, lb, 0.0);
    else glp_set_col_bnds(P, col, GLP_FR, 0.0, 0.0);
    if (up == dn && !fu) {
      addRow(lo == hi ? GLP_FX : GLP_DB, lo, hi, {{col, 1.0}, {col_foot + up, -1.0}});
      return;
    }
    if (!fu) addRow(GLP_UP, 0.0, hi, {{col, 1.0}, {col_foot + up, -1.0}});
    if (!fd) addRow(GLP_LO, lo, 0.0, {{col, 1.0}, {col_foot + dn, -1.0}});
  };
  for (int k = 0; k < ns; ++k)
    constrainCop(col_slot + k, tl.phases[static_cast<std::size_t>(slot_phase[static_cast<std::size_t>(k)])]);
  constrainCop(col_final, fin);
  // Kinematic limits: feet[n] is placed while feet[n - 1] is the stance foot.
  const auto& L = p.limits;
  for (int n = 2; n < nf; ++n) {
    if (fixed[static_cast<std::size_t>(n)] && fixed[static_cast<std::size_t>(n - 1)]) continue;
    if (axis == Axis::Y) {
      // Left minus right in [lateral_min, lateral_max]: no crossing.
      const double s = tl.feet[static_cast<std::size_t>(n)].side == Stance::Left ? 1.0 : -1.0;
      addRow(GLP_DB, L.lateral_min, L.lateral_max, {{col_foot + n, s}, {col_foot + n - 1, -s}});
    } else {
      addRow(GLP_DB, -L.step_backward, L.step_forward, {{col_foot + n, 1.0}, {col_foot + n - 1, -1.0}});
    }
  }
  // Objective: the weighted CoP sum, or dv under xi_pre + direction dv / omega = that sum.
  if (push) {
    glp_set_col_bnds(P, col_dv, GLP_FR, 0.0, 0.0);
    const int r = glp_add_rows(P, 1);
    glp_set_row_bnds(P, r, GLP_FX, push->xi_pre, push->xi_pre);
    for (int k = 0; k < ns; ++k) {
      ri.push_back(r);
      ci.push_back(col_slot + k);
      va.push_back(weight[static_cast<std::size_t>(k)]);
    }
    ri.push_back(r);
    ci.push_back(col_final);
    va.push_back(w_final);
    ri.push_back(r);
    ci.push_back(col_dv);
    va.push_back(-push->direction / om);
    glp_set_obj_coef(P, col_dv, 1.0);
    glp_set_obj_dir(P, GLP_MAX);
  } else {
    for (int k = 0; k < ns; ++k) glp_set_obj_coef(P, col_slot + k, weight[static_cast<std::size_t>(k)]);
    glp_set_obj_coef(P, col_final, w_final);
    glp_set_obj_dir(P, maximize ? GLP_MAX : GLP_MIN);
  }
  if (glp_get_num_rows(P) == 0) {
    // GLPK wants at least one row: a trivial one on the final CoP.
    addRow(GLP_FR, 0.0, 0.0, {{col_final, 1.0}});
  }
  glp_load_matrix(P, static_cast<int>(ri.size()) - 1, ri.data(), ci.data(), va.data());
  glp_smcp parm;
  glp_init_smcp(&parm);
  parm.msg_lev = GLP_MSG_OFF;
  parm.presolve = GLP_ON;
  // The slot weights span 1e-1 to 1e-9 (e^{-omega (t - t0)} over several seconds): GLPK's default
  // dual tolerance (1e-7) would leave the CoP of late slots anywhere in their support.
  parm.tol_dj = 1e-12;
  parm.tol_bnd = 1e-10;
  const int ret = glp_simplex(P, &parm);
  if (ret == GLP_ENOPFS || ret == GLP_ENODFS) return std::nullopt;  // infeasible (or unbounded)
  if (ret != 0) throw std::runtime_error("viability: GLPK simplex failed (glp_simplex returned " + std::to_string(ret) + ")");
  const int st = glp_get_status(P);
  if (st == GLP_NOFEAS || st == GLP_UNBND) return std::nullopt;
  if (st != GLP_OPT) throw std::runtime_error("viability: GLPK found no optimum (status " + std::to_string(st) + ")");
  m.z.resize(static_cast<std::size_t>(ns));
  double xi = 0.0;
  for (int k = 0; k < ns; ++k) {
    m.z[static_cast<std::size_t>(k)] = glp_get_col_prim(P, col_slot + k);
    xi += weight[static_cast<std::size_t>(k)] * m.z[static_cast<std::size_t>(k)];
  }
  m.z_final = glp_get_col_prim(P, col_final);
  m.xi = xi + w_final * m.z_final;
  m.footholds.resize(static_cast<std::size_t>(nf));
  for (int i = 0; i < nf; ++i) m.footholds[static_cast<std::size_t>(i)] = glp_get_col_prim(P, col_foot + i);
  m.single_support = tl.single_support;
  // dv from the optimal CoP itself (exact where the CoP sits on its bounds), not the solver's
  // dv column, which carries the row's feasibility tolerance.
  if (dv_out) *dv_out = push ? push->direction * om * (m.xi - push->xi_pre) : 0.0;
  return m;
}

/// The timelines of a class: one, or the step-timing candidates.
std::vector<Timeline> candidates(const Problem& p, FootstepClass c) {
  const auto& w = p.walk;
  std::vector<Timeline> out;
  if (c != FootstepClass::StepsAndTiming) {
    out.push_back(Timeline::nominal(w));
    return out;
  }
  const Timeline nom = Timeline::make(w, std::vector<double>(static_cast<std::size_t>(w.steps), w.single_support),
                                      p.limits.double_support);
  // The current single support: the first one not over at t0.
  int cur = -1;
  for (const auto& ph : nom.phases)
    if (ph.stance >= 0 && ph.t_end > p.push_time + 1e-9) {
      cur = ph.stance;
      break;
    }
  if (cur < 0) {
    out.push_back(nom);
    return out;
  }
  double cur_start = 0;
  for (const auto& ph : nom.phases)
    if (ph.stance == cur) cur_start = ph.t_start;
  std::vector<double> grid = p.limits.singleSupportGrid();
  if (std::none_of(grid.begin(), grid.end(), [&](double d) { return std::fabs(d - w.single_support) < 1e-9; }))
    grid.push_back(w.single_support);
  const bool has_next = cur + 1 <= w.steps;
  for (double d1 : grid) {
    if (cur_start + d1 < p.push_time - 1e-9) continue;  // would have landed before t0
    for (double d2 : has_next ? grid : std::vector<double>{w.single_support}) {
      std::vector<double> ss(static_cast<std::size_t>(w.steps), w.single_support);
      ss[static_cast<std::size_t>(cur - 1)] = d1;
      if (has_next) ss[static_cast<std::size_t>(cur)] = d2;
      out.push_back(Timeline::make(w, ss, p.limits.double_support));
    }
  }
  return out;
}

}  // namespace

Result computeLimits(const Problem& p, FootstepClass c) {
  p.validate();
  Result r;
  r.cls = c;
  const bool free_steps = c != FootstepClass::Fixed;
  const auto cands = candidates(p, c);
  for (Axis axis : {Axis::X, Axis::Y}) {
    AxisLimit& al = axis == Axis::X ? r.x : r.y;
    bool have_max = false, have_min = false;
    for (const auto& tl : cands) {
      for (bool maximize : {true, false}) {
        ++r.lps;
        auto m = solveEnd(p, tl, axis, maximize, free_steps, std::nullopt, nullptr);
        if (!m) continue;
        if (maximize && (!have_max || m->xi > al.at_max.xi)) {
          al.at_max = std::move(*m);
          have_max = true;
        } else if (!maximize && (!have_min || m->xi < al.at_min.xi)) {
          al.at_min = std::move(*m);
          have_min = true;
        }
      }
    }
    if (!have_max || !have_min)
      throw std::runtime_error(std::string("viability: no feasible motion along ") + (axis == Axis::X ? "x" : "y") +
                               " for " + to_string(c) + " (the walk breaks its own limits?)");
    al.xi = {al.at_min.xi, al.at_max.xi};
  }
  return r;
}

double largestPush(const Problem& p, FootstepClass c, Axis axis, int direction, double xi_pre, int* lps) {
  p.validate();
  if (direction != 1 && direction != -1)
    throw std::invalid_argument("direction = " + std::to_string(direction) + ": expected 1 or -1");
  if (!std::isfinite(xi_pre)) throw std::invalid_argument("xi_pre must be finite");
  bool have = false;
  double best = 0.0;
  for (const auto& tl : candidates(p, c)) {
    if (lps) ++*lps;
    double dv = 0.0;
    if (!solveEnd(p, tl, axis, direction > 0, c != FootstepClass::Fixed, PushTerm{xi_pre, direction}, &dv)) continue;
    if (!have || dv > best) best = dv;
    have = true;
  }
  if (!have) throw std::runtime_error(std::string("viability: no feasible motion for ") + to_string(c));
  return best;
}

}  // namespace walk::viability
