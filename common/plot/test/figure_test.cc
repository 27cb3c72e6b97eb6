#include "common/plot/figure.hpp"

#include <cairo.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

namespace walk::plot {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct Rgb {
  double r, g, b, a;
};

// A PNG read back through cairo, independent of the renderer's own state.
class Image {
 public:
  explicit Image(const std::string& path) {
    cairo_surface_t* s = cairo_image_surface_create_from_png(path.c_str());
    if (cairo_surface_status(s) != CAIRO_STATUS_SUCCESS) {
      cairo_surface_destroy(s);
      throw std::runtime_error("cannot read " + path);
    }
    w_ = cairo_image_surface_get_width(s);
    h_ = cairo_image_surface_get_height(s);
    format_ = cairo_image_surface_get_format(s);
    const int stride = cairo_image_surface_get_stride(s);
    const unsigned char* data = cairo_image_surface_get_data(s);
    px_.resize(static_cast<std::size_t>(w_ * h_));
    for (int y = 0; y < h_; ++y) {
      const auto* row = reinterpret_cast<const std::uint32_t*>(data + y * stride);
      for (int x = 0; x < w_; ++x) px_[static_cast<std::size_t>(y * w_ + x)] = row[x];
    }
    cairo_surface_destroy(s);
  }
  int width() const { return w_; }
  int height() const { return h_; }
  Rgb at(double xd, double yd) const {
    const int x = static_cast<int>(std::floor(xd));
    const int y = static_cast<int>(std::floor(yd));
    EXPECT_TRUE(x >= 0 && x < w_ && y >= 0 && y < h_) << "pixel " << x << ", " << y;
    if (x < 0 || x >= w_ || y < 0 || y >= h_) return {0, 0, 0, 0};
    const std::uint32_t v = px_[static_cast<std::size_t>(y * w_ + x)];
    const double a = format_ == CAIRO_FORMAT_ARGB32 ? ((v >> 24) & 255u) / 255.0 : 1.0;
    return {((v >> 16) & 255u) / 255.0, ((v >> 8) & 255u) / 255.0, (v & 255u) / 255.0, a};
  }

