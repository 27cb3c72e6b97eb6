// Writes a paper-style example figure: walk_plot_demo out.png
#include <cmath>
#include <cstdio>
#include <exception>
#include <vector>

#include "common/plot/figure.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s out.png\n", argv[0]);
    return 2;
  }
  using namespace walk::plot;
  Figure fig(900, 640, 2, 1);
  fig.setTitle("Example: lateral motion with an impact at t = 1 s");
  std::vector<double> t, com, cop, zmin, zmax;
  for (int k = 0; k <= 600; ++k) {
    const double s = 0.005 * k;
    const double side = std::fmod(s, 1.0) < 0.5 ? 1.0 : -1.0;
    t.push_back(s);
    zmin.push_back(side > 0 ? 0.02 : -0.13);
    zmax.push_back(side > 0 ? 0.13 : -0.02);
    cop.push_back(side * 0.07 + 0.01 * std::sin(20 * s));
    com.push_back(0.06 * std::sin(2 * M_PI * s - 0.8) + (s > 1.0 ? 0.04 * std::exp(-(s - 1.0)) : 0.0));
  }
  Axes& a = fig.axes(0, 0);
  a.ylabel = "y [m]";
  a.xlabel = "t [s]";
  a.title = "CoM and CoP";
  a.series.push_back({t, com, "CoM", colors::kBlue, 3.0});
  a.series.push_back({t, cop, "CoP", colors::kRed, 1.0});
  Series lo{t, zmin, "bounds", colors::kBlack, 1.0, true, true};
  Series hi{t, zmax, "", colors::kBlack, 1.0, true, true};
  a.series.push_back(lo);
  a.series.push_back(hi);
  a.vspans.push_back({1.0, 1.1});
  a.vlines.push_back(2.0);
  BarChart& b = fig.barChart(1, 0);
  b.title = "Largest recoverable impact";
  b.ylabel = "force [N]";
  b.groups = {"0.1 s", "0.2 s", "0.3 s"};
  b.series.push_back({"preview", colors::kBlue, {180, 150, 120}});
  b.series.push_back({"qp", colors::kOrange, {260, 230, std::nan("")}});
  try {
    fig.save(argv[1]);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
  return 0;
}
