// walk-viz-render FILE.mcap --png OUT.png [--time T ...]: top views of recorded viz/scene samples.
#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <limits>

#include "common/dds/types.hpp"
#include "common/mcap/mcap.hpp"
#include "common/service/process.hpp"
#include "services/viz/render.hpp"

int main(int argc, char** argv) {
  CLI::App app{"walk-viz-render: the 3D scene of a recording (viz/scene) as top views in a PNG, one per --time"};
  std::string file, png;
  std::vector<double> times{2.0, 2.5, 3.0};
  app.add_option("file", file, "MCAP recording with viz/scene (walk-launch's run.mcap)")->required()->check(CLI::ExistingFile);
  app.add_option("--png", png, "output PNG")->required();
  app.add_option("--time", times, "plant times [s] of the scenes to draw (the nearest recorded one each)")
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  return walk::service::runMain("walk-viz-render", [&] {
    for (double t : times)
      if (!std::isfinite(t) || t < 0.0) throw std::invalid_argument("--time: expected seconds >= 0, got " + std::to_string(t));
    const auto f = walk::mcap::readMcap(file);
    std::vector<foxglove::SceneUpdate> best(times.size());
    std::vector<double> best_dt(times.size(), std::numeric_limits<double>::infinity()), best_t(times.size(), 0.0);
    for (const auto& m : f.messages) {
      const auto* c = f.channel(m.channel_id);
      if (c == nullptr || c->topic != "viz/scene") continue;
      foxglove::SceneUpdate u;
      if (!walk::dds::decodeCdr(m.data, u)) continue;
      double t = -1.0;
      for (const auto& e : u.entities())
        for (const auto& kv : e.metadata())
          if (e.id() == "status" && kv.key() == "time") t = std::stod(kv.value());
      if (t < 0.0) continue;
      for (std::size_t i = 0; i < times.size(); ++i) {
        if (std::abs(t - times[i]) < best_dt[i]) {
          best_dt[i] = std::abs(t - times[i]);
          best_t[i] = t;
          best[i] = u;
        }
      }
    }
    std::vector<std::string> titles;
    for (std::size_t i = 0; i < times.size(); ++i) {
      if (!std::isfinite(best_dt[i])) throw std::runtime_error(file + ": no viz/scene sample with a time");
      char buf[64];
      std::snprintf(buf, sizeof buf, "t = %.3f s", best_t[i]);
      titles.emplace_back(buf);
    }
    walk::viz::renderTopViews(best, titles, png);
    std::fprintf(stderr, "walk-viz-render: wrote %s\n", png.c_str());
    return 0;
  });
}
