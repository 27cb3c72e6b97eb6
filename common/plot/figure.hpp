#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

// Paper-style line figures (time on x in seconds, CoM thick, CoP thin, bounds dashed) and bar
// charts, drawn with cairo into PNG files. Setup/offline use only: nothing here is real-time safe.
namespace walk::plot {

// Linear RGB in [0, 1].
struct Color {
  double r, g, b;
};

namespace colors {
inline constexpr Color kBlack{0.0, 0.0, 0.0};
inline constexpr Color kGray{0.5, 0.5, 0.5};
inline constexpr Color kRed{0.84, 0.15, 0.16};
inline constexpr Color kBlue{0.12, 0.47, 0.71};
inline constexpr Color kGreen{0.17, 0.63, 0.17};
inline constexpr Color kOrange{1.0, 0.5, 0.05};
inline constexpr Color kPurple{0.58, 0.4, 0.74};
}  // namespace colors

// One polyline. x and y have the same length (a mismatch throws at save()); a non-finite x or y
// breaks the line there. An empty series draws nothing (its legend entry still shows).
struct Series {
  std::vector<double> x, y;
  std::string label;  // empty: no legend entry
  Color color = colors::kBlack;
  double width_px = 1.5;
  bool dashed = false;
  bool steps = false;  // staircase: y_i holds from x_i to x_{i+1}
};

enum class LegendPosition { UpperRight, UpperLeft, LowerRight, LowerLeft };

struct Axes {
  std::string title, xlabel, ylabel;
  std::vector<Series> series;
  // Axis limits; by default x spans the finite data exactly and y the finite data plus 5 %.
  std::optional<std::pair<double, double>> xlim, ylim;
  bool legend = true;
  LegendPosition legend_position = LegendPosition::UpperRight;
  bool grid = true;
  // Shaded vertical spans [x0, x1] (e.g. an impact) and dashed vertical lines, in x units.
  std::vector<std::pair<double, double>> vspans;
  std::vector<double> vlines;
  // Dashed horizontal lines, in y units.
  std::vector<double> hlines;
};

struct BarSeries {
  std::string label;
  Color color = colors::kBlue;
  std::vector<double> values;  // one per group; NaN: no bar
  // Empty, or one per group (NaN: none): a thick black line across the bar's slot at that value
  // (e.g. a limit the bar is measured against).
  std::vector<double> markers = {};
};

// Grouped bars: groups along x, one bar per series inside each group.
struct BarChart {
  std::string title, xlabel, ylabel;
  std::vector<std::string> groups;
  std::vector<BarSeries> series;
  std::optional<std::pair<double, double>> ylim;  // default: [min(0, data), max(0, data) + 10 %]
  bool legend = true;
  bool show_values = true;      // value printed above each bar
  std::string marker_label;     // legend entry of the series' markers (none when empty)
  std::string value_format = "%.3g";  // printf format of one double
};

// Pixel rectangle, origin at the top-left corner of the image, y down.
struct Rect {
  double x, y, w, h;
};

class Figure {
 public:
  // width_px, height_px >= 50, rows, cols >= 1; throws std::invalid_argument otherwise.
  Figure(int width_px, int height_px, int rows = 1, int cols = 1);

  // The line plot in cell (row, col). Throws std::out_of_range for a bad cell and
  // std::logic_error if the cell is already a bar chart.
  Axes& axes(int row = 0, int col = 0);
  // The bar chart in cell (row, col). Throws like axes() (logic_error if it holds line axes).
  BarChart& barChart(int row = 0, int col = 0);

  // Title above all cells.
  void setTitle(std::string title);

  // Renders and writes a PNG. Throws std::runtime_error naming the path when the file cannot be
  // written, std::invalid_argument naming the series when x and y sizes differ.
  void save(const std::string& png_path) const;

  // Layout, for tests and annotations: the plotting area of a cell in pixels, and the mapping
  // of data coordinates of that cell (with the limits save() would use) to pixels.
  Rect plotArea(int row = 0, int col = 0) const;
  double xToPixel(double x, int row = 0, int col = 0) const;
  double yToPixel(double y, int row = 0, int col = 0) const;

  int width() const { return width_; }
  int height() const { return height_; }

 private:
  enum class Kind { Empty, Lines, Bars };
  struct Cell {
    Kind kind = Kind::Empty;
    Axes axes;
    BarChart bars;
  };
  const Cell& cell(int row, int col) const;

  int width_, height_, rows_, cols_;
  std::string title_;
  std::vector<Cell> cells_;
};

// Tick positions k * step in [lo, hi] for the smallest 1-2-5 step (1, 2 or 5 times a power of
// ten) that gives at most max(3, max_ticks) of them; at least one. Empty when lo or hi is not
// finite or lo > hi; {lo} when lo == hi.
std::vector<double> niceTicks(double lo, double hi, int max_ticks = 7);

// The step niceTicks() uses (0 when lo >= hi or not finite).
double niceStep(double lo, double hi, int max_ticks = 7);

// Tick label with as many decimals as the step needs ("0.4" for step 0.2, "10" for step 5).
std::string formatTick(double value, double step);

}  // namespace walk::plot
