// walk-robot-eval: evaluates a robot run's recording (see robot_eval.hpp): prints a JSON summary,
// writes the per-tick CSV and the Fig. 2 figure. Exit code 0 survived, 4 did not, 1 unreadable.
//   walk-robot-eval RUN.mcap [RUN-1.mcap ...] [--png fig2.png] [--csv ticks.csv] [--json summary.json] [--title T]
#include <CLI/CLI.hpp>

#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "services/tools/robot_eval/robot_eval.hpp"
#include "common/service/process.hpp"

int main(int argc, char** argv) {
  CLI::App app{"walk-robot-eval: CoP vs true support, Fig. 2 (multibody CoP vs LIPM CoP), estimator accuracy"};
  std::vector<std::string> files;
  std::string png, csv, json, title = "Fig. 2 on the robot", robot;
  double impact_window = 0.05;
  bool cut_short = false;
  app.add_option("recording", files, "MCAP of a robot run (several: the files of one run in order, a restarted recorder's)")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--png", png, "write the Fig. 2 figure here");
  app.add_option("--csv", csv, "write one row per tick here");
  app.add_option("--title", title, "figure title");
  app.add_option("--json", json, "also write the JSON summary here");
  app.add_option("--robot", robot, "robot YAML (default: sim/models/hrp2like.yaml)")->check(CLI::ExistingFile);
  app.add_option("--impact-window", impact_window, "seconds after a perturbation's end excluded from the figures")
      ->check(CLI::Range(0.0, 5.0));
  app.add_flag("--cut-short", cut_short,
               "the walk was stopped on purpose (the MPC died, the controller brought the robot to rest): the planned "
               "steps are not required, being at rest at the end (CoM speed < 0.05 m/s) is");
  CLI11_PARSE(app, argc, argv);
  return walk::service::runMain("walk-robot-eval", [&] {
    const auto e = walk::sim::evaluateRobot(walk::recording::read(files), robot, impact_window, 0.05, 5e-4, cut_short);
    if (!png.empty()) walk::sim::plotFig2(e, png, title);
    if (!csv.empty()) walk::sim::writeCsv(e, csv);
    std::printf("%s\n", e.toJson().c_str());
    if (!json.empty()) {
      std::ofstream f(json);
      f << e.toJson() << "\n";
    }
    std::fprintf(stderr,
                 "walk-robot-eval: %s%s%s; Fig. 2, largest |CoP - LIPM CoP| outside impacts: whole model on the "
                 "reference %.4f m at t = %.3f s (RMS %.4f m; lateral %.4f m, sagittal %.4f m), contact forces "
                 "%.4f m at t = %.3f s (RMS %.4f m); estimator RMS %.4f m, %.4f m/s\n",
                 e.survived ? "SURVIVED" : "DID NOT SURVIVE", e.survived ? "" : ": ", e.reason.c_str(),
                 e.max_model_cop_vs_lipm, e.max_model_cop_vs_lipm_time, e.rms_model_cop_vs_lipm,
                 e.max_model_cop_vs_lipm_y, e.max_model_cop_vs_lipm_x, e.max_cop_vs_lipm,
                 e.max_cop_vs_lipm_time, e.rms_cop_vs_lipm, e.rms_com_position, e.rms_com_velocity);
    return e.survived ? 0 : 4;
  });
}