 private:
  int w_ = 0, h_ = 0;
  cairo_format_t format_ = CAIRO_FORMAT_ARGB32;
  std::vector<std::uint32_t> px_;
};

bool near(const Rgb& p, const Color& c, double tol = 0.08) {
  return std::abs(p.r - c.r) < tol && std::abs(p.g - c.g) < tol && std::abs(p.b - c.b) < tol &&
         p.a > 0.99;
}
bool white(const Rgb& p) { return p.r > 0.97 && p.g > 0.97 && p.b > 0.97 && p.a > 0.99; }

std::string outPath(const std::string& name) {
  return ::testing::TempDir() + "walk_plot_" + name + ".png";
}

Series horizontal(double y, double x0, double x1, Color c, double width, int n = 101) {
  Series s;
  for (int i = 0; i < n; ++i) {
    s.x.push_back(x0 + (x1 - x0) * i / (n - 1));
    s.y.push_back(y);
  }
  s.color = c;
  s.width_px = width;
  return s;
}

// Axes with fixed limits and nothing but the data: no grid, no legend.
Axes& plainAxes(Figure& f, int row = 0, int col = 0) {
  Axes& a = f.axes(row, col);
  a.xlim = {{0.0, 10.0}};
  a.ylim = {{0.0, 1.0}};
  a.grid = false;
  a.legend = false;
  return a;
}

TEST(NiceTicks, KnownRanges) {
  EXPECT_EQ(niceTicks(0.0, 1.0, 6), (std::vector<double>{0.0, 0.2, 0.4, 0.6000000000000001,
                                                           0.8, 1.0}));
  EXPECT_EQ(niceTicks(0.0, 10.0, 6), (std::vector<double>{0, 2, 4, 6, 8, 10}));
  EXPECT_EQ(niceTicks(0.0, 10.0, 11), (std::vector<double>{0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10}));
  EXPECT_EQ(niceTicks(-0.37, 1.2, 5), (std::vector<double>{0.0, 0.5, 1.0}));
  EXPECT_EQ(niceTicks(3.0, 3.0), (std::vector<double>{3.0}));
  EXPECT_TRUE(niceTicks(1.0, 0.0).empty());
  EXPECT_TRUE(niceTicks(0.0, kNaN).empty());
  EXPECT_DOUBLE_EQ(niceStep(0.0, 7.0, 8), 1.0);
  EXPECT_DOUBLE_EQ(niceStep(0.0, 0.07, 8), 0.01);
  EXPECT_DOUBLE_EQ(niceStep(0.0, 1.3, 5), 0.5);
  EXPECT_DOUBLE_EQ(niceStep(-200.0, 200.0, 5), 100.0);
  // Ticks straddling zero contain an exact zero.
  const std::vector<double> t = niceTicks(-0.3, 0.3, 7);
  EXPECT_NE(std::find(t.begin(), t.end(), 0.0), t.end());
}

TEST(NiceTicks, PropertiesOnRandomRanges) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> e(-6.0, 6.0);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int k = 0; k < 2000; ++k) {
    const double scale = std::pow(10.0, e(rng));
    double lo = scale * u(rng);
    double hi = scale * u(rng);
    if (lo > hi) std::swap(lo, hi);
    if (!(hi > lo)) continue;
    const int max_ticks = 3 + k % 8;
    SCOPED_TRACE(std::to_string(lo) + " " + std::to_string(hi) + " " + std::to_string(max_ticks));
    const std::vector<double> t = niceTicks(lo, hi, max_ticks);
    const double step = niceStep(lo, hi, max_ticks);
    ASSERT_LE(static_cast<int>(t.size()), max_ticks) << lo << " " << hi;
    ASSERT_GE(t.size(), 1u) << lo << " " << hi;
    const double mant = step / std::pow(10.0, std::floor(std::log10(step) + 1e-12));
    EXPECT_TRUE(std::abs(mant - 1.0) < 1e-9 || std::abs(mant - 2.0) < 1e-9 ||
                std::abs(mant - 5.0) < 1e-9)
        << step;
    // Not needlessly coarse: the next smaller 1-2-5 step gives too many ticks (counted here
    // by brute force).
    const double smaller = std::abs(mant - 1.0) < 1e-9 ? step / 2.0
                           : std::abs(mant - 2.0) < 1e-9 ? step / 2.0
                                                         : step / 2.5;
    int count = 0;
    for (double j = std::floor(lo / smaller) - 1.0; j * smaller <= hi + 1e-9 * smaller; j += 1.0)
      count += j * smaller >= lo - 1e-9 * smaller ? 1 : 0;
    EXPECT_GT(count, max_ticks) << lo << " " << hi << " " << step;
    for (std::size_t i = 0; i < t.size(); ++i) {
      EXPECT_GE(t[i], lo - 1e-9 * step);
      EXPECT_LE(t[i], hi + 1e-9 * step);
      EXPECT_NEAR(std::remainder(t[i], step), 0.0, 1e-9 * step);
      if (i > 0) {
        EXPECT_NEAR(t[i] - t[i - 1], step, 1e-9 * step);
      }
    }
  }
}

TEST(NiceTicks, FormatTick) {
  EXPECT_EQ(formatTick(0.4, 0.2), "0.4");
  EXPECT_EQ(formatTick(0.6000000000000001, 0.2), "0.6");
  EXPECT_EQ(formatTick(10.0, 5.0), "10");
  EXPECT_EQ(formatTick(-0.05, 0.05), "-0.05");
  EXPECT_EQ(formatTick(-0.0, 0.1), "0.0");
  EXPECT_EQ(formatTick(-1e-17, 0.5), "0.0");
  EXPECT_EQ(formatTick(2.5e6, 5e5), "2.5e+06");
}

