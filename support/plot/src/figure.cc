#include "aquavis/plot/figure.h"

#include <algorithm>
#include <cmath>
#include <iomanip>

namespace aquavis::plot {
namespace {

constexpr double kTitleLine = 18;  // pixels per title line
constexpr char kFont[] = "font-family=\"sans-serif\"";

double Step(double lo, double hi, int target) {
  const double raw = (hi - lo) / std::max(1, target);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    if (m * mag >= raw) return m * mag;
  }
  return 10 * mag;
}

}  // namespace

std::vector<double> Ticks(double lo, double hi, int target, bool integer) {
  std::vector<double> t;
  if (!(hi > lo) || !std::isfinite(lo) || !std::isfinite(hi)) return t;
  const double step = integer ? std::max(1.0, Step(lo, hi, target)) : Step(lo, hi, target);
  // An integer counter: a floating one accumulates rounding with every step.
  const double first = std::ceil(lo / step - 1e-9);
  for (long k = 0;; ++k) {
    const double v = (first + double(k)) * step;
    if (v > hi + 1e-9 * step) break;
    t.push_back(std::abs(v) < 1e-9 * step ? 0.0 : v);
  }
  return t;
}

std::string TickLabel(double value, double step) {
  int decimals = 0;
  while (decimals < 6 && std::abs(step * std::pow(10.0, decimals) -
                                  std::round(step * std::pow(10.0, decimals))) > 1e-6) {
    ++decimals;
  }
  std::ostringstream os;
  os << std::fixed << std::setprecision(decimals) << value;
  return os.str();
}

