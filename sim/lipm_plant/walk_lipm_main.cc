// walk-lipm: the paper's closed loop on the cart-table model itself, without DDS.
//
//   walk-lipm --scheme qp --push-fraction 0.33 --csv qp.csv --plot qp.png
//   walk-lipm --stability --T 0.005 --N 300 --rq 1e-6
//   walk-lipm --stability-sweep
//
// The last line printed by a walk is one JSON object (the run summary).

#include <CLI/CLI.hpp>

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

#include "lipm/preview.hpp"
#include "lipm/simulate.hpp"
#include "plot/figure.hpp"
#include "scenario/scenario.hpp"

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

void plotRun(const std::string& path, const std::string& title, const std::vector<lipm::TickRecord>& ticks,
             double inset) {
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

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "walk-lipm: Wieber 2006 on the cart-table model alone (no DDS, no robot).\n"
      "Runs the canonical walk of DESIGN.md (or a scenario) with one scheme, prints the run summary as\n"
      "JSON on its last line; or prints the closed-loop eigenvalues of eq. (14)."};
  std::string scheme_name = "qp", scenario_file, csv, png;
  std::optional<double> T, rq, dt, inset, step_length, duration, push_fraction, push_time;
  std::optional<int> N, push_dir;
  bool stability = false, sweep = false;
  std::string push_sweep_dir;
  double sweep_tol = 0.01;
  app.add_option("--scheme", scheme_name, "tracking | preview | qp")->check(CLI::IsMember({"tracking", "preview", "qp"}));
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
  app.add_option("--push-dir", push_dir, "push direction: 1 toward +y, -1 toward -y")->check(CLI::IsMember({1, -1}));
  app.add_option("--csv", csv, "write one row per control tick to this CSV file");
  app.add_option("--plot", png, "write a paper-style figure (PNG)");
  app.add_flag("--stability", stability, "print the 3 eigenvalue magnitudes of (14) for --T --N --rq [--dt], then stable/unstable");
  app.add_flag("--stability-sweep", sweep, "print the spectral radius of (14) over horizon length NT and N");
  app.add_option("--push-sweep", push_sweep_dir,
                 "find the largest survivable push of each scheme and direction by bisection; write "
                 "lipm-sweep.{md,json,png} into this folder");
  app.add_option("--sweep-tolerance", sweep_tol, "bisection tolerance of --push-sweep (mass fraction)")
      ->check(CLI::Range(0.001, 0.2));
  CLI11_PARSE(app, argc, argv);

  try {
    if (sweep) return stabilitySweep();
    if (!push_sweep_dir.empty()) return pushSweep(push_sweep_dir, sweep_tol, inset.value_or(0.04));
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
        const auto s = walk::lipm::parseScheme(scheme_name);
        if (s != sc.mpc.scheme) {
          const auto keep = sc.mpc;
          sc.mpc = walk::lipm::MpcParams::defaults(s);
          sc.mpc.lipm = keep.lipm;
          sc.mpc.inset = keep.inset;
          sc.mpc.control_period = keep.control_period;
        }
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
    if (push_dir) sc.push.push.direction = *push_dir;
    sc.validate();
    const auto res = walk::lipm::runLipmWalk(sc.lipmRun());
    if (!csv.empty()) walk::lipm::writeCsv(csv, res.ticks);
    if (!png.empty()) {
      char title[200];
      std::snprintf(title, sizeof title, "%s, T=%g s, N=%d, push %.0f%%", walk::lipm::to_string(sc.mpc.scheme),
                    sc.mpc.T, sc.mpc.N, 100.0 * sc.push.push.fraction);
      plotRun(png, title, res.ticks, sc.mpc.inset);
    }
    std::cout << res.summary.toJson() << std::endl;
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "walk-lipm: error: " << e.what() << std::endl;
    return 2;
  }
}
