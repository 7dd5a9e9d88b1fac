// aquavis::plot — SVG figures a person can read: a plot area with axes, ticks at 1-2-5 steps and
// their labels in data units, axis labels, a title (several lines), a legend and, for maps, a
// scale bar. The caller draws in data coordinates through X() and Y(); the figure adds the frame.
// Used by the CLI's pictures (client/cli/svg.cc) and the experiments' figures (sim/), so both
// look alike. No Eigen, no protobuf: strings and doubles.
//
// Elements carry classes that tests and tools can find: .title, .axis.x / .axis.y (the axis
// lines), .tick.x / .tick.y (text; data-value = the tick's value), .axis-label.x / .y, .legend
// (a group; each entry .legend-entry with data-label), .scale-bar (data-metres); the caller's
// drawing sits in the group #plot, clipped to the plot area.
#pragma once

#include <sstream>
#include <string>
#include <vector>

namespace aquavis::plot {

struct Axis {
  double lo = 0, hi = 1;  ///< the data range shown, lo < hi
  std::string label;      ///< e.g. "x (m)"
  bool integer = false;   ///< counts: ticks at whole numbers only
};

/// Ticks at multiples of a 1, 2 or 5 x 10^k step inside [lo, hi], at most about `target` of them.
std::vector<double> Ticks(double lo, double hi, int target = 8, bool integer = false);
/// A tick's label: as few decimals as its step needs ("2", "0.5", "-1.25").
std::string TickLabel(double value, double step);
/// Text made safe for SVG (& < > ").
std::string Escape(const std::string& text);

class Figure {
 public:
  enum class Swatch {
    kLine,
    kDashed,
    kDot,
    kSquare,
    kArea,
    kOutline
  };  ///< kOutline: dashed, unfilled

  /// A map: one pixel scale for both axes (`pixels_per_unit`), so distances read true.
  static Figure Map(std::vector<std::string> title, Axis x, Axis y, double pixels_per_unit);
  /// A chart: the plot area `width` x `height` pixels whatever the ranges.
  static Figure Chart(std::vector<std::string> title, Axis x, Axis y, double width, double height);

  double X(double x) const { return left_ + (x - x_.lo) * sx_; }
  double Y(double y) const { return top_ + height_ - (y - y_.lo) * sy_; }
  double PixelsPerUnitX() const { return sx_; }
  /// The drawing, in pixels from X() and Y(): appended inside #plot.
  std::ostringstream& plot() { return plot_; }

  void Legend(Swatch swatch, const std::string& colour, const std::string& label);
  /// A bar of `metres` (a map's unit) in the lower left of the plot area, labelled.
  void ScaleBar(double metres);
  std::string Svg() const;

 private:
  Figure(std::vector<std::string> title, Axis x, Axis y, double width, double height);
  std::string Frame() const;
  std::string LegendSvg() const;

  std::vector<std::string> title_;
  Axis x_, y_;
  double width_, height_, sx_, sy_;
  double left_ = 64, top_, right_ = 270, bottom_ = 48;
  std::ostringstream plot_;
  struct Entry {
    Swatch swatch;
    std::string colour, label;
  };
  std::vector<Entry> legend_;
  double scale_bar_ = 0;
};

}  // namespace aquavis::plot
