#include "common/plot/figure.hpp"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <tuple>

namespace walk::plot {
namespace {

constexpr double kTickFont = 11.0;
constexpr double kLabelFont = 12.0;
constexpr double kTitleFont = 13.0;
constexpr double kFigureTitleBand = 26.0;
constexpr double kMarginLeft = 66.0;
constexpr double kMarginRight = 14.0;
constexpr double kMarginTop = 26.0;
constexpr double kMarginBottom = 44.0;
constexpr const char* kFontFace = "DejaVu Sans";

struct Limits {
  double x0, x1, y0, y1;
};

struct SurfaceDeleter {
  void operator()(cairo_surface_t* s) const { cairo_surface_destroy(s); }
};
struct ContextDeleter {
  void operator()(cairo_t* c) const { cairo_destroy(c); }
};
using SurfacePtr = std::unique_ptr<cairo_surface_t, SurfaceDeleter>;
using ContextPtr = std::unique_ptr<cairo_t, ContextDeleter>;

// Widens a degenerate range so that it can be mapped.
std::pair<double, double> widen(double lo, double hi) {
  if (hi > lo) return {lo, hi};
  const double d = lo == 0.0 ? 1.0 : 0.1 * std::abs(lo);
  return {lo - d, hi + d};
}

Limits lineLimits(const Axes& a) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  double xmin = inf, xmax = -inf, ymin = inf, ymax = -inf;
  for (const Series& s : a.series) {
    const std::size_t n = std::min(s.x.size(), s.y.size());
    for (std::size_t i = 0; i < n; ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      xmin = std::min(xmin, s.x[i]);
      xmax = std::max(xmax, s.x[i]);
      ymin = std::min(ymin, s.y[i]);
      ymax = std::max(ymax, s.y[i]);
    }
  }
  for (const double h : a.hlines) {
    if (!std::isfinite(h)) continue;
    ymin = std::min(ymin, h);
    ymax = std::max(ymax, h);
  }
  Limits l{};
  if (a.xlim) {
    std::tie(l.x0, l.x1) = widen(a.xlim->first, a.xlim->second);
  } else if (xmin <= xmax) {
    std::tie(l.x0, l.x1) = widen(xmin, xmax);
  } else {
    l.x0 = 0.0;
    l.x1 = 1.0;
  }
  if (a.ylim) {
    std::tie(l.y0, l.y1) = widen(a.ylim->first, a.ylim->second);
  } else if (ymin <= ymax) {
    std::tie(l.y0, l.y1) = widen(ymin, ymax);
    const double pad = 0.05 * (l.y1 - l.y0);
    l.y0 -= pad;
    l.y1 += pad;
  } else {
    l.y0 = 0.0;
    l.y1 = 1.0;
  }
  return l;
}

Limits barLimits(const BarChart& b) {
  Limits l{};
  l.x0 = 0.0;
  l.x1 = static_cast<double>(std::max<std::size_t>(1, b.groups.size()));
  if (b.ylim) {
    std::tie(l.y0, l.y1) = widen(b.ylim->first, b.ylim->second);
    return l;
  }
  double lo = 0.0, hi = 0.0;
  for (const BarSeries& s : b.series) {
    for (const auto* vs : {&s.values, &s.markers}) {
      for (const double v : *vs) {
        if (!std::isfinite(v)) continue;
        lo = std::min(lo, v);
        hi = std::max(hi, v);
      }
    }
  }
  std::tie(l.y0, l.y1) = widen(lo, hi);
  const double pad = 0.1 * (l.y1 - l.y0);
  if (hi > 0.0) l.y1 += pad;
  if (lo < 0.0) l.y0 -= pad;
  return l;
}

void setColor(cairo_t* cr, const Color& c, double alpha = 1.0) {
  cairo_set_source_rgba(cr, c.r, c.g, c.b, alpha);
}

// halign: 0 left, 0.5 centre, 1 right of x; valign: 0 top, 0.5 middle, 1 bottom at y.
void drawText(cairo_t* cr, const std::string& text, double x, double y, double halign,
              double valign, double size, bool bold = false, double angle = 0.0) {
  if (text.empty()) return;
  cairo_save(cr);
  cairo_select_font_face(cr, kFontFace, CAIRO_FONT_SLANT_NORMAL,
                         bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size);
  cairo_text_extents_t te;
  cairo_text_extents(cr, text.c_str(), &te);
  cairo_font_extents_t fe;
  cairo_font_extents(cr, &fe);
  cairo_translate(cr, x, y);
  cairo_rotate(cr, angle);
  const double h = fe.ascent + fe.descent;
  cairo_move_to(cr, -halign * te.x_advance, -valign * h + fe.ascent);
  cairo_show_text(cr, text.c_str());
  cairo_restore(cr);
}

double textWidth(cairo_t* cr, const std::string& text, double size) {
  cairo_save(cr);
  cairo_select_font_face(cr, kFontFace, CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size);
  cairo_text_extents_t te;
  cairo_text_extents(cr, text.c_str(), &te);
  cairo_restore(cr);
  return te.x_advance;
}

struct Mapper {
  Rect area;
  Limits lim;
  double px(double x) const { return area.x + (x - lim.x0) / (lim.x1 - lim.x0) * area.w; }
  double py(double y) const {
    return area.y + area.h - (y - lim.y0) / (lim.y1 - lim.y0) * area.h;
  }
};

void setDash(cairo_t* cr, bool dashed, double width) {
  if (!dashed) {
    cairo_set_dash(cr, nullptr, 0, 0.0);
    return;
  }
  const double unit = std::max(1.0, width);
  const double dash[2] = {5.0 * unit, 3.5 * unit};
  cairo_set_dash(cr, dash, 2, 0.0);
}

// Frame, grid, ticks and tick labels on the y axis and, unless x_ticks is false, the x axis.
void drawFrame(cairo_t* cr, const Mapper& m, bool grid, bool x_ticks) {
  const Rect& a = m.area;
  const std::vector<double> yt = niceTicks(m.lim.y0, m.lim.y1, std::max(3, static_cast<int>(a.h / 40)));
  const double ys = niceStep(m.lim.y0, m.lim.y1, std::max(3, static_cast<int>(a.h / 40)));
  std::vector<double> xt;
  double xs = 1.0;
  if (x_ticks) {
    const int nx = std::max(3, static_cast<int>(a.w / 70));
    xt = niceTicks(m.lim.x0, m.lim.x1, nx);
    xs = niceStep(m.lim.x0, m.lim.x1, nx);
  }
  cairo_set_line_width(cr, 1.0);
  cairo_set_dash(cr, nullptr, 0, 0.0);
  if (grid) {
    cairo_set_source_rgb(cr, 0.88, 0.88, 0.88);
    for (const double t : yt) {
      const double y = std::round(m.py(t)) + 0.5;
      cairo_move_to(cr, a.x, y);
      cairo_line_to(cr, a.x + a.w, y);
    }
    for (const double t : xt) {
      const double x = std::round(m.px(t)) + 0.5;
      cairo_move_to(cr, x, a.y);
      cairo_line_to(cr, x, a.y + a.h);
    }
    cairo_stroke(cr);
  }
  cairo_set_source_rgb(cr, 0.0, 0.0, 0.0);
  for (const double t : yt) {
    const double y = std::round(m.py(t)) + 0.5;
    cairo_move_to(cr, a.x - 4.0, y);
    cairo_line_to(cr, a.x, y);
    drawText(cr, formatTick(t, ys), a.x - 6.0, y, 1.0, 0.5, kTickFont);
  }
  for (const double t : xt) {
    const double x = std::round(m.px(t)) + 0.5;
    cairo_move_to(cr, x, a.y + a.h);
    cairo_line_to(cr, x, a.y + a.h + 4.0);
    drawText(cr, formatTick(t, xs), x, a.y + a.h + 6.0, 0.5, 0.0, kTickFont);
  }
  cairo_stroke(cr);
}

void drawBorder(cairo_t* cr, const Rect& a) {
  cairo_set_dash(cr, nullptr, 0, 0.0);
  cairo_set_line_width(cr, 1.0);
  cairo_set_source_rgb(cr, 0.0, 0.0, 0.0);
  cairo_rectangle(cr, std::round(a.x) + 0.5, std::round(a.y) + 0.5, std::round(a.w) - 1.0,
                  std::round(a.h) - 1.0);
  cairo_stroke(cr);
}

void drawLabels(cairo_t* cr, const Rect& a, const std::string& title, const std::string& xlabel,
                const std::string& ylabel) {
  cairo_set_source_rgb(cr, 0.0, 0.0, 0.0);
  drawText(cr, title, a.x + 0.5 * a.w, a.y - 6.0, 0.5, 1.0, kTitleFont, true);
  drawText(cr, xlabel, a.x + 0.5 * a.w, a.y + a.h + 24.0, 0.5, 0.0, kLabelFont);
  drawText(cr, ylabel, a.x - kMarginLeft + 4.0, a.y + 0.5 * a.h, 0.5, 0.0, kLabelFont, false,
           -M_PI / 2.0);
}

struct LegendEntry {
  std::string label;
  Color color;
  double width;
  bool dashed;
  bool box;  // filled box (bars) instead of a line sample
};

void drawLegend(cairo_t* cr, const Rect& a, const std::vector<LegendEntry>& entries,
                LegendPosition pos) {
  if (entries.empty()) return;
  double tw = 0.0;
  for (const LegendEntry& e : entries) tw = std::max(tw, textWidth(cr, e.label, kTickFont));
  const double row = 16.0;
  const double w = 8.0 + 24.0 + 6.0 + tw + 8.0;
  const double h = 6.0 + row * static_cast<double>(entries.size()) + 2.0;
  const bool right = pos == LegendPosition::UpperRight || pos == LegendPosition::LowerRight;
  const bool upper = pos == LegendPosition::UpperRight || pos == LegendPosition::UpperLeft;
  const double x = std::round(right ? a.x + a.w - w - 8.0 : a.x + 8.0) + 0.5;
  const double y = std::round(upper ? a.y + 8.0 : a.y + a.h - h - 8.0) + 0.5;
  cairo_set_dash(cr, nullptr, 0, 0.0);
  cairo_rectangle(cr, x, y, w, h);
  cairo_set_source_rgba(cr, 1.0, 1.0, 1.0, 0.9);
  cairo_fill_preserve(cr);
  cairo_set_source_rgb(cr, 0.6, 0.6, 0.6);
  cairo_set_line_width(cr, 1.0);
  cairo_stroke(cr);
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const LegendEntry& e = entries[i];
    const double cy = y + 6.0 + row * (static_cast<double>(i) + 0.5);
    setColor(cr, e.color);
    if (e.box) {
      cairo_rectangle(cr, x + 8.0 + 6.0, cy - 5.0, 12.0, 10.0);
      cairo_fill(cr);
    } else {
      cairo_set_line_width(cr, std::min(e.width, 4.0));
      setDash(cr, e.dashed, std::min(e.width, 4.0));
      cairo_move_to(cr, x + 8.0, cy);
      cairo_line_to(cr, x + 8.0 + 24.0, cy);
      cairo_stroke(cr);
      cairo_set_dash(cr, nullptr, 0, 0.0);
    }
    cairo_set_source_rgb(cr, 0.0, 0.0, 0.0);
    drawText(cr, e.label, x + 8.0 + 24.0 + 6.0, cy, 0.0, 0.5, kTickFont);
  }
}

