// walk-report FILE.mcap [FILE-1.mcap ...] [--csv DIR] [--json FILE] [--plot FILE.png]
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "common/mcap/mcap.hpp"
#include "services/tools/report/report.hpp"
#ifdef WALK_REPORT_HAVE_PLOT
#include "common/plot/figure.hpp"
#endif

int main(int argc, char** argv) {
  CLI::App app{"Summarizes a walk recording: per-topic counts and rates, per-tick pipeline latency."};
  std::vector<std::string> files;
  std::string csv_dir;
  std::string json_path;
  std::string plot_path;
  app.add_option("file", files, "MCAP recording (several: the files of one run in order, a restarted recorder's)")->required();
  app.add_option("--csv", csv_dir, "write one CSV per topic of a known type into DIR");
  app.add_option("--json", json_path, "write the summary as JSON");
#ifdef WALK_REPORT_HAVE_PLOT
  app.add_option("--plot", plot_path, "draw CoM y, CoP y and the CoP bounds over time (PNG)");
#endif
  CLI11_PARSE(app, argc, argv);
  try {
    const auto rec = walk::recording::read(files);
    const auto r = walk::report::analyze(rec);
    std::cout << walk::report::toText(r);
    for (const auto& w : rec.warnings) std::cerr << "walk-report: warning: " << w << "\n";
    if (!json_path.empty()) {
      std::ofstream out(json_path);
      if (!out) throw std::runtime_error("--json: cannot write '" + json_path + "'");
      out << walk::report::toJson(r).dump(2) << "\n";
    }
    if (!csv_dir.empty()) {
      for (const auto& p : walk::report::writeCsv(rec, csv_dir)) std::cerr << "walk-report: wrote " << p << "\n";
    }
#ifdef WALK_REPORT_HAVE_PLOT
    if (!plot_path.empty()) {
      const auto s = walk::report::lateralSeries(rec);
      if (s.t_com.empty() && s.t_cop.empty()) {
        throw std::runtime_error("--plot: the recording has no plant/ground_truth or estimator/com_state samples");
      }
      walk::plot::Figure fig(1200, 500);
      auto& ax = fig.axes();
      ax.title = "Lateral CoM and CoP (" + r.file + ")";
      ax.xlabel = "time [s]";
      ax.ylabel = "y [m]";
      ax.series.push_back({s.t_com, s.com_y, "CoM y (" + s.com_source + ")", walk::plot::colors::kBlue, 2.5});
      ax.series.push_back({s.t_cop, s.cop_y, "CoP y (" + s.cop_source + ")", walk::plot::colors::kRed, 1.0});
      if (!s.t_bounds.empty()) {
        walk::plot::Series lo{s.t_bounds, s.y_min, "CoP bounds (footstep plan)", walk::plot::colors::kGray, 1.0, true};
        walk::plot::Series hi{s.t_bounds, s.y_max, "", walk::plot::colors::kGray, 1.0, true};
        ax.series.push_back(lo);
        ax.series.push_back(hi);
      }
      fig.save(plot_path);
      std::cerr << "walk-report: wrote " << plot_path << "\n";
    }
#endif
    return r.truncated ? 3 : 0;
  } catch (const walk::recording::ReadError& e) {
    std::cerr << "walk-report: " << e.what() << std::endl;
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "walk-report: " << e.what() << std::endl;
    return 1;
  }
}
