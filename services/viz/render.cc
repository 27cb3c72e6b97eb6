#include "services/viz/render.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <Eigen/Geometry>

#include "services/viz/scene.hpp"

namespace walk::viz {

namespace {

Eigen::Isometry3d iso(const foxglove::Pose& p) {
  Eigen::Isometry3d x = Eigen::Isometry3d::Identity();
  const auto& o = p.orientation();
  x.linear() = Eigen::Quaterniond(o.w(), o.x(), o.y(), o.z()).normalized().toRotationMatrix();
  x.translation() = Eigen::Vector3d(p.position().x(), p.position().y(), p.position().z());
  return x;
}

plot::Color color(const foxglove::Color& c) {
  // Transparent colours are blended towards the white background, as a viewer would show them.
  const double a = std::clamp(c.a(), 0.2, 1.0);
  return {1.0 - a * (1.0 - c.r()), 1.0 - a * (1.0 - c.g()), 1.0 - a * (1.0 - c.b())};
}

plot::Series outline(const std::vector<Eigen::Vector2d>& pts, bool closed, const foxglove::Color& c, double width) {
  plot::Series s;
  for (const auto& p : pts) {
    s.x.push_back(p.x());
    s.y.push_back(p.y());
  }
  if (closed && !pts.empty()) {
    s.x.push_back(pts.front().x());
    s.y.push_back(pts.front().y());
  }
  s.color = color(c);
  s.width_px = width;
  return s;
}

std::vector<Eigen::Vector2d> circle(const Eigen::Vector2d& c, double r) {
  std::vector<Eigen::Vector2d> pts;
  for (int i = 0; i < 24; ++i) {
    const double a = 2.0 * M_PI * i / 24.0;
    pts.emplace_back(c.x() + r * std::cos(a), c.y() + r * std::sin(a));
  }
  return pts;
}

}  // namespace

std::vector<plot::Series> topView(const foxglove::SceneUpdate& scene) {
  std::vector<plot::Series> out;
  for (const auto& e : scene.entities()) {
    for (const auto& c : e.cubes()) {
      const Eigen::Isometry3d x = iso(c.pose());
      std::vector<Eigen::Vector2d> corners;
      for (double sx : {-0.5, 0.5})
        for (double sy : {-0.5, 0.5})
          for (double sz : {-0.5, 0.5})
            corners.push_back((x * Eigen::Vector3d(sx * c.size().x(), sy * c.size().y(), sz * c.size().z())).head<2>());
      out.push_back(outline(convexHull(corners), true, c.color(), 1.0));
    }
    for (const auto& s : e.spheres()) {
      const Eigen::Vector2d c(s.pose().position().x(), s.pose().position().y());
      out.push_back(outline(circle(c, 0.5 * s.size().x()), true, s.color(), 2.0));
    }
    for (const auto& s : e.cylinders()) {
      const Eigen::Vector2d c(s.pose().position().x(), s.pose().position().y());
      out.push_back(outline(circle(c, 0.5 * s.size().x()), true, s.color(), 1.0));
    }
    for (const auto& l : e.lines()) {
      const Eigen::Isometry3d x = iso(l.pose());
      std::vector<Eigen::Vector2d> pts;
      for (const auto& p : l.points()) pts.push_back((x * Eigen::Vector3d(p.x(), p.y(), p.z())).head<2>());
      if (l.type() == foxglove::LINE_LIST) {
        for (std::size_t i = 0; i + 1 < pts.size(); i += 2) out.push_back(outline({pts[i], pts[i + 1]}, false, l.color(), 1.5));
      } else {
        out.push_back(outline(pts, l.type() == foxglove::LINE_LOOP, l.color(), 1.5));
      }
    }
    for (const auto& a : e.arrows()) {
      const Eigen::Isometry3d x = iso(a.pose());
      const double len = a.shaft_length() + a.head_length();
      const Eigen::Vector2d tail = (x * Eigen::Vector3d::Zero()).head<2>();
      const Eigen::Vector2d tip = (x * Eigen::Vector3d(len, 0, 0)).head<2>();
      const Eigen::Vector2d l = (x * Eigen::Vector3d(a.shaft_length(), 0.5 * a.head_diameter(), 0)).head<2>();
      const Eigen::Vector2d r = (x * Eigen::Vector3d(a.shaft_length(), -0.5 * a.head_diameter(), 0)).head<2>();
      out.push_back(outline({tail, tip}, false, a.color(), 3.0));
      out.push_back(outline({l, tip, r}, false, a.color(), 3.0));
    }
  }
  return out;
}

void renderTopViews(const std::vector<foxglove::SceneUpdate>& scenes, const std::vector<std::string>& titles,
                    const std::string& png_path) {
  if (scenes.empty()) throw std::invalid_argument("renderTopViews: no scene to draw");
  if (titles.size() != scenes.size()) throw std::invalid_argument("renderTopViews: one title per scene");
  std::vector<std::vector<plot::Series>> views;
  double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
  for (const auto& s : scenes) {
    views.push_back(topView(s));
    for (const auto& series : views.back()) {
      for (double v : series.x) x0 = std::min(x0, v), x1 = std::max(x1, v);
      for (double v : series.y) y0 = std::min(y0, v), y1 = std::max(y1, v);
    }
  }
  if (!std::isfinite(x0)) throw std::invalid_argument("renderTopViews: the scenes have no primitive");
  const double margin = 0.05;
  x0 -= margin, x1 += margin, y0 -= margin, y1 += margin;
  const int n = static_cast<int>(scenes.size());
  plot::Figure fig(520 * n, 560, 1, n);
  fig.setTitle("viz/scene, top view (x forward, y left) [m]");
  // Equal metres per pixel: widen the shorter data span to the plot area's aspect ratio.
  const plot::Rect area = fig.plotArea(0, 0);
  const double mpp = std::max((x1 - x0) / area.w, (y1 - y0) / area.h);
  const double cx = 0.5 * (x0 + x1), cy = 0.5 * (y0 + y1);
  for (int i = 0; i < n; ++i) {
    auto& ax = fig.axes(0, i);
    ax.title = titles[static_cast<std::size_t>(i)];
    ax.xlabel = "x [m]";
    ax.ylabel = "y [m]";
    ax.legend = false;
    ax.series = views[static_cast<std::size_t>(i)];
    ax.xlim = std::make_pair(cx - 0.5 * mpp * area.w, cx + 0.5 * mpp * area.w);
    ax.ylim = std::make_pair(cy - 0.5 * mpp * area.h, cy + 0.5 * mpp * area.h);
  }
  fig.save(png_path);
}

}  // namespace walk::viz