void drawSeries(cairo_t* cr, const Mapper& m, const Series& s) {
  const std::size_t n = s.x.size();
  bool open = false;
  for (std::size_t i = 0; i < n; ++i) {
    const bool ok = std::isfinite(s.x[i]) && std::isfinite(s.y[i]);
    if (!ok) {
      open = false;
      continue;
    }
    const double px = m.px(s.x[i]);
    const double py = m.py(s.y[i]);
    if (!open) {
      cairo_move_to(cr, px, py);
      open = true;
    } else if (s.steps) {
      cairo_line_to(cr, px, m.py(s.y[i - 1]));
      cairo_line_to(cr, px, py);
    } else {
      cairo_line_to(cr, px, py);
    }
  }
  setColor(cr, s.color);
  cairo_set_line_width(cr, s.width_px);
  setDash(cr, s.dashed, s.width_px);
  cairo_stroke(cr);
  cairo_set_dash(cr, nullptr, 0, 0.0);
}

void drawLines(cairo_t* cr, const Rect& area, const Axes& a) {
  for (std::size_t k = 0; k < a.series.size(); ++k) {
    if (a.series[k].x.size() != a.series[k].y.size()) {
      throw std::invalid_argument("walk::plot: series " + std::to_string(k) + " ('" +
                                  a.series[k].label + "') has " +
                                  std::to_string(a.series[k].x.size()) + " x values but " +
                                  std::to_string(a.series[k].y.size()) + " y values");
    }
  }
  const Mapper m{area, lineLimits(a)};
  cairo_save(cr);
  cairo_rectangle(cr, area.x, area.y, area.w, area.h);
  cairo_clip(cr);
  for (const auto& [x0, x1] : a.vspans) {
    cairo_rectangle(cr, m.px(std::min(x0, x1)), area.y, std::abs(m.px(x1) - m.px(x0)), area.h);
  }
  cairo_set_source_rgba(cr, 0.5, 0.5, 0.5, 0.25);
  cairo_fill(cr);
  cairo_restore(cr);
  drawFrame(cr, m, a.grid, true);
  cairo_save(cr);
  cairo_rectangle(cr, area.x, area.y, area.w, area.h);
  cairo_clip(cr);
  cairo_set_line_width(cr, 1.0);
  setDash(cr, true, 1.0);
  cairo_set_source_rgb(cr, 0.35, 0.35, 0.35);
  for (const double v : a.vlines) {
    cairo_move_to(cr, m.px(v), area.y);
    cairo_line_to(cr, m.px(v), area.y + area.h);
  }
  for (const double h : a.hlines) {
    cairo_move_to(cr, area.x, m.py(h));
    cairo_line_to(cr, area.x + area.w, m.py(h));
  }
  cairo_stroke(cr);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  for (const Series& s : a.series) drawSeries(cr, m, s);
  cairo_restore(cr);
  drawBorder(cr, area);
  drawLabels(cr, area, a.title, a.xlabel, a.ylabel);
  if (a.legend) {
    std::vector<LegendEntry> entries;
    for (const Series& s : a.series) {
      if (!s.label.empty()) entries.push_back({s.label, s.color, s.width_px, s.dashed, false});
    }
    drawLegend(cr, area, entries, a.legend_position);
  }
}