TEST(Figure, HorizontalLineLandsAtExpectedPixels) {
  Figure f(400, 300);
  Axes& a = plainAxes(f);
  a.series.push_back(horizontal(0.5, 0.0, 10.0, colors::kRed, 4.0));
  const std::string path = outPath("hline");
  f.save(path);
  const Image img(path);
  ASSERT_EQ(img.width(), 400);
  ASSERT_EQ(img.height(), 300);
  const Rect r = f.plotArea();
  ASSERT_GT(r.x, 0.0);
  ASSERT_GT(r.y, 0.0);
  ASSERT_LT(r.x + r.w, 400.0);
  ASSERT_LT(r.y + r.h, 300.0);
  // Linear map: y = 0.5 sits in the middle of the plot area, x = 0 and 10 on its edges.
  EXPECT_DOUBLE_EQ(f.yToPixel(0.5), r.y + 0.5 * r.h);
  EXPECT_DOUBLE_EQ(f.xToPixel(0.0), r.x);
  EXPECT_DOUBLE_EQ(f.xToPixel(10.0), r.x + r.w);
  const double yl = r.y + 0.5 * r.h;
  for (const double x : {1.0, 3.3, 5.0, 7.7, 9.0}) {
    EXPECT_TRUE(near(img.at(f.xToPixel(x), yl), colors::kRed)) << x;
    EXPECT_TRUE(near(img.at(f.xToPixel(x), yl - 1.0), colors::kRed)) << x;
    EXPECT_TRUE(white(img.at(f.xToPixel(x), yl - 6.0))) << x;
    EXPECT_TRUE(white(img.at(f.xToPixel(x), yl + 6.0))) << x;
    EXPECT_TRUE(white(img.at(f.xToPixel(x), r.y + 0.2 * r.h))) << x;
  }
  // No red outside the plot area on that row.
  EXPECT_FALSE(near(img.at(r.x - 10.0, yl), colors::kRed));
  EXPECT_FALSE(near(img.at(r.x + r.w + 5.0, yl), colors::kRed));
}

TEST(Figure, LineOutsideLimitsIsClipped) {
  Figure f(300, 200);
  Axes& a = plainAxes(f);
  a.series.push_back(horizontal(0.5, -20.0, 30.0, colors::kBlue, 3.0));
  const std::string path = outPath("clip");
  f.save(path);
  const Image img(path);
  const Rect r = f.plotArea();
  EXPECT_TRUE(near(img.at(r.x + 0.5 * r.w, r.y + 0.5 * r.h), colors::kBlue));
  EXPECT_FALSE(near(img.at(r.x - 12.0, r.y + 0.5 * r.h), colors::kBlue));
  EXPECT_FALSE(near(img.at(r.x + r.w + 8.0, r.y + 0.5 * r.h), colors::kBlue));
}

TEST(Figure, NaNBreaksTheLine) {
  Figure f(400, 300);
  Axes& a = plainAxes(f);
  Series s = horizontal(0.5, 0.0, 10.0, colors::kGreen, 4.0);
  for (std::size_t i = 0; i < s.x.size(); ++i) {
    if (s.x[i] > 4.0 && s.x[i] < 6.0) s.y[i] = kNaN;
  }
  a.series.push_back(s);
  const std::string path = outPath("nan");
  f.save(path);
  const Image img(path);
  const double yl = f.yToPixel(0.5);
  EXPECT_TRUE(near(img.at(f.xToPixel(2.0), yl), colors::kGreen));
  EXPECT_TRUE(near(img.at(f.xToPixel(8.0), yl), colors::kGreen));
  EXPECT_TRUE(white(img.at(f.xToPixel(5.0), yl)));
}

