// walk-figures: the paper's push figures (Figs. 5, 6, 8, 9) side by side, the LIPM next to the
// robot with both perturbation models, from the files deploy/figures.sh writes:
//   DIR/figN-lipm.csv          walk-lipm --csv (t, com_y, cop_y, zmin_y, zmax_y, zmin_true_y, ...)
//   DIR/figN-MODEL/ticks.csv   walk-robot-eval --csv of the robot run (t, com_y, cop_y, ...)
// for N in 5, 6, 8 and MODEL in impulse, impactor. Fig. 9 is Fig. 8's runs drawn against the
// true limits (the feet) instead of the inset ones. Lateral axis, as in the paper: CoM thick,
// CoP thin, limits dashed.
#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/lipm/support.hpp"
#include "common/plot/figure.hpp"
#include "common/scenario/scenario.hpp"
#include "common/service/process.hpp"

namespace fs = std::filesystem;

namespace {

// Columns of a CSV with a header line, by name; rows of numbers.
struct Table {
  std::map<std::string, std::vector<double>> col;
  bool has(const std::string& c) const { return col.count(c) > 0; }
  const std::vector<double>& at(const std::string& path, const std::string& c) const {
    const auto it = col.find(c);
    if (it == col.end()) throw std::runtime_error(path + ": no column '" + c + "'");
    return it->second;
  }
};

Table readCsv(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw std::runtime_error(path + ": cannot open (run deploy/figures.sh first)");
  std::string line;
  if (!std::getline(f, line)) throw std::runtime_error(path + ": empty");
  std::vector<std::string> names;
  {
    std::stringstream ss(line);
    std::string c;
    while (std::getline(ss, c, ',')) names.push_back(c);
  }
  Table t;
  for (const auto& n : names) t.col[n];
  std::size_t row = 1;
  while (std::getline(f, line)) {
    ++row;
    std::stringstream ss(line);
    std::string c;
    std::size_t i = 0;
    while (std::getline(ss, c, ',') && i < names.size()) {
      char* end = nullptr;
      const double v = std::strtod(c.c_str(), &end);
      t.col[names[i++]].push_back(end != c.c_str() ? v : std::nan(""));
    }
    for (; i < names.size(); ++i) t.col[names[i]].push_back(std::nan(""));
  }
  if (row < 3) throw std::runtime_error(path + ": no data rows");
  return t;
}

struct Column {
  std::string title;
  std::string file;  // CSV
  bool lipm = false;
};

// One cell: CoM thick, CoP thin, limits dashed (inset or true), the push time marked.
void drawCell(walk::plot::Axes& ax, const Table& t, const std::string& path, bool lipm, bool true_limits,
              const walk::lipm::SupportSchedule& schedule, double inset, double push_time, double duration,
              const std::string& title) {
  using namespace walk::plot;
  ax.title = title;
  ax.xlabel = "t [s]";
  ax.ylabel = "lateral [m]";
  ax.legend_position = LegendPosition::LowerLeft;
  const auto& time = t.at(path, "t");
  Series com{time, t.at(path, "com_y"), "CoM", colors::kBlack, 2.6};
  Series cop{time, t.at(path, "cop_y"), lipm ? "CoP" : "CoP (full model)", colors::kBlue, 1.0};
  Series lo{{}, {}, true_limits ? "true limits" : "limits (inset)", colors::kRed, 1.2, true};
  Series hi{{}, {}, "", colors::kRed, 1.2, true};
  if (lipm) {
    lo.x = hi.x = time;
    lo.y = t.at(path, true_limits ? "zmin_true_y" : "zmin_y");
    hi.y = t.at(path, true_limits ? "zmax_true_y" : "zmax_y");
  } else {
    for (double s : time) {
      const auto b = true_limits ? schedule.boundsAt(s) : schedule.boundsAt(s).inset(inset);
      lo.x.push_back(s);
      hi.x.push_back(s);
      lo.y.push_back(b.y_min);
      hi.y.push_back(b.y_max);
    }
  }
  ax.series = {lo, hi, cop, com};
  ax.vlines = {push_time};
  ax.ylim = std::make_pair(-0.25, 0.25);
  ax.xlim = std::make_pair(0.0, duration);  // a run that fell ends 0.5 s after the fall
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"walk-figures: Figs. 5, 6, 8 and 9 of the paper side by side: the LIPM, the robot with the impulse\n"
               "model and the robot with the impactor model (files written by deploy/figures.sh)"};
  std::string dir, out, scenario_file;
  app.add_option("--dir", dir, "folder with figN-lipm.csv and figN-MODEL/ticks.csv")->required();
  app.add_option("--out", out, "PNG to write (default DIR/figs-5-6-8-9.png)");
  app.add_option("--scenario", scenario_file,
                 "scenario of the robot runs, for the limits (default: the canonical walk)")
      ->check(CLI::ExistingFile);
  CLI11_PARSE(app, argc, argv);
  return walk::service::runMain("walk-figures", [&] {
    const auto sc = scenario_file.empty() ? walk::scenario::Scenario{} : walk::scenario::loadScenarioFile(scenario_file);
    const auto schedule = walk::lipm::makeWalk(sc.walk);
    if (out.empty()) out = (fs::path(dir) / "figs-5-6-8-9.png").string();
    struct Row {
      std::string fig, label;
      double inset;
      bool true_limits;
    };
    const std::vector<Row> rows = {
        {"fig5", "Fig. 5: tracking, push 4%", 0.0, false},
        {"fig6", "Fig. 6: preview, push 20%", sc.mpc.inset, false},
        {"fig8", "Fig. 8: qp, push 33%", sc.mpc.inset, false},
        {"fig8", "Fig. 9: qp, push 33%, true limits", sc.mpc.inset, true},
    };
    const std::vector<std::pair<std::string, std::string>> cols = {
        {"lipm", "LIPM"}, {"impulse", "robot, impulse"}, {"impactor", "robot, impactor"}};
    walk::plot::Figure fig(1500, 1500, static_cast<int>(rows.size()), static_cast<int>(cols.size()));
    fig.setTitle("Pushes of the paper at t = " + std::to_string(sc.push.push.time).substr(0, 4) +
                 " s: LIPM vs the Simbody robot (CoM thick, CoP thin, limits dashed)");
    int missing = 0;
    for (std::size_t r = 0; r < rows.size(); ++r) {
      for (std::size_t c = 0; c < cols.size(); ++c) {
        const bool lipm = cols[c].first == "lipm";
        const std::string path = lipm ? (fs::path(dir) / (rows[r].fig + "-lipm.csv")).string()
                                      : (fs::path(dir) / (rows[r].fig + "-" + cols[c].first) / "ticks.csv").string();
        auto& ax = fig.axes(static_cast<int>(r), static_cast<int>(c));
        const std::string title = rows[r].label + " (" + cols[c].second + ")";
        if (!fs::exists(path)) {
          ax.title = title + ": no data";
          std::fprintf(stderr, "walk-figures: %s missing, cell left empty\n", path.c_str());
          ++missing;
          continue;
        }
        drawCell(ax, readCsv(path), path, lipm, rows[r].true_limits, schedule, rows[r].inset, sc.push.push.time,
                 sc.duration, title);
      }
    }
    fig.save(out);
    std::printf("%s\n", out.c_str());
    return missing == static_cast<int>(rows.size() * cols.size()) ? 1 : 0;
  });
}
