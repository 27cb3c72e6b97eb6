// walk-sweep: the largest survivable push of each scheme x push direction x perturbation model,
// by bisection, each run the whole distributed system (walk-launch), runs spread over the cores.
//
//   walk-sweep --base deploy/scenarios/robot-canonical-qp.yaml --out out/sweep
//
// Writes sweep.md (a Markdown table), sweep.json and sweep.png (survivable fraction per scheme)
// into --out, and one folder per run with its summary.json and logs (recordings are deleted
// unless --keep-recordings).

#include <CLI/CLI.hpp>

#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <climits>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <mutex>
#include <sstream>
#include <thread>

#include "plot/figure.hpp"
#include "scenario/scenario.hpp"
#include "service/service.hpp"

namespace fs = std::filesystem;
using namespace walk;

namespace {


struct Combo {
  std::string scheme, model;
  int direction = 1;
  double lo = 0, hi = 0;  // survives at lo, falls at hi (hi < 0: not yet known)
  int runs = 0;
  double result = 0;
  bool done = false;
  std::string label() const {
    return scheme + " " + model + " " + (direction > 0 ? "+y" : "-y");
  }
};

// One run through walk-launch; returns its exit code (0 survived, 4 did not survive).
int runOnce(const std::string& bin, const scenario::Scenario& sc, const std::string& dir, double timeout) {
  fs::create_directories(dir);
  const std::string path = dir + "/scenario.yaml";
  {
    std::ofstream f(path);
    f << scenario::toYaml(sc);
  }
  const std::string log = dir + "/launch.txt";
  const pid_t pid = fork();
  if (pid == 0) {
    FILE* f = std::fopen(log.c_str(), "w");
    if (f) {
      dup2(fileno(f), 1);
      dup2(fileno(f), 2);
    }
    const std::string launch = bin + "/walk-launch";
    const std::string t = std::to_string(timeout);
    execl(launch.c_str(), launch.c_str(), path.c_str(), "--out", dir.c_str(), "--bin", bin.c_str(), "--timeout",
          t.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  int st = 0;
  waitpid(pid, &st, 0);
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "walk-sweep: largest survivable push per scheme x direction x perturbation model, by bisection, each\n"
      "run the whole system through walk-launch."};
  std::string base, out = "out/sweep", bin = service::executableDir();
  std::vector<std::string> schemes{"tracking", "preview", "qp"}, models{"impulse", "impactor"};
  std::vector<int> dirs{1, -1};
  double tol = 0.01, hi0 = 0.5, timeout = 180;
  int jobs = 2;
  bool keep = false;
  app.add_option("--base", base, "base scenario (plant, walk, MPC parameters)")->required()->check(CLI::ExistingFile);
  app.add_option("--out", out, "output folder");
  app.add_option("--schemes", schemes, "schemes")->delimiter(',');
  app.add_option("--models", models, "perturbation models (impulse, impactor)")->delimiter(',');
  app.add_option("--dirs", dirs, "push directions (1, -1)")->delimiter(',');
  app.add_option("--tolerance", tol, "bisection tolerance (mass fraction)")->check(CLI::Range(0.001, 0.2));
  app.add_option("--max", hi0, "largest fraction tried")->check(CLI::Range(0.01, 2.0));
  app.add_option("--jobs", jobs, "runs at a time (default 2: the cores)")->check(CLI::Range(1, 64));
  app.add_option("--run-timeout", timeout, "seconds per run")->check(CLI::Range(5.0, 3600.0));
  app.add_option("--bin", bin, "folder of the walk-* executables");
  app.add_flag("--keep-recordings", keep, "keep every run's run.mcap");
  CLI11_PARSE(app, argc, argv);

  return service::runMain("walk-sweep", [&]() -> int {
    const scenario::Scenario sc0 = scenario::loadScenarioFile(base);
    std::vector<Combo> combos;
    for (const auto& s : schemes) {
      lipm::parseScheme(s);
      for (const auto& m : models) {
        if (m != "impulse" && m != "impactor") throw std::invalid_argument("--models: unknown model '" + m + "'");
        for (int d : dirs) {
          if (d != 1 && d != -1) throw std::invalid_argument("--dirs: a direction is 1 or -1, got " + std::to_string(d));
          combos.push_back({s, m, d, 0.0, -1.0});
        }
      }
    }
    fs::create_directories(out);
    service::installStopHandlers();
    std::mutex mu;
    std::atomic<int> total_runs{0};
    const auto t0 = std::chrono::steady_clock::now();
    auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
    // Each worker takes the next combination and bisects it to the end.
    std::atomic<std::size_t> next{0};
    auto worker = [&] {
      for (std::size_t i; !service::stopRequested() && (i = next++) < combos.size();) {
        Combo& c = combos[i];
        auto survives = [&](double f) {
          scenario::Scenario sc = sc0;
          scenario::switchScheme(sc, lipm::parseScheme(c.scheme));
          sc.push.push.fraction = f;
          sc.push.push.direction = c.direction;
          sc.push.model = c.model;
          std::ostringstream id;
          id << c.scheme << "-" << c.model << (c.direction > 0 ? "-plus-" : "-minus-") << std::fixed
             << std::setprecision(3) << f;
          sc.name = "sweep-" + id.str();
          const std::string dir = out + "/runs/" + id.str();
          const int rc = runOnce(bin, sc, dir, timeout);
          if (!keep) fs::remove(dir + "/run.mcap");
          ++c.runs;
          ++total_runs;
          std::lock_guard<std::mutex> lock(mu);
          std::fprintf(stderr, "walk-sweep: [%6.1f s] %-26s %5.1f%%: %s\n", elapsed(), c.label().c_str(), 100 * f,
                       rc == 0 ? "survived" : rc == 4 ? "fell" : ("run failed (exit " + std::to_string(rc) + ")").c_str());
          // A run that failed (a process died or the run timed out, e.g. the integrator stuck after a
          // violent fall) counts as not survived; its folder keeps the logs.
          return rc == 0;
        };
        double lo = 0.0, hi = hi0;
        if (survives(hi)) {
          lo = hi;
        } else {
          while (hi - lo > tol + 1e-12 && !service::stopRequested()) {
            const double mid = std::round(0.5 * (lo + hi) / (tol / 2)) * (tol / 2);
            (survives(mid) ? lo : hi) = mid;
          }
        }
        std::lock_guard<std::mutex> lock(mu);
        c.lo = lo;
        c.hi = hi;
        c.result = lo;
        c.done = true;
        std::fprintf(stderr, "walk-sweep: [%6.1f s] %-26s largest survivable push %.1f%% (falls at %.1f%%)\n",
                     elapsed(), c.label().c_str(), 100 * lo, 100 * hi);
      }
    };
    std::vector<std::thread> pool;
    std::exception_ptr error;
    std::mutex err_mu;
    for (int j = 0; j < jobs; ++j)
      pool.emplace_back([&] {
        try {
          worker();
        } catch (...) {
          std::lock_guard<std::mutex> lock(err_mu);
          error = std::current_exception();
          service::requestStop();
        }
      });
    for (auto& t : pool) t.join();
    if (error) std::rethrow_exception(error);
    if (service::stopRequested()) throw std::runtime_error("interrupted");

    std::ofstream md(out + "/sweep.md"), js(out + "/sweep.json");
    md << std::fixed << std::setprecision(1);
    md << "Largest survivable push (mass fraction of the robot, bisection to " << 100 * tol << "%), plant "
       << sc0.plant.type << ", " << total_runs << " runs in " << elapsed() << " s\n\n";
    md << "| scheme | model | push +y | push -y |\n|---|---|---|---|\n";
    js << "{\"plant\":\"" << sc0.plant.type << "\",\"tolerance\":" << tol << ",\"runs\":" << total_runs
       << ",\"wall_s\":" << elapsed() << ",\"results\":[";
    bool first = true;
    for (const auto& c : combos) {
      js << (first ? "" : ",") << "{\"scheme\":\"" << c.scheme << "\",\"model\":\"" << c.model
         << "\",\"direction\":" << c.direction << ",\"largest_survived\":" << c.lo << ",\"smallest_fell\":" << c.hi
         << ",\"runs\":" << c.runs << "}";
      first = false;
    }
    js << "]}\n";
    plot::Figure fig(1000, 560);
    auto& bc = fig.barChart();
    bc.title = "Largest survivable push (" + sc0.plant.type + " plant, push at t = " +
               std::to_string(sc0.push.push.time).substr(0, 4) + " s)";
    bc.ylabel = "mass fraction [%]";
    bc.groups = schemes;
    const walk::plot::Color palette[] = {{0.1, 0.3, 0.75}, {0.85, 0.4, 0.1}, {0.2, 0.6, 0.3}, {0.55, 0.2, 0.6}};
    int ci = 0;
    for (const auto& m : models)
      for (int d : dirs) {
        plot::BarSeries bs{m + (d > 0 ? " +y" : " -y"), palette[ci++ % 4], {}};
        for (const auto& s : schemes)
          for (const auto& c : combos)
            if (c.scheme == s && c.model == m && c.direction == d) bs.values.push_back(100 * c.result);
        bc.series.push_back(bs);
      }
    for (const auto& s : schemes)
      for (const auto& m : models) {
        md << "| " << s << " | " << m;
        for (int d : {1, -1}) {
          md << " | ";
          for (const auto& c : combos)
            if (c.scheme == s && c.model == m && c.direction == d) md << 100 * c.result << "%";
        }
        md << " |\n";
      }
    fig.save(out + "/sweep.png");
    md.close();
    std::ifstream in(out + "/sweep.md");
    std::cout << in.rdbuf();
    return 0;
  });
}