TEST(Figure, StepsDrawAStaircase) {
  for (const bool steps : {true, false}) {
    Figure f(400, 300);
    Axes& a = plainAxes(f);
    Series s;
    s.x = {0.0, 5.0, 10.0};
    s.y = {0.2, 0.8, 0.8};
    s.color = colors::kBlack;
    s.width_px = 3.0;
    s.steps = steps;
    a.series.push_back(s);
    const std::string path = outPath(steps ? "steps" : "nosteps");
    f.save(path);
    const Image img(path);
    // A staircase holds 0.2 until x = 5; a polyline passes 0.5 at x = 2.5.
    EXPECT_EQ(near(img.at(f.xToPixel(2.5), f.yToPixel(0.2)), colors::kBlack), steps);
    EXPECT_EQ(near(img.at(f.xToPixel(2.5), f.yToPixel(0.5)), colors::kBlack), !steps);
    EXPECT_TRUE(near(img.at(f.xToPixel(7.5), f.yToPixel(0.8)), colors::kBlack));
    // The riser at x = 5.
    EXPECT_EQ(near(img.at(f.xToPixel(5.0), f.yToPixel(0.5)), colors::kBlack), steps);
  }
}

TEST(Figure, DashedLineHasGaps) {
  Figure f(400, 300);
  Axes& a = plainAxes(f);
  Series s = horizontal(0.5, 0.0, 10.0, colors::kRed, 2.0);
  s.dashed = true;
  a.series.push_back(s);
  const std::string path = outPath("dashed");
  f.save(path);
  const Image img(path);
  const Rect r = f.plotArea();
  const double yl = f.yToPixel(0.5);
  int red = 0, gap = 0;
  for (double x = r.x + 2.0; x < r.x + r.w - 2.0; x += 1.0) {
    const Rgb p = img.at(x, yl);
    red += near(p, colors::kRed) ? 1 : 0;
    gap += white(p) ? 1 : 0;
  }
  const double n = r.w - 4.0;
  EXPECT_GT(red, 0.4 * n);
  EXPECT_GT(gap, 0.25 * n);
}

TEST(Figure, GridOfAxesPlacesEachCell) {
  Figure f(600, 500, 2, 1);
  plainAxes(f, 0, 0).series.push_back(horizontal(0.5, 0.0, 10.0, colors::kRed, 4.0));
  plainAxes(f, 1, 0).series.push_back(horizontal(0.5, 0.0, 10.0, colors::kBlue, 4.0));
  const std::string path = outPath("grid");
  f.save(path);
  const Image img(path);
  const Rect top = f.plotArea(0, 0);
  const Rect bottom = f.plotArea(1, 0);
  EXPECT_LT(top.y + top.h, bottom.y);
  EXPECT_LT(top.y + top.h, 250.0);
  EXPECT_GT(bottom.y, 250.0);
  EXPECT_TRUE(near(img.at(f.xToPixel(5.0, 0, 0), f.yToPixel(0.5, 0, 0)), colors::kRed));
  EXPECT_TRUE(near(img.at(f.xToPixel(5.0, 1, 0), f.yToPixel(0.5, 1, 0)), colors::kBlue));
}

TEST(Figure, VspanShadesAndVlineDraws) {
  Figure f(400, 300);
  Axes& a = plainAxes(f);
  a.vspans.push_back({2.0, 4.0});
  a.vlines.push_back(7.0);
  const std::string path = outPath("vspan");
  f.save(path);
  const Image img(path);
  const Rect r = f.plotArea();
  const Rgb in = img.at(f.xToPixel(3.0), r.y + 0.5 * r.h);
  EXPECT_FALSE(white(in));
  EXPECT_NEAR(in.r, in.g, 0.02);  // grey
  EXPECT_LT(in.r, 0.95);
  EXPECT_TRUE(white(img.at(f.xToPixel(5.0), r.y + 0.5 * r.h)));
  int dark = 0;
  for (double y = r.y + 2.0; y < r.y + r.h - 2.0; y += 1.0) {
    dark += img.at(f.xToPixel(7.0), y).r < 0.8 ? 1 : 0;
  }
  EXPECT_GT(dark, 0.3 * r.h);
  EXPECT_LT(dark, 0.9 * r.h);  // dashed
}

