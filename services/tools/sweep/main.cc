// walk-sweep: the largest survivable push of each scheme x push direction x perturbation model,
// each run the whole distributed system (walk-launch), runs spread over the cores. By bisection
// (default), by a monotonicity scan upward (--scan), or by bisection and then a scan of every
// fraction below its result (--verify); the decision logic is services/tools/sweep/search.hpp.
//
//   walk-sweep --base deploy/scenarios/robot-canonical-qp.yaml --out out/sweep
//   walk-sweep --base deploy/scenarios/robot-canonical-qp.yaml --verify --physical-limits --dirs +y,-y,+x,-x
//
// Writes sweep.md (Markdown tables), sweep.json and sweep.png (survivable fraction per direction
// and scheme, the physical limits as markers) into --out, and one folder per run with its
// summary.json and logs (recordings are deleted unless --keep-recordings). --physical-limits adds,
// per scheme and direction, the largest push any controller of the LIPM could survive from the
// robot's own capture point at the push time (an unpushed run of the scheme, ground truth) and
// `walk-lipm --viability`'s capture-point interval.

#include <CLI/CLI.hpp>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <map>
#include <mutex>
#include <optional>
#include <sstream>
#include <thread>

#include "common/plot/figure.hpp"
#include "common/scenario/scenario.hpp"
#include "common/service/process.hpp"
#include "services/tools/launcher/evaluate.hpp"
#include "services/tools/sweep/search.hpp"

namespace fs = std::filesystem;
using namespace walk;