std::string formatValue(const std::string& fmt, double v) {
  if (!std::isfinite(v)) return "n/a";
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt.c_str(), v);
  return buf;
}

void drawBars(cairo_t* cr, const Rect& area, const BarChart& b) {
  for (std::size_t k = 0; k < b.series.size(); ++k) {
    if (b.series[k].values.size() != b.groups.size()) {
      throw std::invalid_argument("walk::plot: bar series " + std::to_string(k) + " ('" +
                                  b.series[k].label + "') has " +
                                  std::to_string(b.series[k].values.size()) +
                                  " values for " + std::to_string(b.groups.size()) + " groups");
    }
    if (!b.series[k].markers.empty() && b.series[k].markers.size() != b.groups.size()) {
      throw std::invalid_argument("walk::plot: bar series " + std::to_string(k) + " ('" + b.series[k].label +
                                  "') has " + std::to_string(b.series[k].markers.size()) + " markers for " +
                                  std::to_string(b.groups.size()) + " groups");
    }
  }
  const Mapper m{area, barLimits(b)};
  drawFrame(cr, m, true, false);
  const double ns = static_cast<double>(std::max<std::size_t>(1, b.series.size()));
  const double bw = 0.8 / ns;
  const double base = std::clamp(0.0, m.lim.y0, m.lim.y1);
  cairo_save(cr);
  cairo_rectangle(cr, area.x, area.y, area.w, area.h);
  cairo_clip(cr);
  for (std::size_t j = 0; j < b.series.size(); ++j) {
    const BarSeries& s = b.series[j];
    for (std::size_t i = 0; i < b.groups.size(); ++i) {
      const double v = s.values[i];
      const double left = static_cast<double>(i) + 0.1 + bw * static_cast<double>(j);
      const double x0 = m.px(left);
      const double x1 = m.px(left + bw);
      if (std::isfinite(v)) {
        const double y0 = m.py(base);
        const double y1 = m.py(v);
        setColor(cr, s.color);
        cairo_rectangle(cr, x0 + 0.5, std::min(y0, y1), x1 - x0 - 1.0, std::abs(y1 - y0));
        cairo_fill(cr);
      }
      if (!s.markers.empty() && std::isfinite(s.markers[i])) {
        const double ym = std::round(m.py(s.markers[i])) + 0.5;
        cairo_set_source_rgb(cr, 0.0, 0.0, 0.0);
        cairo_set_dash(cr, nullptr, 0, 0.0);
        cairo_set_line_width(cr, 3.0);
        cairo_move_to(cr, x0 - 1.0, ym);
        cairo_line_to(cr, x1 + 1.0, ym);
        cairo_stroke(cr);
      }
      if (b.show_values) {
        cairo_set_source_rgb(cr, 0.0, 0.0, 0.0);
        const double yv = std::isfinite(v) ? m.py(v) : m.py(base);
        const bool below = std::isfinite(v) && v < base;
        drawText(cr, formatValue(b.value_format, v), 0.5 * (x0 + x1), below ? yv + 2.0 : yv - 2.0,
                 0.5, below ? 0.0 : 1.0, kTickFont - 1.0);
      }
    }
  }
  cairo_restore(cr);
  cairo_set_source_rgb(cr, 0.0, 0.0, 0.0);
  for (std::size_t i = 0; i < b.groups.size(); ++i) {
    drawText(cr, b.groups[i], m.px(static_cast<double>(i) + 0.5), area.y + area.h + 6.0, 0.5, 0.0,
             kTickFont);
  }
  drawBorder(cr, area);
  drawLabels(cr, area, b.title, b.xlabel, b.ylabel);
  if (b.legend) {
    std::vector<LegendEntry> entries;
    for (const BarSeries& s : b.series) {
      if (!s.label.empty()) entries.push_back({s.label, s.color, 1.0, false, true});
    }
    bool markers = false;
    for (const BarSeries& s : b.series)
      for (const double v : s.markers) markers = markers || std::isfinite(v);
    if (markers && !b.marker_label.empty()) entries.push_back({b.marker_label, colors::kBlack, 3.0, false, false});
    drawLegend(cr, area, entries, LegendPosition::UpperRight);
  }
}

}  // namespace

