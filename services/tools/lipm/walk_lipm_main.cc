// walk-lipm: the paper's closed loop on the cart-table model itself, without DDS.
//
//   walk-lipm --scheme qp --push-fraction 0.33 --csv qp.csv --plot qp.png
//   walk-lipm --stability --T 0.005 --N 300 --rq 1e-6
//   walk-lipm --stability-sweep
//   walk-lipm --viability [--push-time 2.5] [--json]
//
// The last line printed by a walk is one JSON object (the run summary).

#include <CLI/CLI.hpp>

#include <array>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <atomic>
#include <iomanip>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <optional>
#include <sstream>
#include <thread>

#include "common/lipm/preview.hpp"
#include "common/lipm/simulate.hpp"
#include "common/plot/figure.hpp"
#include "common/scenario/scenario.hpp"
#include "common/viability/viability.hpp"

namespace walk {
inline std::string readText(const std::string& path) {
  std::ifstream f(path);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}
}  // namespace walk

namespace {

using namespace walk;

// `walk`: the footstep plan before adaptation, drawn (its feet) when the run adapted its footsteps.
void plotRun(const std::string& path, const std::string& title, const std::vector<lipm::TickRecord>& ticks,
             double inset, const lipm::SupportSchedule& walk) {
  plot::Figure fig(1400, 900, 2, 1);
  const plot::Color com_c{0.05, 0.2, 0.7}, cop_c{0.8, 0.1, 0.1}, lim_c{0.1, 0.1, 0.1}, true_c{0.55, 0.55, 0.55};
  for (int axis = 0; axis < 2; ++axis) {
    plot::Axes& ax = fig.axes(axis, 0);
    const bool lateral = axis == 0;
    ax.title = title + (lateral ? ": lateral (y)" : ": sagittal (x)");
    ax.xlabel = "time [s]";
    ax.ylabel = lateral ? "y [m]" : "x [m]";
    plot::Series com, copv, lo, hi, tlo, thi;
    for (const auto& r : ticks) {
      com.x.push_back(r.t);
      copv.x.push_back(r.t);
      lo.x.push_back(r.t);
      hi.x.push_back(r.t);
      tlo.x.push_back(r.t);
      thi.x.push_back(r.t);
      com.y.push_back(lateral ? r.y(0) : r.x(0));
      copv.y.push_back(lateral ? r.cop_y : r.cop_x);
      lo.y.push_back(lateral ? r.bounds.y_min : r.bounds.x_min);
      hi.y.push_back(lateral ? r.bounds.y_max : r.bounds.x_max);
      tlo.y.push_back(lateral ? r.bounds_true.y_min : r.bounds_true.x_min);
      thi.y.push_back(lateral ? r.bounds_true.y_max : r.bounds_true.x_max);
    }
    com.label = "CoM";
    com.color = com_c;
    com.width_px = 3.5;
    copv.label = "CoP (LIPM, eq. 1)";
    copv.color = cop_c;
    copv.width_px = 1.2;
    lo.label = inset > 0 ? "CoP limits (" + std::to_string(static_cast<int>(std::lround(inset * 100))) + " cm inside)" : "CoP limits (feet)";
    lo.color = hi.color = lim_c;
    lo.dashed = hi.dashed = true;
    lo.width_px = hi.width_px = 1.2;
    hi.label = "";
    if (inset > 0) {
      tlo.label = "feet";
      thi.label = "";
      tlo.color = thi.color = true_c;
      tlo.dashed = thi.dashed = true;
      tlo.width_px = thi.width_px = 0.8;
      ax.series.push_back(tlo);
      ax.series.push_back(thi);
    }
    ax.series.push_back(lo);
    ax.series.push_back(hi);
    // Adaptive: the feet of the walk as planned, the feet on the ground and the next foothold the
    // plan chose.
    if (!ticks.empty() && std::isfinite(ticks.front().left_x)) {
      plot::Series wlo, whi;
      for (const auto& r : ticks) {
        const auto& b = walk.boundsAt(r.t);
        wlo.x.push_back(r.t);
        whi.x.push_back(r.t);
        wlo.y.push_back(lateral ? b.y_min : b.x_min);
        whi.y.push_back(lateral ? b.y_max : b.x_max);
      }
      wlo.label = "feet of the walk (before adaptation)";
      whi.label = "";
      wlo.color = whi.color = plot::Color{0.2, 0.65, 0.3};
      wlo.dashed = whi.dashed = true;
      wlo.width_px = whi.width_px = 0.8;
      ax.series.push_back(wlo);
      ax.series.push_back(whi);
      plot::Series lf, rf, nf;
      for (const auto& r : ticks) {
        lf.x.push_back(r.t);
        rf.x.push_back(r.t);
        lf.y.push_back(lateral ? r.left_y : r.left_x);
        rf.y.push_back(lateral ? r.right_y : r.right_x);
        if (std::isfinite(r.next_x)) {
          nf.x.push_back(r.t);
          nf.y.push_back(lateral ? r.next_y : r.next_x);
        }
      }
      lf.label = "left foot (adapted)";
      rf.label = "right foot (adapted)";
      nf.label = "next foothold (planned now)";
      lf.color = plot::Color{0.1, 0.6, 0.2};
      rf.color = plot::Color{0.6, 0.3, 0.7};
      nf.color = plot::Color{0.95, 0.6, 0.1};
      lf.width_px = rf.width_px = 1.5;
      nf.width_px = 1.0;
      nf.dashed = true;
      ax.series.push_back(lf);
      ax.series.push_back(rf);
      ax.series.push_back(nf);
    }
    ax.series.push_back(copv);
    ax.series.push_back(com);
  }
  fig.save(path);
}

int stabilitySweep() {
  const walk::lipm::LipmParams lp;
  const double horizons[] = {0.2, 0.4, 0.6, 0.8, 1.0, 1.2, 1.3, 1.4, 1.5, 2.0, 3.0};
  const int Ns[] = {10, 15, 20, 30, 50, 100, 300};
  auto table = [&](bool tau) {
    std::printf("%8s", "NT [s]");
    for (int N : Ns) std::printf(" %11s", ("N=" + std::to_string(N)).c_str());
    std::printf("\n");
    for (double H : horizons) {
      std::printf("%8.2f", H);
      for (int N : Ns) {
        const double T = H / N;
        walk::lipm::PreviewGains g(lp, walk::lipm::PreviewParams{T, N, 1e-6});
        const double m = walk::lipm::closedLoopEigenvalueMagnitudes(g, T)[0];
        if (!tau) std::printf(" %10.6f%s", m, m >= 1.0 ? "*" : " ");
        else if (m >= 1.0) std::printf(" %11s", "unstable");
        else std::printf(" %11.3f", -T / std::log(m));
      }
      std::printf("\n");
    }
  };
  std::printf("# Closed loop (14) of preview control, R/Q = 1e-6, control period = T = NT/N.\n");
  std::printf("# Spectral radius max|eig| ('*' = unstable, >= 1):\n");
  table(false);
  std::printf("\n# Slowest time constant -T/ln(max|eig|) [s]: the decay per second, comparable across N.\n");
  table(true);
  std::printf("\n# Section III: stability depends on the horizon length NT (unstable below ~1.3-1.5 s here,\n"
              "# stable from 1.5 s) and hardly on N at fixed NT.\n");
  return 0;
}

// The largest survivable push per scheme and direction on the LIPM (fixed footsteps,
// dv = f sqrt(2 g 0.5)), by bisection to `tol`, two runs at a time.
int pushSweep(const std::string& dir, double tol, double inset) {
  struct Job {
    walk::lipm::Scheme scheme;
    int direction;
    int N;
    double T;
    double result = 0;
    int runs = 0;
    std::string label() const {
      return N * T > 2.0 ? std::string(walk::lipm::to_string(scheme)) + " (NT = " + std::to_string(N * T).substr(0, 3) + " s)"
                         : walk::lipm::to_string(scheme);
    }
  };
  std::vector<Job> jobs;
  // The paper's three schemes with its parameters, and the qp with a 3 s horizon (beyond the paper).
  for (int d : {1, -1}) jobs.push_back({walk::lipm::Scheme::Tracking, d, 300, 0.005});
  for (int d : {1, -1}) jobs.push_back({walk::lipm::Scheme::Preview, d, 300, 0.005});
  for (int d : {1, -1}) jobs.push_back({walk::lipm::Scheme::Qp, d, 16, 0.1});
  for (int d : {1, -1}) jobs.push_back({walk::lipm::Scheme::Qp, d, 30, 0.1});
  std::atomic<std::size_t> next{0};
  std::mutex io;
  const auto t0 = std::chrono::steady_clock::now();
  auto worker = [&] {
    for (std::size_t i; (i = next++) < jobs.size();) {
      auto& j = jobs[i];
      walk::lipm::LipmRunConfig c;
      c.mpc = walk::lipm::MpcParams::defaults(j.scheme);
      c.mpc.N = j.N;
      c.mpc.T = j.T;
      c.mpc.inset = inset;
      c.mpc.predict_horizon = false;
      j.result = walk::lipm::largestSurvivablePush(c, j.direction, 1.0, tol, &j.runs);
      std::lock_guard<std::mutex> lock(io);
      std::fprintf(stderr, "walk-lipm sweep: %-18s dir %+d: %.1f%% (%d runs, %.1f s)\n", j.label().c_str(),
                   j.direction, 100 * j.result, j.runs,
                   std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    }
  };
  std::thread a(worker), b(worker);
  a.join();
  b.join();
  std::filesystem::create_directories(dir);
  std::ofstream md(dir + "/lipm-sweep.md"), js(dir + "/lipm-sweep.json");
  md << std::fixed << std::setprecision(1);
  md << "Largest survivable push (mass fraction, bisection to " << 100 * tol << "%), LIPM, fixed footsteps, push at 2.5 s\n\n";
  md << "| scheme | push +y (toward the left foot) | push -y (toward the right foot) | paper (robot) |\n|---|---|---|---|\n";
  const char* paper[] = {"4% survives (Fig. 5)", "20% survives (Fig. 6)", "33% survives (Figs. 8-9)", "-"};
  js << "{\"model\":\"lipm\",\"tolerance\":" << tol << ",\"results\":[";
  walk::plot::Figure fig(900, 520);
  auto& bc = fig.barChart();
  bc.title = "Largest survivable push on the LIPM (fixed footsteps, push at t = 2.5 s)";
  bc.ylabel = "mass fraction [%]";
  bc.groups = {"tracking", "preview", "qp", "qp, NT = 3 s"};
  walk::plot::BarSeries plus{"push +y", walk::plot::Color{0.1, 0.3, 0.75}, {}}, minus{"push -y", walk::plot::Color{0.85, 0.4, 0.1}, {}};
  for (std::size_t i = 0; i < jobs.size(); i += 2) {
    md << "| " << jobs[i].label() << " | " << 100 * jobs[i].result << "% | "
       << 100 * jobs[i + 1].result << "% | " << paper[i / 2] << " |\n";
    plus.values.push_back(100 * jobs[i].result);
    minus.values.push_back(100 * jobs[i + 1].result);
  }
  for (std::size_t i = 0; i < jobs.size(); ++i)
    js << (i ? "," : "") << "{\"scheme\":\"" << walk::lipm::to_string(jobs[i].scheme) << "\",\"N\":" << jobs[i].N
       << ",\"T\":" << jobs[i].T << ",\"direction\":"
       << jobs[i].direction << ",\"largest_fraction\":" << jobs[i].result << ",\"runs\":" << jobs[i].runs << "}";
  js << "]}\n";
  bc.series = {plus, minus};
  fig.save(dir + "/lipm-sweep.png");
  md.close();
  js.close();
  std::printf("%s", walk::readText(dir + "/lipm-sweep.md").c_str());
  return 0;
}

/// The capture point xi = c + cdot / omega per axis of a scheme's closed loop on the walk, at the
/// control tick where walk-lipm applies a push at t0 (no push applied).
std::pair<double, double> prePushCapturePoint(walk::lipm::Scheme scheme, const walk::scenario::Scenario& sc,
                                              double t0) {
  walk::lipm::LipmRunConfig c;
  c.mpc = walk::lipm::MpcParams::defaults(scheme);
  c.mpc.lipm = sc.mpc.lipm;
  c.mpc.inset = 0.04;
  c.mpc.predict_horizon = false;
  c.walk = sc.walk;
  const double dt = c.mpc.control_period;
  const auto k_push = static_cast<long long>(std::ceil(t0 / dt - 1e-9));
  if (k_push <= 0) return {0.0, 0.0};  // the walk starts at rest at the origin
  c.duration = static_cast<double>(k_push) * dt;
  const auto res = walk::lipm::runLipmWalk(c);
  const auto& r = res.ticks.back();
  const double w = std::sqrt(sc.mpc.lipm.gravity / sc.mpc.lipm.com_height);
  return {r.x(0) + r.x(1) / w, r.y(0) + r.y(1) / w};
}


// walk-lipm --scheme adaptive --push-sweep DIR: the adaptive scheme's largest push per direction
// (+y, -y, +x, -x) by bisection to `tol`, against its own physical limit (adaptive footsteps and
// timing, true soles, from its own pre-push capture point; common/viability).
int adaptiveSweep(const std::string& dir, double tol, const walk::scenario::Scenario& sc) {
  using walk::lipm::Axis;
  const auto start = std::chrono::steady_clock::now();
  const double t0 = sc.push.push.time;
  // The pre-push capture point of this very configuration: its closed loop, no push, up to the
  // push tick.
  double xi_x = 0.0, xi_y = 0.0;
  {
    auto c = sc.lipmRun();
    c.mpc.predict_horizon = false;
    c.push.fraction = 0.0;
    const auto k_push = static_cast<long long>(std::ceil(t0 / c.mpc.control_period - 1e-9));
    if (k_push > 0) {
      c.duration = static_cast<double>(k_push) * c.mpc.control_period;
      const auto run = walk::lipm::runLipmWalk(c);
      const auto& r = run.ticks.back();
      const double w = std::sqrt(sc.mpc.lipm.gravity / sc.mpc.lipm.com_height);
      xi_x = r.x(0) + r.x(1) / w;
      xi_y = r.y(0) + r.y(1) / w;
    }
  }
  walk::viability::Problem prob;
  prob.lipm = sc.mpc.lipm;
  prob.walk = sc.walk;
  prob.limits = sc.limits;
  prob.push_time = t0;
  const double v1 = std::sqrt(2.0 * sc.mpc.lipm.gravity * 0.5);
  struct Job {
    const char* name;
    Axis axis;
    int direction;
    double limit = 0, result = 0;
    int runs = 0;
  };
  std::vector<Job> jobs{{"+y", Axis::Y, 1}, {"-y", Axis::Y, -1}, {"+x", Axis::X, 1}, {"-x", Axis::X, -1}};
  for (auto& j : jobs)
    j.limit = walk::viability::largestPush(prob, walk::viability::FootstepClass::StepsAndTiming, j.axis, j.direction,
                                           j.axis == Axis::X ? xi_x : xi_y) / v1;
  std::atomic<std::size_t> next{0};
  std::mutex io;
  auto worker = [&] {
    for (std::size_t i; (i = next++) < jobs.size();) {
      auto& j = jobs[i];
      auto c = sc.lipmRun();
      c.mpc.predict_horizon = false;
      c.push.axis = j.axis;
      c.push.time = t0;
      // Bisection above the limit would only confirm falls: search [0, limit + 5%].
      j.result = walk::lipm::largestSurvivablePush(c, j.direction, std::min(2.0, j.limit + 0.05), tol, &j.runs);
      std::lock_guard<std::mutex> lock(io);
      std::fprintf(stderr, "walk-lipm sweep: adaptive %s: %.1f%% of limit %.1f%% (%d runs, %.1f s)\n", j.name,
                   100 * j.result, 100 * j.limit, j.runs,
                   std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    }
  };
  std::thread a(worker), b(worker);
  a.join();
  b.join();
  std::filesystem::create_directories(dir);
  std::ofstream md(dir + "/lipm-adaptive-sweep.md"), js(dir + "/lipm-adaptive-sweep.json");
  md << std::fixed << std::setprecision(1);
  md << "Largest survivable push of the adaptive scheme on the LIPM (mass fraction, bisection to " << 100 * tol
     << "%), push at " << t0 << " s, against its physical limit (adaptive footsteps and timing, true soles, from "
     << "its pre-push capture point xi = (" << std::setprecision(4) << xi_x << ", " << xi_y << ") m)\n\n"
     << std::setprecision(1);
  md << "| direction | limit | survived | ratio |\n|---|---|---|---|\n";
  js << "{\"model\":\"lipm\",\"scheme\":\"adaptive\",\"tolerance\":" << tol << ",\"xi_x\":" << xi_x
     << ",\"xi_y\":" << xi_y << ",\"results\":[";
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    const auto& j = jobs[i];
    md << "| " << j.name << " | " << 100 * j.limit << "% | " << 100 * j.result << "% | "
       << (j.limit > 0 ? 100 * j.result / j.limit : 0.0) << "% |\n";
    js << (i ? "," : "") << "{\"direction\":\"" << j.name << "\",\"limit\":" << j.limit
       << ",\"largest_fraction\":" << j.result << ",\"runs\":" << j.runs << "}";
  }
  md << "\nLateral f+ + f- = " << 100 * (jobs[0].result + jobs[1].result) << "%, sagittal "
     << 100 * (jobs[2].result + jobs[3].result) << "%; "
     << std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() << " s.\n";
  js << "]}\n";
  md.close();
  js.close();
  std::printf("%s", walk::readText(dir + "/lipm-adaptive-sweep.md").c_str());
  return 0;
}

const char* classKey(walk::viability::FootstepClass c) {
  switch (c) {
    case walk::viability::FootstepClass::Fixed: return "fixed";
    case walk::viability::FootstepClass::Steps: return "steps";
    case walk::viability::FootstepClass::StepsAndTiming: return "steps_timing";
  }
  return "?";
}

// walk-lipm --viability: the physical push limit of the LIPM (common/viability) for the walk and
// a push time, then each scheme's largest push per direction from its own pre-push state.
int viabilityReport(const walk::scenario::Scenario& sc, double t0, bool json) {
  using walk::lipm::Axis;
  using walk::viability::FootstepClass;
  const auto start = std::chrono::steady_clock::now();
  const FootstepClass classes[] = {FootstepClass::Fixed, FootstepClass::Steps, FootstepClass::StepsAndTiming};
  const double insets[] = {0.0, 0.04};
  walk::viability::Result res[3][2];
  int lps = 0;
  walk::viability::Problem prob;
  prob.lipm = sc.mpc.lipm;
  prob.walk = sc.walk;
  prob.limits = sc.limits;
  prob.push_time = t0;
  for (int c = 0; c < 3; ++c)
    for (int m = 0; m < 2; ++m) {
      prob.inset = insets[m];
      res[c][m] = walk::viability::computeLimits(prob, classes[c]);
      lps += res[c][m].lps;
    }
  const double w = prob.omega();
  const double v1 = std::sqrt(2.0 * sc.mpc.lipm.gravity * 0.5);  // dv of a 100% push [m/s]
  struct SchemeRow {
    walk::lipm::Scheme scheme;
    double xi_x, xi_y;
  };
  std::vector<SchemeRow> schemes;
  for (auto s : {walk::lipm::Scheme::Tracking, walk::lipm::Scheme::Preview, walk::lipm::Scheme::Qp,
                 walk::lipm::Scheme::Adaptive}) {
    const auto [xx, xy] = prePushCapturePoint(s, sc, t0);
    schemes.push_back({s, xx, xy});
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  // dv+ = omega (xi_max - xi), dv- = omega (xi - xi_min), per direction +y, -y, +x, -x.
  auto dvs = [&](const walk::viability::Result& r, const SchemeRow& s) {
    return std::array<double, 4>{w * (r.y.xi.max - s.xi_y), w * (s.xi_y - r.y.xi.min), w * (r.x.xi.max - s.xi_x),
                                 w * (s.xi_x - r.x.xi.min)};
  };
  const char* dirs[] = {"+y", "-y", "+x", "-x"};
  const auto& L = sc.limits;
  const walk::lipm::Stance stance_at = [&] {
    const auto sched = walk::lipm::makeWalk(sc.walk);
    return sched.phases()[static_cast<std::size_t>(sched.phaseAt(t0))].stance;
  }();
  if (json) {
    std::ostringstream o;
    o << std::setprecision(9);
    o << "{\"push_time\":" << t0 << ",\"support_at_push\":\"" << walk::lipm::to_string(stance_at) << "\",\"omega\":" << w
      << ",\"unit_speed\":" << v1
      << ",\"double_support\":\"per-axis projection of the soles' hull (upper bound on the exact 2D limit)\""
      << ",\"limits\":{\"lateral_min\":" << L.lateral_min << ",\"lateral_max\":" << L.lateral_max
      << ",\"step_forward\":" << L.step_forward << ",\"step_backward\":" << L.step_backward
      << ",\"single_support_min\":" << L.single_support_min << ",\"single_support_max\":" << L.single_support_max
      << ",\"single_support_step\":" << L.single_support_step << ",\"double_support\":" << L.double_support << "}";
    o << ",\"intervals\":[";
    for (int c = 0; c < 3; ++c)
      for (int m = 0; m < 2; ++m) {
        const auto& r = res[c][m];
        auto timing = [&](const walk::viability::Motion& mo) {
          std::ostringstream t;
          t << "[";
          for (std::size_t i = 0; i < mo.single_support.size(); ++i) t << (i ? "," : "") << mo.single_support[i];
          t << "]";
          return t.str();
        };
        o << (c || m ? "," : "") << "{\"class\":\"" << classKey(classes[c]) << "\",\"cop\":\""
          << (m ? "inset" : "soles") << "\",\"inset\":" << insets[m] << ",\"y\":{\"min\":" << r.y.xi.min
          << ",\"max\":" << r.y.xi.max << "},\"x\":{\"min\":" << r.x.xi.min << ",\"max\":" << r.x.xi.max
          << "},\"single_support\":{\"y_max\":" << timing(r.y.at_max) << ",\"y_min\":" << timing(r.y.at_min)
          << ",\"x_max\":" << timing(r.x.at_max) << ",\"x_min\":" << timing(r.x.at_min) << "}}";
      }
    o << "],\"schemes\":[";
    for (std::size_t i = 0; i < schemes.size(); ++i) {
      const auto& s = schemes[i];
      o << (i ? "," : "") << "{\"scheme\":\"" << walk::lipm::to_string(s.scheme) << "\",\"xi_x\":" << s.xi_x
        << ",\"xi_y\":" << s.xi_y << ",\"limits\":[";
      bool first = true;
      for (int c = 0; c < 3; ++c)
        for (int m = 0; m < 2; ++m) {
          const auto dv = dvs(res[c][m], s);
          for (int d = 0; d < 4; ++d) {
            o << (first ? "" : ",") << "{\"class\":\"" << classKey(classes[c]) << "\",\"cop\":\""
              << (m ? "inset" : "soles") << "\",\"direction\":\"" << dirs[d] << "\",\"dv\":" << dv[static_cast<std::size_t>(d)]
              << ",\"fraction\":" << dv[static_cast<std::size_t>(d)] / v1 << "}";
            first = false;
          }
        }
      o << "]}";
    }
    o << "],\"lps\":" << lps << ",\"wall_s\":" << wall << "}";
    std::cout << o.str() << std::endl;
    return 0;
  }
  std::printf("## Physical push limit of the LIPM (walk-lipm --viability)\n\n");
  std::printf("Walk: %d steps of %.2f m, %.2f s single / %.2f s double support, first stance %s; push at t0 = %.3f s "
              "(support: %s); h = %.2f m, omega = %.4f 1/s.\n",
              sc.walk.steps, sc.walk.step_length, sc.walk.single_support, sc.walk.double_support,
              walk::lipm::to_string(sc.walk.first_stance), t0, walk::lipm::to_string(stance_at),
              sc.mpc.lipm.com_height, w);
  std::printf("Kinematic limits: feet centres %.2f-%.2f m apart laterally, no crossing; a step within -%.2f/+%.2f m "
              "of the stance foot; single support %.2f-%.2f s (grid %.2f s), double support %.2f s.\n",
              L.lateral_min, L.lateral_max, L.step_backward, L.step_forward, L.single_support_min,
              L.single_support_max, L.single_support_step, L.double_support);
  std::printf("Double support: per-axis projection of the soles' hull (the box around both feet, as the LIPM "
              "simulation's support): an upper bound on the exact 2D limit.\n\n");
  std::printf("Capture-point interval [xi_min, xi_max] [m] from which some admissible motion keeps the LIPM "
              "viable (any controller):\n\n");
  std::printf("| class | y, true soles | y, 4 cm inset | x, true soles | x, 4 cm inset |\n|---|---|---|---|---|\n");
  for (int c = 0; c < 3; ++c) {
    std::printf("| %s |", walk::viability::to_string(classes[c]));
    for (Axis a : {Axis::Y, Axis::X})
      for (int m = 0; m < 2; ++m) {
        const auto& iv = res[c][m].axis(a).xi;
        std::printf(" [%.4f, %.4f] |", iv.min, iv.max);
      }
    std::printf("\n");
  }
  const auto& rt = res[2][0];
  // The current single support (in force at t0, or the next one) and the one after it.
  int cur = 0;
  for (const auto& ph : walk::viability::Timeline::nominal(sc.walk).phases)
    if (ph.stance >= 0 && ph.t_end > t0 + 1e-9) {
      cur = ph.stance;
      break;
    }
  auto cur2 = [&](const walk::viability::Motion& mo) {
    if (cur == 0) return std::string("-");
    char b[48];
    if (cur < static_cast<int>(mo.single_support.size()))
      std::snprintf(b, sizeof b, "%.2f/%.2f s", mo.single_support[static_cast<std::size_t>(cur - 1)],
                    mo.single_support[static_cast<std::size_t>(cur)]);
    else
      std::snprintf(b, sizeof b, "%.2f s", mo.single_support[static_cast<std::size_t>(cur - 1)]);
    return std::string(b);
  };
  std::printf("\nAdaptive timing, true soles: current/next single support at the ends: y_max %s, y_min %s, x_max %s, "
              "x_min %s.\n\n",
              cur2(rt.y.at_max).c_str(), cur2(rt.y.at_min).c_str(), cur2(rt.x.at_max).c_str(), cur2(rt.x.at_min).c_str());
  std::printf("Largest push per scheme and direction from its own pre-push capture point xi (walk-lipm's closed "
              "loop of the scheme, no push, at t0): %% of the robot's mass, f = dv / %.2f m/s, and dv [m/s] "
              "(dv+ = omega (xi_max - xi), dv- = omega (xi - xi_min)):\n\n",
              v1);
  std::printf("| scheme | xi_y [m] | xi_x [m] | class | CoP in | +y | -y | +x | -x |\n|---|---|---|---|---|---|---|---|---|\n");
  for (const auto& s : schemes)
    for (int c = 0; c < 3; ++c)
      for (int m = 0; m < 2; ++m) {
        const auto dv = dvs(res[c][m], s);
        std::printf("| %s | %.4f | %.4f | %s | %s |", walk::lipm::to_string(s.scheme), s.xi_y, s.xi_x,
                    walk::viability::to_string(classes[c]), m ? "4 cm inset" : "true soles");
        for (double v : dv) std::printf(" %.1f%% (%.3f) |", 100.0 * v / v1, v);
        std::printf("\n");
      }
  std::printf("\nComputed in %.2f s (%d linear programs, GLPK simplex; the schemes' runs to t0 included).\n", wall, lps);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "walk-lipm: Wieber 2006 on the cart-table model alone (no DDS, no robot).\n"
      "Runs the canonical walk of DESIGN.md (or a scenario) with one scheme, prints the run summary as\n"
      "JSON on its last line; or prints the closed-loop eigenvalues of eq. (14)."};
  std::string scheme_name = "qp", scenario_file, csv, png;
  std::optional<double> T, rq, dt, inset, step_length, duration, push_fraction, push_time;
  std::optional<int> N;
  std::optional<std::string> push_dir;
  bool stability = false, sweep = false, viability = false, json = false;
  std::string push_sweep_dir;
  double sweep_tol = 0.01;
  app.add_option("--scheme", scheme_name, "tracking | preview | qp | adaptive")
      ->check(CLI::IsMember({"tracking", "preview", "qp", "adaptive"}));
  app.add_option("--scenario", scenario_file, "scenario YAML (flags given here override it)");
  app.add_option("--T", T, "horizon interval [s] (default: qp 0.1, preview/tracking 0.005)");
  app.add_option("--N", N, "horizon intervals (default: qp 16, preview/tracking 300)");
  app.add_option("--rq", rq, "R/Q of preview control (default 1e-6)");
  app.add_option("--dt", dt, "control period and LIPM integration step [s] (default 0.005)");
  app.add_option("--inset", inset, "CoP safety inset inside the feet [m] (default 0.04)");
  app.add_option("--step-length", step_length, "forward step [m] (default 0.2; 0 walks in place)");
  app.add_option("--duration", duration, "simulated time [s] (default 10)");
  app.add_option("--push-fraction", push_fraction, "push: mass M as a fraction of the robot mass (dv = f sqrt(2 g 0.5))");
  app.add_option("--push-time", push_time, "push time [s] (default 2.5)");
  app.add_option("--push-dir", push_dir, "push direction: +y (left), -y, +x (forward), -x; 1 / -1 mean +y / -y");
  app.add_option("--csv", csv, "write one row per control tick to this CSV file");
  app.add_option("--plot", png, "write a paper-style figure (PNG)");
  app.add_flag("--stability", stability, "print the 3 eigenvalue magnitudes of (14) for --T --N --rq [--dt], then stable/unstable");
  app.add_flag("--stability-sweep", sweep, "print the spectral radius of (14) over horizon length NT and N");
  app.add_option("--push-sweep", push_sweep_dir,
                 "find the largest survivable push of each scheme and direction by bisection; write "
                 "lipm-sweep.{md,json,png} into this folder; with --scheme adaptive: the adaptive scheme in "
                 "+y, -y, +x, -x against its physical limit, lipm-adaptive-sweep.{md,json}");
  app.add_flag("--viability", viability,
               "print the physical push limit of the LIPM by linear programming: the capture-point interval "
               "per axis for fixed footsteps, adaptive footsteps, adaptive footsteps and timing (true soles and "
               "4 cm inset), and each scheme's largest push per direction (+y, -y, +x, -x) from its pre-push "
               "state, at --push-time (default 2.5 s); --scenario gives the walk and its limits: map");
  app.add_flag("--json", json, "with --viability: print JSON instead of Markdown");
  app.add_option("--sweep-tolerance", sweep_tol, "bisection tolerance of --push-sweep (mass fraction)")
      ->check(CLI::Range(0.001, 0.2));
  CLI11_PARSE(app, argc, argv);

  try {
    if (sweep) return stabilitySweep();
    if (!push_sweep_dir.empty() && scheme_name == "adaptive") {
      auto asc = scenario_file.empty() ? walk::scenario::defaultScenario(walk::lipm::Scheme::Adaptive)
                                       : walk::scenario::loadScenarioFile(scenario_file);
      if (asc.mpc.scheme != walk::lipm::Scheme::Adaptive) {
        const auto keep = asc.mpc;
        asc.mpc = walk::lipm::MpcParams::defaults(walk::lipm::Scheme::Adaptive);
        asc.mpc.lipm = keep.lipm;
        asc.mpc.limits = keep.limits;
      }
      if (inset) asc.mpc.inset = *inset;
      if (T) asc.mpc.T = *T;
      if (N) asc.mpc.N = *N;
      if (push_time) asc.push.push.time = *push_time;
      return adaptiveSweep(push_sweep_dir, sweep_tol, asc);
    }
    if (!push_sweep_dir.empty()) return pushSweep(push_sweep_dir, sweep_tol, inset.value_or(0.04));
    if (viability) {
      const auto vsc = scenario_file.empty() ? walk::scenario::defaultScenario(walk::lipm::Scheme::Qp)
                                             : walk::scenario::loadScenarioFile(scenario_file);
      return viabilityReport(vsc, push_time.value_or(2.5), json);
    }
    if (stability) {
      walk::lipm::PreviewParams pp{T.value_or(0.005), N.value_or(300), rq.value_or(1e-6)};
      walk::lipm::PreviewGains g(walk::lipm::LipmParams{}, pp);
      const auto m = walk::lipm::closedLoopEigenvalueMagnitudes(g, dt.value_or(pp.T));
      for (double v : m) std::printf("%.12f\n", v);
      std::printf("%s\n", m[0] < 1.0 ? "stable" : "unstable");
      return 0;
    }
    walk::scenario::Scenario sc;
    if (!scenario_file.empty()) {
      sc = walk::scenario::loadScenarioFile(scenario_file);
      if (app.count("--scheme")) {
        walk::scenario::switchScheme(sc, walk::lipm::parseScheme(scheme_name));
      }
    } else {
      sc = walk::scenario::defaultScenario(walk::lipm::parseScheme(scheme_name));
    }
    if (T) sc.mpc.T = *T;
    if (N) sc.mpc.N = *N;
    if (rq) sc.mpc.r_over_q = *rq;
    if (dt) sc.mpc.control_period = *dt;
    if (inset) sc.mpc.inset = *inset;
    if (step_length) sc.walk.step_length = *step_length;
    if (duration) sc.duration = *duration;
    if (push_fraction) sc.push.push.fraction = *push_fraction;
    if (push_time) sc.push.push.time = *push_time;
    if (push_dir) {
      try {
        sc.push.push.setDirection(*push_dir);
      } catch (const std::invalid_argument& e) {
        throw std::invalid_argument(std::string("--push-dir: ") + e.what());
      }
    }
    sc.validate();
    const auto res = walk::lipm::runLipmWalk(sc.lipmRun());
    if (!csv.empty()) walk::lipm::writeCsv(csv, res.ticks);
    if (!png.empty()) {
      char title[200];
      std::snprintf(title, sizeof title, "%s, T=%g s, N=%d, push %.0f%%", walk::lipm::to_string(sc.mpc.scheme),
                    sc.mpc.T, sc.mpc.N, 100.0 * sc.push.push.fraction);
      plotRun(png, title, res.ticks, sc.mpc.inset, walk::lipm::makeWalk(sc.walk));
    }
    std::cout << res.summary.toJson() << std::endl;
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "walk-lipm: error: " << e.what() << std::endl;
    return 2;
  }
}