namespace {

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

const char* kDirNames = "+y, -y, +x, -x (1 and -1 mean +y and -y)";

// A push direction from its name (`--dirs`), canonical name kept.
lipm::Push parseDirection(const std::string& name) {
  lipm::Push p;
  try {
    p.setDirection(name);
  } catch (const std::invalid_argument&) {
    throw std::invalid_argument("--dirs: unknown direction '" + name + "', expected " + kDirNames);
  }
  return p;
}

// "plus-y" for "+y": a folder name.
std::string dirSlug(const std::string& name) { return (name[0] == '+' ? "plus-" : "minus-") + name.substr(1); }

struct Combo {
  std::string scheme, model, dir;  // dir: "+y", "-y", "+x" or "-x"
  lipm::Push push;                 // axis and direction
  sweep::Search search;
  double wall_s = 0;
  double physical_limit = NAN;     // fraction of the mass (NaN: unknown)
  std::string label() const { return scheme + " " + model + " " + dir; }
};

// The physical limit of one scheme: its unpushed capture point at the push time and the
// largest push per direction.
struct SchemeLimit {
  std::string scheme, footstep_class;
  double t = NAN, xi_x = NAN, xi_y = NAN;
  std::map<std::string, double> dv, fraction;  // per direction name
};

// Runs argv with stdout and stderr into `log`; forwards a stop request (SIGINT/SIGTERM of
// walk-sweep) as SIGTERM, then SIGKILL 20 s later. Returns the exit code (-1: killed).
int runProcess(const std::vector<std::string>& argv, const std::string& log, const std::string& stdout_file = "") {
  const pid_t pid = fork();
  if (pid == 0) {
    FILE* f = std::fopen(log.c_str(), "w");
    if (f) {
      dup2(fileno(f), 2);
      dup2(fileno(f), 1);
    }
    if (!stdout_file.empty()) {
      FILE* o = std::fopen(stdout_file.c_str(), "w");
      if (o) dup2(fileno(o), 1);
    }
    std::vector<char*> a;
    for (const auto& s : argv) a.push_back(const_cast<char*>(s.c_str()));
    a.push_back(nullptr);
    execv(a[0], a.data());
    _exit(127);
  }
  if (pid < 0) throw std::runtime_error("fork failed for " + argv[0]);
  int st = 0;
  bool termed = false;
  Clock::time_point term_at;
  for (;;) {
    const pid_t w = waitpid(pid, &st, WNOHANG);
    if (w == pid) break;
    if (service::stopRequested() && !termed) {
      kill(pid, SIGTERM);
      termed = true;
      term_at = Clock::now();
    }
    if (termed && secondsSince(term_at) > 20) {
      kill(pid, SIGKILL);
      waitpid(pid, &st, 0);
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

// One run through walk-launch, without walk-viz (no one watches a sweep's runs; it cost a robot
// run 12% of its CPU time); returns its exit code (0 survived, 4 did not survive).
int runOnce(const std::string& bin, const scenario::Scenario& sc, const std::string& dir, double timeout) {
  fs::create_directories(dir);
  const std::string path = dir + "/scenario.yaml";
  {
    std::ofstream f(path);
    f << scenario::toYaml(sc);
  }
  return runProcess({bin + "/walk-launch", path, "--out", dir, "--bin", bin, "--timeout", std::to_string(timeout),
                     "--viz", "off"},
                    dir + "/launch.txt");
}

// The line of a run's logs that says a process rejected the push (e.g. a direction the plant
// refuses), or "" if none did: such a run was not pushed and must not count.
std::string pushRejected(const std::string& dir) {
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir + "/logs", ec)) {
    std::ifstream f(e.path());
    for (std::string line; std::getline(f, line);)
      if (line.find("perturbation") != std::string::npos && line.find("rejected") != std::string::npos) return line;
  }
  return "";
}

// Ground-truth CoM (x, y) position and velocity of a finished run at time t: the robot's
// ticks.csv (walk-launch writes it on the robot), else the recording's plant ticks.
std::array<double, 5> groundTruthAt(const std::string& dir, double t) {
  std::array<double, 5> best{NAN, NAN, NAN, NAN, NAN};  // t, x, y, vx, vy
  double best_dt = 1e9;
  auto take = [&](double tt, double x, double y, double vx, double vy) {
    if (std::abs(tt - t) < best_dt) {
      best_dt = std::abs(tt - t);
      best = {tt, x, y, vx, vy};
    }
  };
  if (fs::exists(dir + "/ticks.csv")) {
    std::ifstream f(dir + "/ticks.csv");
    std::string line;
    std::getline(f, line);
    std::map<std::string, std::size_t> col;
    {
      std::stringstream hs(line);
      std::size_t i = 0;
      for (std::string c; std::getline(hs, c, ',');) col[c] = i++;
    }
    for (const char* c : {"t", "com_x", "com_y", "vel_x", "vel_y"})
      if (!col.count(c)) throw std::runtime_error(dir + "/ticks.csv: no column " + c);
    while (std::getline(f, line)) {
      std::vector<double> v;
      std::stringstream ls(line);
      for (std::string c; std::getline(ls, c, ',');) v.push_back(std::strtod(c.c_str(), nullptr));
      if (v.size() < col.size()) continue;
      take(v[col["t"]], v[col["com_x"]], v[col["com_y"]], v[col["vel_x"]], v[col["vel_y"]]);
    }
  } else {
    const auto ev = launcher::evaluateRecording(dir + "/run.mcap", 0.0);
    for (const auto& s : ev.samples) take(s.t, s.x(0), s.y(0), s.x(1), s.y(1));
  }
  if (best_dt > 0.002)
    throw std::runtime_error(dir + ": no ground-truth sample within 2 ms of t = " + std::to_string(t) + " s");
  return best;
}

// --physical-limits: one unpushed run per scheme, walk-lipm --viability --json on the base
// scenario, the largest push per direction from each scheme's capture point at the push time.
std::vector<SchemeLimit> physicalLimits(const std::string& bin, const std::string& base_file,
                                        const scenario::Scenario& sc0, const std::vector<std::string>& schemes,
                                        const std::vector<std::string>& dirs, const std::string& out, double timeout,
                                        bool keep, int jobs, Clock::time_point t0) {
  const double t_push = sc0.push.push.time;
  const std::string vdir = out + "/physical-limits";
  fs::create_directories(vdir);
  const int vrc = runProcess({bin + "/walk-lipm", "--viability", "--json", "--scenario", base_file, "--push-time",
                              std::to_string(t_push)},
                             vdir + "/viability.txt", vdir + "/viability.json");
  if (vrc != 0)
    throw std::runtime_error("walk-lipm --viability failed (exit " + std::to_string(vrc) + "), see " + vdir +
                             "/viability.txt");
  nlohmann::json vj;
  {
    std::ifstream f(vdir + "/viability.json");
    vj = nlohmann::json::parse(f);
  }
  const double omega = vj.at("omega").get<double>();
  // A push of fraction f changes the CoM velocity by f sqrt(2 g h) (h the drop height).
  const double unit = std::sqrt(2.0 * sc0.mpc.lipm.gravity * sc0.push.push.drop_height);
  std::vector<SchemeLimit> res(schemes.size());
  std::atomic<std::size_t> next{0};
  std::mutex mu;
  std::exception_ptr error;
  auto work = [&] {
    try {
      for (std::size_t i; !service::stopRequested() && (i = next++) < schemes.size();) {
        SchemeLimit& L = res[i];
        L.scheme = schemes[i];
        L.footstep_class = lipm::parseScheme(schemes[i]) == lipm::Scheme::Adaptive ? "steps_timing" : "fixed";
        scenario::Scenario sc = sc0;
        scenario::switchScheme(sc, lipm::parseScheme(schemes[i]));
        sc.push.push.fraction = 0.0;
        sc.name = "sweep-unpushed-" + schemes[i];
        const std::string dir = vdir + "/" + schemes[i];
        const int rc = runOnce(bin, sc, dir, timeout);
        {
          std::lock_guard<std::mutex> lock(mu);
          std::fprintf(stderr, "walk-sweep: [%6.1f s] physical limit: unpushed %s run %s\n", secondsSince(t0),
                       schemes[i].c_str(), rc == 0 ? "survived" : ("exit " + std::to_string(rc)).c_str());
        }
        if (rc != 0 && rc != 4)
          throw std::runtime_error("the unpushed " + schemes[i] + " run failed (exit " + std::to_string(rc) +
                                   "), see " + dir + "/launch.txt");
        const auto g = groundTruthAt(dir, t_push);
        if (!keep) fs::remove(dir + "/run.mcap");
        L.t = g[0];
        L.xi_x = g[1] + g[3] / omega;
        L.xi_y = g[2] + g[4] / omega;
        const nlohmann::json* iv = nullptr;
        for (const auto& c : vj.at("intervals"))
          if (c.at("class") == L.footstep_class && c.at("cop") == "soles") iv = &c;
        if (!iv) throw std::runtime_error("walk-lipm --viability: no interval of class " + L.footstep_class);
        for (const auto& d : dirs) {
          const lipm::Push p = parseDirection(d);
          const auto& a = iv->at(p.axis == lipm::Axis::Y ? "y" : "x");
          const double xi = p.axis == lipm::Axis::Y ? L.xi_y : L.xi_x;
          const double dv = p.direction > 0 ? omega * (a.at("max").get<double>() - xi)
                                            : omega * (xi - a.at("min").get<double>());
          L.dv[d] = dv;
          L.fraction[d] = dv / unit;
        }
      }
    } catch (...) {
      std::lock_guard<std::mutex> lock(mu);
      error = std::current_exception();
      service::requestStop();
    }
  };
  std::vector<std::thread> pool;
  for (int j = 0; j < std::min<int>(jobs, static_cast<int>(schemes.size())); ++j) pool.emplace_back(work);
  for (auto& t : pool) t.join();
  if (error) std::rethrow_exception(error);
  return res;
}

// --limits FILE: the physical limits of an earlier sweep.json ("physical_limits").
std::vector<SchemeLimit> readLimits(const std::string& file) {
  std::ifstream f(file);
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(f);
  } catch (const std::exception& e) {
    throw std::invalid_argument("--limits: " + file + " is not JSON: " + e.what());
  }
  if (!j.contains("physical_limits"))
    throw std::invalid_argument("--limits: " + file + " has no \"physical_limits\" (a sweep.json of --physical-limits)");
  std::vector<SchemeLimit> res;
  for (const auto& s : j.at("physical_limits")) {
    SchemeLimit L;
    L.scheme = s.at("scheme").get<std::string>();
    L.footstep_class = s.value("class", "");
    L.t = s.value("t", NAN);
    L.xi_x = s.value("xi_x", NAN);
    L.xi_y = s.value("xi_y", NAN);
    for (const auto& [d, v] : s.at("fraction").items()) L.fraction[d] = v.get<double>();
    for (const auto& [d, v] : s.value("dv", nlohmann::json::object()).items()) L.dv[d] = v.get<double>();
    res.push_back(L);
  }
  return res;
}

std::string pct(double f, int prec = 1) {
  if (!std::isfinite(f)) return "-";
  std::ostringstream o;
  o << std::fixed << std::setprecision(prec) << 100 * f << "%";
  return o.str();
}

// JSON number or null.
std::string num(double v) {
  if (!std::isfinite(v)) return "null";
  std::ostringstream o;
  o << std::setprecision(9) << v;
  return o.str();
}

// A sweep's inputs and results, shared by its stages.
struct Sweep {
  sweep::SearchSettings ss;
  scenario::Scenario sc0;
  std::vector<std::string> schemes, models, dir_names;
  std::vector<Combo> combos;
  std::vector<SchemeLimit> limits;
  int runs_done = 0;
  double wall = 0;
  std::string out;
};

const char* modeDescription(sweep::Mode mode) {
  return mode == sweep::Mode::Scan     ? "monotonicity scan"
         : mode == sweep::Mode::Verify ? "bisection, then a scan below its result"
                                       : "bisection";
}

// Searches every combination to its end, `jobs` runs at a time, each run the whole system
// (runOnce). Rethrows the first error of a worker; stops at a stop request.
void runSearches(Sweep& w, const std::string& bin, double timeout, bool keep, int jobs, Clock::time_point t0) {
  std::mutex mu;
  int& runs_done = w.runs_done;
  auto& combos = w.combos;
  const auto& sc0 = w.sc0;
  const std::string& out = w.out;
  auto estimate = [&] {  // under mu
    int n = runs_done;
    for (const auto& c : combos) n += c.search.remainingEstimate();
    return n;
  };
  // Each worker takes the next combination and searches it to the end.
  std::atomic<std::size_t> next{0};
  auto worker = [&] {
    for (std::size_t i; !service::stopRequested() && (i = next++) < combos.size();) {
      Combo& c = combos[i];
      const auto c0 = Clock::now();
      for (;;) {
        std::optional<double> f;
        {
          std::lock_guard<std::mutex> lock(mu);
          f = c.search.next();
        }
        if (!f || service::stopRequested()) break;
        scenario::Scenario sc = sc0;
        scenario::switchScheme(sc, lipm::parseScheme(c.scheme));
        sc.push.push.fraction = *f;
        sc.push.push.axis = c.push.axis;
        sc.push.push.direction = c.push.direction;
        sc.push.model = c.model;
        std::ostringstream id;
        id << c.scheme << "-" << c.model << "-" << dirSlug(c.dir) << "-" << std::fixed << std::setprecision(3) << *f;
        sc.name = "sweep-" + id.str();
        const std::string dir = out + "/runs/" + id.str();
        const int rc = runOnce(bin, sc, dir, timeout);
        if (service::stopRequested()) break;
        if (!keep) fs::remove(dir + "/run.mcap");
        if (const std::string why = pushRejected(dir); !why.empty())
          throw std::runtime_error(c.label() + " " + pct(*f) + ": the push was not applied (" + why + "), see " + dir +
                                   "/logs; the sweep stops rather than count an unpushed run");
        // A run that failed (a process died or the run timed out, e.g. the integrator stuck after a
        // violent fall) counts as not survived; its folder keeps the logs.
        std::lock_guard<std::mutex> lock(mu);
        c.search.record(*f, rc == 0);
        ++runs_done;
        std::fprintf(stderr, "walk-sweep: [%7.1f s] %-24s %5.1f%%: %-9s (run %d of ~%d)\n", secondsSince(t0),
                     c.label().c_str(), 100 * *f,
                     rc == 0 ? "survived" : rc == 4 ? "fell" : ("run failed (exit " + std::to_string(rc) + ")").c_str(),
                     runs_done, estimate());
      }
      if (service::stopRequested()) break;
      std::lock_guard<std::mutex> lock(mu);
      c.wall_s = secondsSince(c0);
      const auto o = c.search.outcome();
      std::string extra;
      for (double v : o.contradictions) extra += (extra.empty() ? "" : ", ") + pct(v);
      std::fprintf(stderr, "walk-sweep: [%7.1f s] %-24s largest survivable push %s (first fall %s%s%s), %d runs, %.0f s\n",
                   secondsSince(t0), c.label().c_str(), pct(o.limit).c_str(), pct(o.first_fall < 0 ? NAN : o.first_fall).c_str(),
                   extra.empty() ? "" : "; survived above it: ", extra.c_str(), o.runs, c.wall_s);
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
}

// sweep.md: the limits per scheme x model x direction, the searches, the physical limits.
void writeMarkdown(std::ostream& md, const Sweep& w) {
  const auto& ss = w.ss;
  const auto& sc0 = w.sc0;
  const auto& schemes = w.schemes;
  const auto& models = w.models;
  const auto& dir_names = w.dir_names;
  const auto& combos = w.combos;
  const auto& limits = w.limits;
  const auto& runs_done = w.runs_done;
  const auto& wall = w.wall;
  const bool have_limits = !limits.empty();
  md << std::fixed << std::setprecision(1);
  const char* how = modeDescription(ss.mode);
  md << "Largest survivable push (mass fraction of the robot; " << how;
  if (ss.mode != sweep::Mode::Scan) md << ", tolerance " << 100 * ss.tolerance << "%";
  if (ss.mode != sweep::Mode::Bisect) md << ", step " << 100 * ss.step << "%";
  if (ss.mode == sweep::Mode::Scan) md << ", " << ss.beyond << " beyond the first fall";
  md << "), plant " << sc0.plant.type << " (" << sc0.plant.mode << "), push at t = " << sc0.push.push.time
     << " s, " << runs_done << " runs in " << wall << " s\n\n";
  md << "| scheme | model |";
  for (const auto& d : dir_names) md << " " << d << " |";
  md << "\n|---|---|";
  for (std::size_t i = 0; i < dir_names.size(); ++i) md << "---|";
  md << "\n";
  for (const auto& s : schemes)
    for (const auto& m : models) {
      md << "| " << s << " | " << m << " |";
      for (const auto& d : dir_names)
        for (const auto& c : combos)
          if (c.scheme == s && c.model == m && c.dir == d) {
            const auto o = c.search.outcome();
            md << " " << pct(o.limit) << (o.monotonic() ? "" : " (not monotonic)");
            if (have_limits) md << " of " << pct(c.physical_limit);
            md << " |";
          }
      md << "\n";
    }
  if (have_limits) md << "\n(x of y: survived of the physical limit y.)\n";
  md << "\n| scheme | model | direction | largest survived | first fall | survived above the first fall |";
  if (ss.mode != sweep::Mode::Scan) md << " bisection |";
  md << " runs | wall [s] |";
  if (have_limits) md << " physical limit | ratio |";
  md << "\n|---|---|---|---|---|---|";
  if (ss.mode != sweep::Mode::Scan) md << "---|";
  md << "---|---|";
  if (have_limits) md << "---|---|";
  md << "\n";
  for (const auto& c : combos) {
    const auto o = c.search.outcome();
    std::string extra;
    for (double v : o.contradictions) extra += (extra.empty() ? "" : ", ") + pct(v);
    md << "| " << c.scheme << " | " << c.model << " | " << c.dir << " | " << pct(o.limit) << " | "
       << (o.first_fall < 0 ? std::string("none up to ") + pct(ss.max) : pct(o.first_fall)) << " | "
       << (extra.empty() ? "none" : extra) << " |";
    if (ss.mode != sweep::Mode::Scan)
      md << " " << pct(c.search.bisectionLo()) << " survived, " << pct(c.search.bisectionHi()) << " fell |";
    md << " " << o.runs << " | " << std::setprecision(0) << c.wall_s << std::setprecision(1) << " |";
    if (have_limits)
      md << " " << pct(c.physical_limit) << " | "
         << (std::isfinite(c.physical_limit) && c.physical_limit > 0 ? pct(o.limit / c.physical_limit, 0) : "-") << " |";
    md << "\n";
  }
  if (have_limits) {
    md << "\nPhysical limit (walk-lipm --viability, true soles, from the scheme's own capture point at the push "
          "time, ground truth of its unpushed run): largest push any controller of the LIPM could survive\n\n"
       << "| scheme | class | xi_x [m] | xi_y [m] |";
    for (const auto& d : dir_names) md << " " << d << " |";
    md << "\n|---|---|---|---|";
    for (std::size_t i = 0; i < dir_names.size(); ++i) md << "---|";
    md << "\n";
    for (const auto& L : limits) {
      md << "| " << L.scheme << " | " << L.footstep_class << " | " << std::setprecision(4) << L.xi_x << " | "
         << L.xi_y << " |" << std::setprecision(1);
      for (const auto& d : dir_names) {
        md << " " << (L.fraction.count(d) ? pct(L.fraction.at(d)) : "-");
        if (L.dv.count(d)) md << " (" << std::setprecision(3) << L.dv.at(d) << " m/s)" << std::setprecision(1);
        md << " |";
      }
      md << "\n";
    }
  }

}

// sweep.json: the same as data.
void writeJson(std::ostream& js, const Sweep& w) {
  const auto& ss = w.ss;
  const auto& sc0 = w.sc0;
  const auto& combos = w.combos;
  const auto& limits = w.limits;
  const auto& runs_done = w.runs_done;
  const auto& wall = w.wall;
  const bool have_limits = !limits.empty();
  js << "{\"plant\":\"" << sc0.plant.type << "\",\"mode\":\"" << sweep::to_string(ss.mode) << "\",\"max\":" << ss.max
     << ",\"tolerance\":" << ss.tolerance << ",\"step\":" << ss.step << ",\"scan_beyond\":" << ss.beyond
     << ",\"push_time\":" << sc0.push.push.time << ",\"runs\":" << runs_done << ",\"wall_s\":" << wall
     << ",\"results\":[";
  bool first = true;
  for (const auto& c : combos) {
    const auto o = c.search.outcome();
    js << (first ? "" : ",") << "{\"scheme\":\"" << c.scheme << "\",\"model\":\"" << c.model << "\",\"direction\":\""
       << c.dir << "\",\"largest_survived\":" << num(o.limit)
       << ",\"smallest_fell\":" << num(o.first_fall < 0 ? NAN : o.first_fall) << ",\"monotonic\":"
       << (o.monotonic() ? "true" : "false") << ",\"survived_above_first_fall\":[";
    for (std::size_t k = 0; k < o.contradictions.size(); ++k) js << (k ? "," : "") << num(o.contradictions[k]);
    js << "]";
    if (ss.mode != sweep::Mode::Scan)
      js << ",\"bisection\":{\"survived\":" << num(c.search.bisectionLo()) << ",\"fell\":" << num(c.search.bisectionHi())
         << "}";
    js << ",\"runs\":" << o.runs << ",\"wall_s\":" << num(c.wall_s) << ",\"tried\":[";
    bool f1 = true;
    for (const auto& [f, ok] : c.search.results()) {
      js << (f1 ? "" : ",") << "{\"fraction\":" << num(f) << ",\"survived\":" << (ok ? "true" : "false") << "}";
      f1 = false;
    }
    js << "],\"physical_limit\":" << num(c.physical_limit) << ",\"ratio\":"
       << num(std::isfinite(c.physical_limit) && c.physical_limit > 0 ? o.limit / c.physical_limit : NAN) << "}";
    first = false;
  }
  js << "]";
  if (have_limits) {
    js << ",\"physical_limits\":[";
    for (std::size_t i = 0; i < limits.size(); ++i) {
      const auto& L = limits[i];
      js << (i ? "," : "") << "{\"scheme\":\"" << L.scheme << "\",\"class\":\"" << L.footstep_class
         << "\",\"cop\":\"soles\",\"t\":" << num(L.t) << ",\"xi_x\":" << num(L.xi_x) << ",\"xi_y\":" << num(L.xi_y)
         << ",\"dv\":{";
      bool f1 = true;
      for (const auto& [d, v] : L.dv) {
        js << (f1 ? "" : ",") << "\"" << d << "\":" << num(v);
        f1 = false;
      }
      js << "},\"fraction\":{";
      f1 = true;
      for (const auto& [d, v] : L.fraction) {
        js << (f1 ? "" : ",") << "\"" << d << "\":" << num(v);
        f1 = false;
      }
      js << "}}";
    }
    js << "]";
  }
  js << "}\n";

}

// sweep.png: groups = directions, a bar per scheme (x model), the physical limits as markers.
void drawFigure(const std::string& path, const Sweep& w) {
  const auto& ss = w.ss;
  const auto& sc0 = w.sc0;
  const auto& schemes = w.schemes;
  const auto& models = w.models;
  const auto& dir_names = w.dir_names;
  const auto& combos = w.combos;
  const char* how = modeDescription(ss.mode);
  plot::Figure fig(1000, 560);
  auto& bc = fig.barChart();
  std::ostringstream title;
  title << "Largest survivable push (" << sc0.plant.type << " plant, " << how << ", push at t = " << std::setprecision(3)
        << sc0.push.push.time << " s)";
  bc.title = title.str();
  bc.ylabel = "mass fraction [%]";
  bc.groups = dir_names;
  bc.value_format = "%.1f";
  bc.marker_label = "physical limit (LIPM)";
  const walk::plot::Color palette[] = {{0.1, 0.3, 0.75}, {0.85, 0.4, 0.1}, {0.2, 0.6, 0.3},
                                       {0.55, 0.2, 0.6}, {0.5, 0.5, 0.5},  {0.8, 0.2, 0.3}};
  int ci = 0;
  for (const auto& s : schemes)
    for (const auto& m : models) {
      plot::BarSeries bs{models.size() > 1 ? s + " " + m : s, palette[ci++ % 6], {}, {}};
      for (const auto& d : dir_names)
        for (const auto& c : combos)
          if (c.scheme == s && c.model == m && c.dir == d) {
            bs.values.push_back(100 * c.search.outcome().limit);
            bs.markers.push_back(100 * c.physical_limit);
          }
      bc.series.push_back(bs);
    }
  fig.save(path);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "walk-sweep: largest survivable push per scheme x direction x perturbation model, each run the whole\n"
      "system through walk-launch: by bisection (default), a monotonicity scan (--scan) or bisection then a\n"
      "scan below its result (--verify); --physical-limits adds the LIPM's limit from each scheme's own\n"
      "capture point (walk-lipm --viability)."};
  std::string base, out = "out/sweep", bin = service::executableDir(), limits_file;
  std::vector<std::string> schemes{"tracking", "preview", "qp"}, models{"impulse", "impactor"};
  std::vector<std::string> dirs{"+y", "-y", "+x", "-x"};
  sweep::SearchSettings ss;
  app.option_defaults()->always_capture_default();
  double timeout = 180;
  int jobs = 2;
  bool keep = false, scan = false, verify = false, want_limits = false;
  app.add_option("--base", base, "base scenario (plant, walk, MPC parameters)")->required()->check(CLI::ExistingFile);
  app.add_option("--out", out, "output folder");
  app.add_option("--schemes", schemes, "schemes (tracking, preview, qp, adaptive)")->delimiter(',');
  app.add_option("--models", models, "perturbation models (impulse, impactor)")->delimiter(',');
  app.add_option("--dirs", dirs, std::string("push directions: ") + kDirNames)->delimiter(',');
  app.add_option("--tolerance", ss.tolerance, "bisection tolerance (mass fraction)")->check(CLI::Range(0.001, 0.2));
  app.add_option("--max", ss.max, "largest fraction tried")->check(CLI::Range(0.01, 2.0));
  auto* o_scan = app.add_flag("--scan", scan,
                              "monotonicity scan instead of bisection: every fraction from --step upward by --step "
                              "until the first fall, then --scan-beyond more");
  auto* o_verify = app.add_flag("--verify", verify, "bisection, then every fraction k * --step below its result");
  o_scan->excludes(o_verify);
  app.add_option("--step", ss.step, "scan step (mass fraction)")->check(CLI::Range(0.001, 0.5));
  app.add_option("--scan-beyond", ss.beyond, "fractions run above the first fall (--scan)")->check(CLI::Range(0, 100));
  app.add_flag("--physical-limits", want_limits,
               "one unpushed run per scheme and walk-lipm --viability: the physical limit per scheme and direction");
  app.add_option("--limits", limits_file, "physical limits from an earlier sweep.json (instead of --physical-limits)")
      ->check(CLI::ExistingFile);
  app.add_option("--jobs", jobs, "runs at a time (default 2: the cores)")->check(CLI::Range(1, 64));
  app.add_option("--run-timeout", timeout, "seconds per run")->check(CLI::Range(5.0, 3600.0));
  app.add_option("--bin", bin, "folder of the walk-* executables");
  app.add_flag("--keep-recordings", keep, "keep every run's run.mcap");
  CLI11_PARSE(app, argc, argv);
  ss.mode = scan ? sweep::Mode::Scan : verify ? sweep::Mode::Verify : sweep::Mode::Bisect;

  return service::runMain("walk-sweep", [&]() -> int {
    if (want_limits && !limits_file.empty()) throw std::invalid_argument("--physical-limits and --limits exclude each other");
    try {
      ss.validate();
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(std::string("--max/--tolerance/--step/--scan-beyond: ") + e.what());
    }
    Sweep w;
    w.ss = ss;
    w.schemes = schemes;
    w.models = models;
    w.out = out;
    w.sc0 = scenario::loadScenarioFile(base);
    const scenario::Scenario& sc0 = w.sc0;
    std::vector<std::string>& dir_names = w.dir_names;
    for (const auto& d : dirs) {
      const std::string n = parseDirection(d).directionName();
      if (std::find(dir_names.begin(), dir_names.end(), n) == dir_names.end()) dir_names.push_back(n);
    }
    for (const auto& s : schemes) {
      try {
        lipm::parseScheme(s);
      } catch (const std::invalid_argument& e) {
        throw std::invalid_argument(std::string("--schemes: ") + e.what());
      }
    }
    for (const auto& m : models)
      if (m != "impulse" && m != "impactor")
        throw std::invalid_argument("--models: unknown model '" + m + "', expected impulse or impactor");
    std::vector<Combo>& combos = w.combos;
    for (const auto& s : schemes)
      for (const auto& m : models)
        for (const auto& d : dir_names) combos.push_back({s, m, d, parseDirection(d), sweep::Search(ss)});
    fs::create_directories(out);
    service::installStopHandlers(30.0, 130);
    const auto t0 = Clock::now();

    std::vector<SchemeLimit>& limits = w.limits;
    if (want_limits) limits = physicalLimits(bin, base, sc0, schemes, dir_names, out, timeout, keep, jobs, t0);
    if (!limits_file.empty()) limits = readLimits(limits_file);
    if (service::stopRequested()) throw std::runtime_error("interrupted");
    for (auto& c : combos)
      for (const auto& L : limits)
        if (L.scheme == c.scheme && L.fraction.count(c.dir)) c.physical_limit = L.fraction.at(c.dir);

    runSearches(w, bin, timeout, keep, jobs, t0);
    if (service::stopRequested()) throw std::runtime_error("interrupted");
    w.wall = secondsSince(t0);

    // sweep.md, sweep.json, sweep.png
    std::ofstream md(out + "/sweep.md"), js(out + "/sweep.json");
    writeMarkdown(md, w);
    writeJson(js, w);
    js.close();
    drawFigure(out + "/sweep.png", w);
    md << "\nWall time " << w.wall << " s; sweep.json, sweep.png and the runs in " << out << "\n";
    md.close();
    std::ifstream in(out + "/sweep.md");
    std::cout << in.rdbuf();
    return 0;
  });
}
