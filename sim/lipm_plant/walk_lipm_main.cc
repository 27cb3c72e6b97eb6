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
#include <optional>

#include "lipm/preview.hpp"
#include "lipm/simulate.hpp"
#include "plot/figure.hpp"
#include "scenario/scenario.hpp"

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
  CLI11_PARSE(app, argc, argv);

  try {
    if (sweep) return stabilitySweep();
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