Figure::Figure(int width_px, int height_px, int rows, int cols)
    : width_(width_px), height_(height_px), rows_(rows), cols_(cols) {
  if (width_px < 50 || height_px < 50 || width_px > 20000 || height_px > 20000) {
    throw std::invalid_argument("walk::plot::Figure: expected 50..20000 x 50..20000 px, got " +
                                std::to_string(width_px) + " x " + std::to_string(height_px));
  }
  if (rows < 1 || cols < 1) {
    throw std::invalid_argument("walk::plot::Figure: expected rows, cols >= 1, got " +
                                std::to_string(rows) + " x " + std::to_string(cols));
  }
  cells_.resize(static_cast<std::size_t>(rows * cols));
}

const Figure::Cell& Figure::cell(int row, int col) const {
  if (row < 0 || row >= rows_ || col < 0 || col >= cols_) {
    throw std::out_of_range("walk::plot::Figure: cell (" + std::to_string(row) + ", " +
                            std::to_string(col) + ") outside the " + std::to_string(rows_) +
                            " x " + std::to_string(cols_) + " grid");
  }
  return cells_[static_cast<std::size_t>(row * cols_ + col)];
}

Axes& Figure::axes(int row, int col) {
  Cell& c = const_cast<Cell&>(cell(row, col));
  if (c.kind == Kind::Bars) {
    throw std::logic_error("walk::plot::Figure: cell (" + std::to_string(row) + ", " +
                           std::to_string(col) + ") is a bar chart, not line axes");
  }
  c.kind = Kind::Lines;
  return c.axes;
}

