// walk-compare-com: the largest ground-truth CoM difference between two robot recordings, tick by
// tick (a lockstep run is a function of its inputs: two runs of one scenario must agree).
#include <CLI/CLI.hpp>

#include <cstdio>

#include "tests/integration/robot_system/com_trajectory.hpp"

int main(int argc, char** argv) {
  CLI::App app{"walk-compare-com: largest |CoM a - CoM b| of plant/ground_truth over the ticks of two recordings"};
  std::string a, b;
  double tol = 1e-9;
  app.add_option("A", a, "first run.mcap")->required()->check(CLI::ExistingFile);
  app.add_option("B", b, "second run.mcap")->required()->check(CLI::ExistingFile);
  app.add_option("--tol", tol, "[m] largest difference accepted (exit 0), also every tick in both")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  try {
    const auto ca = walk::testing::groundTruthCom(a), cb = walk::testing::groundTruthCom(b);
    const auto d = walk::testing::compareCom(ca, cb, tol);
    std::printf("{\"ticks_a\":%zu,\"ticks_b\":%zu,\"common\":%zu,\"only_one\":%zu,\"largest_m\":%.3g,\"at_tick\":%llu,"
                "\"first_tick_above_tol\":%lld,\"within_tol\":%s}\n",
                ca.size(), cb.size(), d.common, d.only_one, d.largest, static_cast<unsigned long long>(d.at_tick),
                d.any_above ? static_cast<long long>(d.first_above) : -1LL,
                d.largest <= tol && d.only_one == 0 && d.common > 0 ? "true" : "false");
    return d.largest <= tol && d.only_one == 0 && d.common > 0 ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "walk-compare-com: %s\n", e.what());
    return 2;
  }
}