TEST(Figure, DefaultLimitsCoverTheData) {
  Figure f(400, 300);
  Axes& a = f.axes();
  Series s;
  s.x = {1.0, 2.0, kNaN, 3.0};
  s.y = {-1.0, 4.0, 100.0, 2.0};  // the NaN point's y is ignored
  a.series.push_back(s);
  const Rect r = f.plotArea();
  EXPECT_DOUBLE_EQ(f.xToPixel(1.0), r.x);
  EXPECT_DOUBLE_EQ(f.xToPixel(3.0), r.x + r.w);
  // y spans [-1, 4] plus 5 % each side.
  EXPECT_NEAR(f.yToPixel(-1.25), r.y + r.h, 1e-9);
  EXPECT_NEAR(f.yToPixel(4.25), r.y, 1e-9);
}

TEST(Figure, EmptySeriesLabelsAndLegendRender) {
  Figure f(500, 400);
  f.setTitle("Lateral CoM and CoP");
  Axes& a = f.axes();
  a.title = "y";
  a.xlabel = "t [s]";
  a.ylabel = "y [m]";
  a.series.push_back(Series{});
  Series com = horizontal(0.02, 0.0, 2.0, colors::kBlue, 3.0);
  com.label = "CoM";
  Series bound = horizontal(0.1, 0.0, 2.0, colors::kBlack, 1.0);
  bound.label = "zmax";
  bound.dashed = true;
  a.series.push_back(com);
  a.series.push_back(bound);
  a.hlines.push_back(-0.1);
  const std::string path = outPath("labels");
  ASSERT_NO_THROW(f.save(path));
  const Image img(path);
  EXPECT_EQ(img.width(), 500);
  // Something dark (text) is drawn in the title band, left of the plot (y label) and below it.
  const Rect r = f.plotArea();
  auto darkIn = [&img](double x0, double y0, double x1, double y1) {
    int n = 0;
    for (double y = y0; y < y1; y += 1.0)
      for (double x = x0; x < x1; x += 1.0) n += img.at(x, y).r < 0.5 ? 1 : 0;
    return n;
  };
  EXPECT_GT(darkIn(0.0, 0.0, 500.0, 24.0), 20);
  EXPECT_GT(darkIn(0.0, r.y, 20.0, r.y + r.h), 10);
  EXPECT_GT(darkIn(r.x, r.y + r.h + 20.0, r.x + r.w, 400.0), 10);
  // The empty axes of a cell never touched draw nothing but background.
  Figure g(200, 150, 1, 2);
  g.axes(0, 0).series.push_back(horizontal(0.5, 0.0, 1.0, colors::kRed, 2.0));
  const std::string p2 = outPath("untouched");
  g.save(p2);
  const Image i2(p2);
  EXPECT_TRUE(white(i2.at(150.0, 75.0)));
}

TEST(Figure, BarChartBarsHaveTheirHeights) {
  Figure f(400, 300);
  BarChart& b = f.barChart();
  b.groups = {"a", "b"};
  b.series.push_back({"peak", colors::kOrange, {1.0, 0.5}});
  b.ylim = {{0.0, 2.0}};
  b.title = "sweep";
  const std::string path = outPath("bars");
  f.save(path);
  const Image img(path);
  // Group i spans [i, i + 1]; its single bar is centred on i + 0.5.
  EXPECT_TRUE(near(img.at(f.xToPixel(0.5), f.yToPixel(0.9)), colors::kOrange));
  EXPECT_FALSE(near(img.at(f.xToPixel(0.5), f.yToPixel(1.3)), colors::kOrange));
  EXPECT_TRUE(near(img.at(f.xToPixel(1.5), f.yToPixel(0.4)), colors::kOrange));
  EXPECT_FALSE(near(img.at(f.xToPixel(1.5), f.yToPixel(0.7)), colors::kOrange));
  EXPECT_FALSE(near(img.at(f.xToPixel(1.0), f.yToPixel(0.2)), colors::kOrange));  // gap
}