BarChart& Figure::barChart(int row, int col) {
  Cell& c = const_cast<Cell&>(cell(row, col));
  if (c.kind == Kind::Lines) {
    throw std::logic_error("walk::plot::Figure: cell (" + std::to_string(row) + ", " +
                           std::to_string(col) + ") holds line axes, not a bar chart");
  }
  c.kind = Kind::Bars;
  return c.bars;
}

void Figure::setTitle(std::string title) { title_ = std::move(title); }

Rect Figure::plotArea(int row, int col) const {
  cell(row, col);
  const double top = title_.empty() ? 0.0 : kFigureTitleBand;
  const double cw = static_cast<double>(width_) / cols_;
  const double ch = (static_cast<double>(height_) - top) / rows_;
  const double x = std::round(cw * col + kMarginLeft);
  const double y = std::round(top + ch * row + kMarginTop);
  const double w = std::round(cw - kMarginLeft - kMarginRight);
  const double h = std::round(ch - kMarginTop - kMarginBottom);
  return {x, y, std::max(w, 1.0), std::max(h, 1.0)};
}

double Figure::xToPixel(double x, int row, int col) const {
  const Cell& c = cell(row, col);
  const Limits l = c.kind == Kind::Bars ? barLimits(c.bars) : lineLimits(c.axes);
  return Mapper{plotArea(row, col), l}.px(x);
}