std::string Escape(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

Figure::Figure(std::vector<std::string> title, Axis x, Axis y, double width, double height)
    : title_(std::move(title)), x_(std::move(x)), y_(std::move(y)), width_(width), height_(height) {
  if (!(x_.hi > x_.lo)) x_.hi = x_.lo + 1;
  if (!(y_.hi > y_.lo)) y_.hi = y_.lo + 1;
  sx_ = width_ / (x_.hi - x_.lo);
  sy_ = height_ / (y_.hi - y_.lo);
  top_ = 16 + kTitleLine * static_cast<double>(title_.size());
}

Figure Figure::Map(std::vector<std::string> title, Axis x, Axis y, double pixels_per_unit) {
  const double w = (x.hi - x.lo) * pixels_per_unit, h = (y.hi - y.lo) * pixels_per_unit;
  return Figure(std::move(title), std::move(x), std::move(y), w, h);
}

Figure Figure::Chart(std::vector<std::string> title, Axis x, Axis y, double width, double height) {
  return Figure(std::move(title), std::move(x), std::move(y), width, height);
}

void Figure::Legend(Swatch swatch, const std::string& colour, const std::string& label) {
  legend_.push_back({swatch, colour, label});
}

void Figure::ScaleBar(double metres) { scale_bar_ = metres; }

// Axes on the left and bottom edges of the plot area, ticks and their labels, the axis labels.
std::string Figure::Frame() const {
  std::ostringstream o;
  const double x0 = left_, y0 = top_ + height_, x1 = left_ + width_;
  o << "<rect class=\"plot-area\" x=\"" << x0 << "\" y=\"" << top_ << "\" width=\"" << width_
    << "\" height=\"" << height_ << "\" fill=\"none\" stroke=\"#ccc\"/>\n";
  o << "<line class=\"axis x\" x1=\"" << x0 << "\" y1=\"" << y0 << "\" x2=\"" << x1 << "\" y2=\""
    << y0 << "\" stroke=\"black\"/>\n";
  o << "<line class=\"axis y\" x1=\"" << x0 << "\" y1=\"" << y0 << "\" x2=\"" << x0 << "\" y2=\""
    << top_ << "\" stroke=\"black\"/>\n";
  const std::vector<double> xt = Ticks(x_.lo, x_.hi, 8, x_.integer),
                            yt = Ticks(y_.lo, y_.hi, 6, y_.integer);
  const double xs = xt.size() > 1 ? xt[1] - xt[0] : 1, ys = yt.size() > 1 ? yt[1] - yt[0] : 1;
  for (double v : xt) {
    o << "<line x1=\"" << X(v) << "\" y1=\"" << y0 << "\" x2=\"" << X(v) << "\" y2=\"" << y0 + 5
      << "\" stroke=\"black\"/>\n<text class=\"tick x\" data-value=\"" << v << "\" x=\"" << X(v)
      << "\" y=\"" << y0 + 18 << "\" " << kFont << " font-size=\"11\" text-anchor=\"middle\">"
      << TickLabel(v, xs) << "</text>\n";
  }
  for (double v : yt) {
    o << "<line x1=\"" << x0 - 5 << "\" y1=\"" << Y(v) << "\" x2=\"" << x0 << "\" y2=\"" << Y(v)
      << "\" stroke=\"black\"/>\n<text class=\"tick y\" data-value=\"" << v << "\" x=\"" << x0 - 8
      << "\" y=\"" << Y(v) + 4 << "\" " << kFont << " font-size=\"11\" text-anchor=\"end\">"
      << TickLabel(v, ys) << "</text>\n";
  }
  o << "<text class=\"axis-label x\" x=\"" << x0 + width_ / 2 << "\" y=\"" << y0 + 38 << "\" "
    << kFont << " font-size=\"13\" text-anchor=\"middle\">" << Escape(x_.label) << "</text>\n";
  const double ly = top_ + height_ / 2;
  o << "<text class=\"axis-label y\" x=\"16\" y=\"" << ly << "\" transform=\"rotate(-90 16 " << ly
    << ")\" " << kFont << " font-size=\"13\" text-anchor=\"middle\">" << Escape(y_.label)
    << "</text>\n";
  return o.str();
}

std::string Figure::LegendSvg() const {
  std::ostringstream o;
  const double x = left_ + width_ + 16;
  o << "<g class=\"legend\">\n";
  for (std::size_t i = 0; i < legend_.size(); ++i) {
    const Entry& e = legend_[i];
    const double y = top_ + 10 + 20 * static_cast<double>(i);
    o << "<g class=\"legend-entry\" data-label=\"" << Escape(e.label) << "\">";
    switch (e.swatch) {
      case Swatch::kLine:
      case Swatch::kDashed:
        o << "<line x1=\"" << x << "\" y1=\"" << y << "\" x2=\"" << x + 22 << "\" y2=\"" << y
          << "\" stroke=\"" << e.colour << "\" stroke-width=\"3\""
          << (e.swatch == Swatch::kDashed ? " stroke-dasharray=\"6 3\"" : "") << "/>";
        break;
      case Swatch::kDot:
        o << "<circle cx=\"" << x + 11 << "\" cy=\"" << y << "\" r=\"5\" fill=\"" << e.colour
          << "\" stroke=\"black\" stroke-width=\"0.5\"/>";
        break;
      case Swatch::kSquare:
      case Swatch::kArea:
        o << "<rect x=\"" << x + 4 << "\" y=\"" << y - 7 << "\" width=\"14\" height=\"14\" fill=\""
          << e.colour << "\"" << (e.swatch == Swatch::kArea ? " stroke=\"#555\"" : "") << "/>";
        break;
      case Swatch::kOutline:
        o << "<rect x=\"" << x + 4 << "\" y=\"" << y - 7
          << "\" width=\"14\" height=\"14\" fill=\"none\" stroke=\"" << e.colour
          << "\" stroke-dasharray=\"3 2\"/>";
        break;
    }
    o << "<text x=\"" << x + 30 << "\" y=\"" << y + 4 << "\" " << kFont << " font-size=\"12\">"
      << Escape(e.label) << "</text></g>\n";
  }
  o << "</g>\n";
  return o.str();
}

std::string Figure::Svg() const {
  const double w = left_ + width_ + right_,
               h = std::max(top_ + height_ + bottom_,
                            top_ + 20 * static_cast<double>(legend_.size()) + 20);
  std::ostringstream o;
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << w << "\" height=\"" << h
    << "\" viewBox=\"0 0 " << w << " " << h << "\">\n<title>"
    << Escape(title_.empty() ? "" : title_.front()) << "</title>\n"
    << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
    << "<clipPath id=\"plot-clip\"><rect x=\"" << left_ << "\" y=\"" << top_ << "\" width=\""
    << width_ << "\" height=\"" << height_ << "\"/></clipPath>\n";
  for (std::size_t i = 0; i < title_.size(); ++i) {
    o << "<text class=\"title\" x=\"" << left_ << "\" y=\"" << 20 + kTitleLine * double(i) << "\" "
      << kFont << " font-size=\"" << (i == 0 ? 15 : 12) << "\""
      << (i == 0 ? " font-weight=\"bold\"" : "") << ">" << Escape(title_[i]) << "</text>\n";
  }
  o << "<g id=\"plot\" clip-path=\"url(#plot-clip)\">\n" << plot_.str() << "</g>\n" << Frame();
  if (scale_bar_ > 0) {
    const double x0 = left_ + 12, y0 = top_ + height_ - 12, x1 = x0 + scale_bar_ * sx_;
    o << "<g class=\"scale-bar\" data-metres=\"" << scale_bar_ << "\"><line x1=\"" << x0
      << "\" y1=\"" << y0 << "\" x2=\"" << x1 << "\" y2=\"" << y0
      << "\" stroke=\"black\" stroke-width=\"3\"/><text x=\"" << (x0 + x1) / 2 << "\" y=\""
      << y0 - 6 << "\" " << kFont << " font-size=\"11\" text-anchor=\"middle\">" << scale_bar_
      << " m</text></g>\n";
  }
  o << LegendSvg() << "</svg>\n";
  return o.str();
}

}  // namespace aquavis::plot