TEST(Figure, BarChartWithTwoSeriesAndNaN) {
  Figure f(500, 300);
  BarChart& b = f.barChart();
  b.groups = {"150 N", "200 N", "250 N"};
  b.series.push_back({"preview", colors::kBlue, {0.1, 0.2, kNaN}});
  b.series.push_back({"qp", colors::kRed, {0.1, -0.1, 0.3}});
  const std::string path = outPath("bars2");
  ASSERT_NO_THROW(f.save(path));
  const Image img(path);
  // Series j of group i: [i + 0.1 + 0.4 j, i + 0.5 + 0.4 j].
  EXPECT_TRUE(near(img.at(f.xToPixel(1.3), f.yToPixel(0.1)), colors::kBlue));
  EXPECT_TRUE(near(img.at(f.xToPixel(1.7), f.yToPixel(-0.05)), colors::kRed));
  EXPECT_FALSE(near(img.at(f.xToPixel(2.3), f.yToPixel(0.05)), colors::kBlue));
  b.series[0].values.pop_back();
  EXPECT_THROW(f.save(path), std::invalid_argument);
}

TEST(Figure, BarMarkersDrawALineAcrossTheSlotAndWidenTheLimits) {
  Figure f(400, 300);
  BarChart& b = f.barChart();
  b.groups = {"+y", "-y"};
  b.series.push_back({"survived", colors::kBlue, {1.0, 0.5}, {3.0, kNaN}});
  b.marker_label = "limit";
  b.show_values = false;
  const std::string path = outPath("bar-markers");
  f.save(path);
  const Image img(path);
  // The default limits reach the marker (3.0 + 10 %), and the marker is black across the slot.
  EXPECT_GT(f.yToPixel(2.9), img.height() * 0.05);
  const Rgb m = img.at(f.xToPixel(0.3), f.yToPixel(3.0));
  EXPECT_LT(m.r + m.g + m.b, 0.3);
  EXPECT_TRUE(white(img.at(f.xToPixel(0.5), f.yToPixel(2.3))));  // between bar and marker
  const Rgb none = img.at(f.xToPixel(1.15), f.yToPixel(3.0));      // NaN: no marker (a grid line)
  EXPECT_GT(none.r + none.g + none.b, 2.0);
  b.series[0].markers.pop_back();
  EXPECT_THROW(f.save(path), std::invalid_argument);
}

TEST(Figure, UnwritablePathThrowsNamingIt) {
  Figure f(200, 150);
  f.axes().series.push_back(horizontal(0.5, 0.0, 1.0, colors::kRed, 2.0));
  const std::string bad = "/nonexistent_dir_walk_plot/sub/out.png";
  try {
    f.save(bad);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(bad), std::string::npos) << e.what();
  }
}

TEST(Figure, BadArgumentsThrow) {
  EXPECT_THROW(Figure(0, 100), std::invalid_argument);
  EXPECT_THROW(Figure(100, 100, 0, 1), std::invalid_argument);
  Figure f(300, 200, 1, 2);
  EXPECT_THROW(f.axes(1, 0), std::out_of_range);
  EXPECT_THROW(f.axes(0, 2), std::out_of_range);
  f.axes(0, 0);
  EXPECT_THROW(f.barChart(0, 0), std::logic_error);
  f.barChart(0, 1);
  EXPECT_THROW(f.axes(0, 1), std::logic_error);
  Series s;
  s.x = {1.0, 2.0};
  s.y = {1.0};
  s.label = "bad";
  f.axes(0, 0).series.push_back(s);
  try {
    f.save(outPath("bad"));
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("2 x values but 1 y values"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace walk::plot