double Figure::yToPixel(double y, int row, int col) const {
  const Cell& c = cell(row, col);
  const Limits l = c.kind == Kind::Bars ? barLimits(c.bars) : lineLimits(c.axes);
  return Mapper{plotArea(row, col), l}.py(y);
}

void Figure::save(const std::string& png_path) const {
  SurfacePtr surface(cairo_image_surface_create(CAIRO_FORMAT_ARGB32, width_, height_));
  if (cairo_surface_status(surface.get()) != CAIRO_STATUS_SUCCESS) {
    throw std::runtime_error("walk::plot: cannot create a " + std::to_string(width_) + " x " +
                             std::to_string(height_) + " image for '" + png_path + "'");
  }
  ContextPtr ctx(cairo_create(surface.get()));
  cairo_t* cr = ctx.get();
  cairo_set_source_rgb(cr, 1.0, 1.0, 1.0);
  cairo_paint(cr);
  if (!title_.empty()) {
    cairo_set_source_rgb(cr, 0.0, 0.0, 0.0);
    drawText(cr, title_, 0.5 * width_, 0.5 * kFigureTitleBand + 2.0, 0.5, 0.5, kTitleFont + 1.0,
             true);
  }
  for (int r = 0; r < rows_; ++r) {
    for (int c = 0; c < cols_; ++c) {
      const Cell& cl = cell(r, c);
      const Rect area = plotArea(r, c);
      if (cl.kind == Kind::Bars) {
        drawBars(cr, area, cl.bars);
      } else if (cl.kind == Kind::Lines) {
        drawLines(cr, area, cl.axes);
      }
    }
  }
  cairo_surface_flush(surface.get());
  const cairo_status_t st = cairo_surface_write_to_png(surface.get(), png_path.c_str());
  if (st != CAIRO_STATUS_SUCCESS) {
    throw std::runtime_error("walk::plot: cannot write PNG '" + png_path +
                             "': " + cairo_status_to_string(st));
  }
}

namespace {
// Ticks k * step inside [lo, hi], with a relative slack against rounding.
double tickCount(double lo, double hi, double step) {
  const double eps = 1e-9;
  return std::floor(hi / step + eps) - std::ceil(lo / step - eps) + 1.0;
}
}  // namespace

double niceStep(double lo, double hi, int max_ticks) {
  if (!std::isfinite(lo) || !std::isfinite(hi) || !(hi > lo)) return 0.0;
  const int maxt = std::max(3, max_ticks);
  const double raw = (hi - lo) / (maxt - 1);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)) - 1.0);
  // The smallest 1-2-5 step that gives at most maxt ticks (raw / 10 is always too small).
  double step = mag;
  for (int e = 0; e < 4; ++e) {
    for (const double m : {1.0, 2.0, 5.0}) {
      step = m * mag * std::pow(10.0, e);
      if (tickCount(lo, hi, step) <= maxt) return step;
    }
  }
  return step;
}

std::vector<double> niceTicks(double lo, double hi, int max_ticks) {
  std::vector<double> ticks;
  if (!std::isfinite(lo) || !std::isfinite(hi) || lo > hi) return ticks;
  if (lo == hi) {
    ticks.push_back(lo);
    return ticks;
  }
  const double step = niceStep(lo, hi, max_ticks);
  const double first = std::ceil(lo / step - 1e-9);
  const double count = tickCount(lo, hi, step);
  for (double k = 0.0; k < count; k += 1.0) {
    double t = (first + k) * step;
    if (std::abs(t) < 1e-9 * step) t = 0.0;
    ticks.push_back(t);
  }
  return ticks;
}

std::string formatTick(double value, double step) {
  if (!std::isfinite(value)) return "";
  char buf[64];
  const double a = std::abs(value);
  if (step <= 0.0 || !std::isfinite(step) || a >= 1e6 ||
      step < 1e-6) {
    std::snprintf(buf, sizeof buf, "%.3g", value);
  } else {
    const int decimals = std::max(0, static_cast<int>(-std::floor(std::log10(step) + 1e-9)));
    std::snprintf(buf, sizeof buf, "%.*f", decimals, value);
  }
  std::string s = buf;
  // No "-0" / "-0.00".
  if (s.find_first_not_of("-0.") == std::string::npos && s[0] == '-') s.erase(0, 1);
  return s;
}

}  // namespace walk::plot
