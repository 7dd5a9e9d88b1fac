#include "experiment_report.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

namespace aquavis::sim {
namespace {

constexpr double kScale = 50.0;   // pixels per metre
constexpr double kMargin = 40.0;  // pixels
const char* const kColours[] = {"#7f7f7f", "#e6550d", "#3182bd", "#31a354"};

struct Frame {
  double x0, x1, y0, y1;  // world extent
  double W() const { return (x1 - x0) * kScale + 2 * kMargin; }
  double H() const { return (y1 - y0) * kScale + 2 * kMargin; }
  double X(double x) const { return kMargin + (x - x0) * kScale; }
  double Y(double y) const { return H() - kMargin - (y - y0) * kScale; }
};

std::string Header(double w, double h, const std::string& title) {
  std::ostringstream s;
  s << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << w << "\" height=\"" << h
    << "\" viewBox=\"0 0 " << w << " " << h << "\">\n<title>" << title << "</title>\n"
    << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  return s.str();
}

bool IsFloor(const Obstacle& o) {
  return o.type == ShapeType::kBox && o.size.x() > 20 && o.size.y() > 20;
}

}  // namespace

std::string TopViewSvg(const SimWorld& world, const std::vector<NamedRun>& runs, int min_features) {
  Frame f{-1, 13, -2, 5};
  for (const auto& [name, r] : runs) {
    for (const ClosedLoopSample& s : r->samples) {
      f.x0 = std::min(f.x0, s.pose.position.x() - 0.5);
      f.x1 = std::max(f.x1, s.pose.position.x() + 0.5);
      f.y0 = std::min(f.y0, s.pose.position.y() - 0.5);
      f.y1 = std::max(f.y1, s.pose.position.y() + 0.5);
    }
  }
  std::ostringstream o;
  o << Header(f.W(), f.H() + 20, "top view: " + world.name);
  for (const Obstacle& ob : world.sim.obstacles) {
    if (IsFloor(ob)) continue;
    if (ob.type == ShapeType::kCylinder || ob.type == ShapeType::kSphere) {
      const Eigen::Vector3d c = ob.pose.translation();
      o << "<circle class=\"obstacle\" cx=\"" << f.X(c.x()) << "\" cy=\"" << f.Y(c.y()) << "\" r=\""
        << ob.radius * kScale << "\" fill=\"#d62728\" fill-opacity=\"0.5\"/>\n";
    } else if (ob.type == ShapeType::kBox) {
      o << "<polygon class=\"obstacle\" fill=\"#d62728\" fill-opacity=\"0.35\" points=\"";
      const Eigen::Vector3d h = 0.5 * ob.size;
      for (const auto& [sx, sy] : {std::pair{-1, -1}, {1, -1}, {1, 1}, {-1, 1}}) {
        const Eigen::Vector3d p = ob.pose * Eigen::Vector3d(sx * h.x(), sy * h.y(), 0);
        o << f.X(p.x()) << "," << f.Y(p.y()) << " ";
      }
      o << "\"/>\n";
    }
  }
  for (const Eigen::Vector3d& c : world.feature_centres) {
    o << "<rect class=\"objective\" x=\"" << f.X(c.x()) - 5 << "\" y=\"" << f.Y(c.y()) - 5
      << "\" width=\"10\" height=\"10\" fill=\"#1f77b4\"/>\n";
  }
  const Eigen::Vector3d g = world.goal();
  o << "<circle class=\"goal\" cx=\"" << f.X(g.x()) << "\" cy=\"" << f.Y(g.y())
    << "\" r=\"6\" fill=\"none\" stroke=\"black\" stroke-width=\"2\"/>\n";
  int k = 0;
  for (const auto& [name, r] : runs) {
    const char* col = kColours[k % 4];
    o << "<polyline class=\"path\" data-run=\"" << name << "\" fill=\"none\" stroke=\"" << col
      << "\" stroke-width=\"2.5\" points=\"";
    for (const ClosedLoopSample& s : r->samples) {
      o << f.X(s.pose.position.x()) << "," << f.Y(s.pose.position.y()) << " ";
    }
    o << "\"/>\n";
    for (const ClosedLoopSample& s : r->samples) {
      const bool seeing = s.features >= min_features;
      o << "<circle class=\"scan" << (seeing ? " seeing" : "") << "\" cx=\""
        << f.X(s.pose.position.x()) << "\" cy=\"" << f.Y(s.pose.position.y())
        << "\" r=\"3\" stroke=\"" << col << "\" fill=\"" << (seeing ? col : "white") << "\"/>\n";
    }
    o << "<text x=\"" << kMargin + 200 * k << "\" y=\"" << f.H() + 10
      << "\" font-family=\"sans-serif\" font-size=\"14\" fill=\"" << col << "\">" << name
      << "</text>\n";
    ++k;
  }
  o << "</svg>\n";
  return o.str();
}

std::string FeaturesOverTimeSvg(const std::vector<NamedRun>& runs) {
  double t_max = 1, n_max = 10;
  for (const auto& [name, r] : runs) {
    for (const ClosedLoopSample& s : r->samples) {
      t_max = std::max(t_max, s.time);
      n_max = std::max(n_max, double(s.features));
    }
  }
  const double w = 640, h = 280, left = 50, bottom = 40, top = 20, right = 20;
  auto X = [&](double t) { return left + t / t_max * (w - left - right); };
  auto Y = [&](double n) { return h - bottom - n / n_max * (h - top - bottom); };
  std::ostringstream o;
  o << Header(w, h, "features observed over time");
  o << "<line x1=\"" << left << "\" y1=\"" << Y(0) << "\" x2=\"" << w - right << "\" y2=\"" << Y(0)
    << "\" stroke=\"black\"/>\n<line x1=\"" << left << "\" y1=\"" << Y(0) << "\" x2=\"" << left
    << "\" y2=\"" << top << "\" stroke=\"black\"/>\n";
  o << "<text x=\"" << w / 2 << "\" y=\"" << h - 8
    << "\" font-family=\"sans-serif\" font-size=\"12\">time (s)</text>\n<text x=\"" << left + 8
    << "\" y=\"" << top + 10
    << "\" font-family=\"sans-serif\" font-size=\"12\">feature points per scan</text>\n";
  for (int k = 0; 10.0 * k <= t_max; ++k) {
    const double t = 10.0 * k;
    o << "<text x=\"" << X(t) - 6 << "\" y=\"" << Y(0) + 14
      << "\" font-family=\"sans-serif\" font-size=\"10\">" << t << "</text>\n";
  }
  o << "<text x=\"" << 8 << "\" y=\"" << Y(n_max) + 4
    << "\" font-family=\"sans-serif\" font-size=\"10\">" << n_max << "</text>\n";
  int k = 0;
  for (const auto& [name, r] : runs) {
    const char* col = kColours[k % 4];
    o << "<polyline class=\"features\" data-run=\"" << name << "\" fill=\"none\" stroke=\"" << col
      << "\" stroke-width=\"2\" points=\"";
    for (const ClosedLoopSample& s : r->samples) o << X(s.time) << "," << Y(s.features) << " ";
    o << "\"/>\n<text x=\"" << w - right - 150 << "\" y=\"" << top + 14 + 16 * k
      << "\" font-family=\"sans-serif\" font-size=\"13\" fill=\"" << col << "\">" << name
      << "</text>\n";
    ++k;
  }
  o << "</svg>\n";
  return o.str();
}

ProgressBar::ProgressBar(std::string label, int total)
    : label_(std::move(label)), total_(std::max(1, total)), tty_(isatty(2) == 1) {
  Draw("");
}

void ProgressBar::Tick(const std::string& what) {
  ++done_;
  Draw(what);
}

void ProgressBar::Draw(const std::string& what) {
  const int width = 30, filled = done_ * width / total_;
  const std::string bar = std::string(filled, '#') + std::string(width - filled, '.');
  if (tty_) {
    std::fprintf(stderr, "\r[%s] %3d/%d %s %-30s", bar.c_str(), done_, total_, label_.c_str(),
                 what.c_str());
    std::fflush(stderr);
  } else {
    const int decile = done_ * 10 / total_;
    if (decile != last_decile_) {
      std::fprintf(stderr, "[%s] %3d/%d %s %s\n", bar.c_str(), done_, total_, label_.c_str(),
                   what.c_str());
      last_decile_ = decile;
    }
  }
}

ProgressBar::~ProgressBar() {
  if (tty_) std::fputc('\n', stderr);
}

}  // namespace aquavis::sim
