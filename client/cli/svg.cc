#include "svg.h"

#include <sys/stat.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <limits>
#include <sstream>
#include <vector>

#include "aquavis/plot/figure.h"
#include "aquavis/v1/eigen_conversions.h"

namespace aquavis::cli {
namespace {

constexpr double kTargetWidth = 900;  // pixels of the plot area along the longer axis
constexpr std::size_t kMaxPoints = 4000;
constexpr double kBand = 0.5;  // metres beyond the route's range along a view's depth axis
constexpr double kNear = 3.0;  // metres around the route within which obstacles are fitted
constexpr char kSeeing[] = "#2ca02c", kBlind[] = "#d62728", kObstacle[] = "#bbb", kPoint[] = "#888",
               kObjective[] = "gold";

// A view: which world axes are drawn right and up.
struct View {
  const char* name;
  int right, up;
};

struct Bounds {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  void Add(const Eigen::Vector3d& p) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
};

// A figure of one view, drawing world points through the view's axes.
class Canvas {
 public:
  Canvas(plot::Figure* f, const View& v) : f_(f), v_(v) {}
  double X(const Eigen::Vector3d& p) const { return f_->X(p[v_.right]); }
  double Y(const Eigen::Vector3d& p) const { return f_->Y(p[v_.up]); }
  double Scale() const { return f_->PixelsPerUnitX(); }
  std::ostringstream& out() { return f_->plot(); }

 private:
  plot::Figure* f_;
  View v_;
};

// An obstacle as the views need it: a solid's vertices and edges (a box; a cylinder as a
// 24-sided prism; a mesh's vertices and its triangles' edges), or a sphere.
struct Solid {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::pair<std::size_t, std::size_t>> edges;
  bool sphere = false;
  double radius = 0;  // a sphere's; its centre is vertices[0]
};

Solid BoxSolid(const Eigen::Isometry3d& t, const Eigen::Vector3d& half) {
  Solid s;
  for (int i = 0; i < 8; ++i) {
    s.vertices.push_back(t * Eigen::Vector3d(i & 1 ? half.x() : -half.x(),
                                             i & 2 ? half.y() : -half.y(),
                                             i & 4 ? half.z() : -half.z()));
  }
  for (std::size_t i = 0; i < 8; ++i) {
    for (std::size_t bit : {1U, 2U, 4U}) {
      if ((i & bit) == 0) s.edges.emplace_back(i, i | bit);
    }
  }
  return s;
}

Solid CylinderSolid(const Eigen::Isometry3d& t, double r, double length) {
  constexpr std::size_t kSides = 24;
  Solid s;
  for (std::size_t i = 0; i < kSides; ++i) {
    const double a = 2 * M_PI * static_cast<double>(i) / kSides;
    for (double z : {-0.5 * length, 0.5 * length}) {
      s.vertices.push_back(t * Eigen::Vector3d(r * std::cos(a), r * std::sin(a), z));
    }
    const std::size_t next = (i + 1) % kSides;
    s.edges.insert(s.edges.end(),
                   {{2 * i, 2 * i + 1}, {2 * i, 2 * next}, {2 * i + 1, 2 * next + 1}});
  }
  return s;
}

Solid ToSolid(const v1::Obstacle& o) {
  const Eigen::Isometry3d t = v1::ToIsometry(o.pose());
  switch (o.type()) {
    case v1::Obstacle::BOX:
      return BoxSolid(t, 0.5 * v1::ToEigen(o.size()));
    case v1::Obstacle::CYLINDER:
      return CylinderSolid(t, o.radius(), o.length());
    case v1::Obstacle::SPHERE: {
      Solid s;
      s.sphere = true;
      s.radius = o.radius();
      s.vertices.push_back(t.translation());
      return s;
    }
    case v1::Obstacle::MESH: {
      Solid s;
      for (const v1::Vector3& p : o.vertices()) s.vertices.push_back(t * v1::ToEigen(p));
      const auto n = static_cast<std::size_t>(o.vertices_size());
      for (int k = 0; k + 2 < o.triangles_size(); k += 3) {
        for (int e = 0; e < 3; ++e) {
          const auto a = static_cast<std::size_t>(o.triangles(k + e)),
                     b = static_cast<std::size_t>(o.triangles(k + (e + 1) % 3));
          if (a < n && b < n) s.edges.emplace_back(a, b);
        }
      }
      return s;
    }
    default:
      return {};
  }
}

Bounds SolidBounds(const Solid& s) {
  Bounds b;
  const Eigen::Vector3d r = Eigen::Vector3d::Constant(s.radius);
  for (const Eigen::Vector3d& v : s.vertices) {
    b.Add(v - r);
    b.Add(v + r);
  }
  return b;
}

// The points whose convex hull is the solid's section by the slab lo <= p[d] <= hi: its
// vertices inside the slab and its edges' crossings of the slab's two planes.
std::vector<Eigen::Vector3d> Section(const Solid& s, int d, double lo, double hi) {
  std::vector<Eigen::Vector3d> out;
  for (const Eigen::Vector3d& v : s.vertices) {
    if (v[d] >= lo && v[d] <= hi) out.push_back(v);
  }
  for (const auto& [i, j] : s.edges) {
    const Eigen::Vector3d &a = s.vertices[i], &b = s.vertices[j];
    for (double plane : {lo, hi}) {
      if ((a[d] - plane) * (b[d] - plane) < 0) {
        out.push_back(a + (plane - a[d]) / (b[d] - a[d]) * (b - a));
      }
    }
  }
  return out;
}

using Point2 = std::pair<double, double>;

// The convex hull of points in the picture's pixels (Andrew's monotone chain).
std::vector<Point2> Hull(std::vector<Point2> p2) {
  std::sort(p2.begin(), p2.end());
  auto cross = [](const Point2& o, const Point2& a, const Point2& b) {
    return (a.first - o.first) * (b.second - o.second) -
           (a.second - o.second) * (b.first - o.first);
  };
  std::vector<Point2> hull;
  for (int pass = 0; pass < 2 && p2.size() > 1; ++pass) {
    const std::size_t start = hull.size();
    for (const Point2& q : p2) {
      while (hull.size() >= start + 2 && cross(hull[hull.size() - 2], hull.back(), q) <= 0) {
        hull.pop_back();
      }
      hull.push_back(q);
    }
    hull.pop_back();
    std::reverse(p2.begin(), p2.end());
  }
  return hull;
}

// The depth band of a view: what lies within kBand of the route's range along the axis the view
// looks along is drawn filled, the rest as a dashed outline.
struct Band {
  int depth;
  double lo, hi;
};

// What a view drew of the obstacles, for its legend.
struct Drawn {
  int filled = 0, outlined = 0, points = 0;
};

// A filled obstacle, or the dashed outline of one reaching beyond the band (.outside).
const char* Style(bool filled) {
  return filled ? "class=\"obstacle\" fill=\"#bbb\" stroke=\"#555\""
                : "class=\"obstacle outside\" fill=\"none\" stroke=\"#888\" "
                  "stroke-dasharray=\"4 3\"";
}

void Shape(const std::vector<Eigen::Vector3d>& pts, bool filled, Canvas* c) {
  std::vector<Point2> p2;
  p2.reserve(pts.size());
  for (const Eigen::Vector3d& p : pts) p2.emplace_back(c->X(p), c->Y(p));
  std::ostringstream xy;
  for (const Point2& q : Hull(p2)) xy << q.first << "," << q.second << " ";
  c->out() << "<polygon " << Style(filled) << " points=\"" << xy.str() << "\"/>\n";
}

void Circle(const Eigen::Vector3d& p, double r, bool filled, Canvas* c) {
  c->out() << "<circle " << Style(filled) << " cx=\"" << c->X(p) << "\" cy=\"" << c->Y(p)
           << "\" r=\"" << r * c->Scale() << "\"/>\n";
}

// An obstacle in a view: its section by the band filled; where it reaches beyond the band, its
// whole projection as a dashed outline too.
void DrawObstacle(const Solid& s, const Band& band, Canvas* c, Drawn* drawn) {
  if (s.vertices.empty()) return;
  const Bounds b = SolidBounds(s);
  const bool inside = b.lo[band.depth] >= band.lo && b.hi[band.depth] <= band.hi;
  if (!inside) {
    ++drawn->outlined;
    if (s.sphere) {
      Circle(s.vertices[0], s.radius, false, c);
    } else {
      Shape(s.vertices, false, c);
    }
  }
  if (s.sphere) {
    const double t =
        std::max({0.0, band.lo - s.vertices[0][band.depth], s.vertices[0][band.depth] - band.hi});
    if (t < s.radius) {
      ++drawn->filled;
      Circle(s.vertices[0], std::sqrt(s.radius * s.radius - t * t), true, c);
    }
    return;
  }
  const std::vector<Eigen::Vector3d> cut =
      inside ? s.vertices : Section(s, band.depth, band.lo, band.hi);
  if (cut.size() >= 2) {
    ++drawn->filled;
    Shape(cut, true, c);
  }
}

bool Write(const std::string& path, const std::string& text, std::string* error) {
  std::ofstream f(path);
  f << text;
  if (!f) {
    *error = path + ": cannot write";
    return false;
  }
  return true;
}

// What the pictures show, gathered once from the request and the responses.
struct Picture {
  std::vector<Eigen::Vector3f> cloud;
  struct Run {
    std::string mode;  // "AquaVis" or "AquaNav"
    const v1::PlanResponse* response;
    std::vector<Eigen::Isometry3d> poses;
  };
  std::vector<Run> runs;  // the plan, then the one it is compared with
  Eigen::Matrix3d camera = Eigen::Matrix3d::Identity();  // the first camera's axes in the body
  std::vector<Solid> solids;                             // the request's obstacles
  Bounds route;   // every run's states, the start and the goal
  Bounds bounds;  // what the views show
  std::string scene;
};

std::string Mode(bool aquanav) { return aquanav ? "AquaNav" : "AquaVis"; }

// The views' extent: the route and the objectives, and every obstacle and map point within kNear
// of them (an obstacle reaching further is cut at kNear: a 1 km seabed does not shrink the route
// to a few pixels), plus a metre all round.
Bounds FitBounds(const Picture& pic, const v1::PlanResponse& resp) {
  Bounds b = pic.route;
  for (const v1::Vector3& o : resp.objectives()) b.Add(v1::ToEigen(o));
  const Eigen::Vector3d near_lo = b.lo.array() - kNear, near_hi = b.hi.array() + kNear;
  for (const Solid& s : pic.solids) {
    const Bounds o = SolidBounds(s);
    const Eigen::Vector3d lo = o.lo.cwiseMax(near_lo), hi = o.hi.cwiseMin(near_hi);
    if ((lo.array() <= hi.array()).all()) {
      b.Add(lo);
      b.Add(hi);
    }
  }
  Bounds points;
  for (const Eigen::Vector3f& q : pic.cloud) {
    const Eigen::Vector3d p = q.cast<double>();
    if ((p.array() >= near_lo.array()).all() && (p.array() <= near_hi.array()).all()) points.Add(p);
  }
  if (!pic.cloud.empty() && (points.lo.array() <= points.hi.array()).all()) {
    b.Add(points.lo);
    b.Add(points.hi);
  }
  b.lo -= Eigen::Vector3d::Constant(1.0);
  b.hi += Eigen::Vector3d::Constant(1.0);
  return b;
}

Picture Gather(const v1::PlanRequest& req, const v1::PlanResponse& resp,
               const PictureOptions& options) {
  Picture pic;
  pic.scene = options.title.empty() ? "plan" : options.title;
  v1::UnpackCloud(req.scene().obstacle_cloud().xyz(), &pic.cloud);
  const bool aquanav = req.options().aquanav_mode();
  pic.runs.push_back({Mode(aquanav), &resp, {}});
  if (options.compare != nullptr) pic.runs.push_back({Mode(!aquanav), options.compare, {}});
  Bounds& route = pic.route;
  for (Picture::Run& run : pic.runs) {
    for (const v1::TimedPose& t : run.response->trajectory()) {
      run.poses.push_back(v1::ToIsometry(t.pose()));
      route.Add(run.poses.back().translation());
    }
  }
  // The camera direction of each state: the first camera's optical axis (body x if none).
  if (resp.robot().cameras_size() > 0) {
    pic.camera = v1::ToIsometry(resp.robot().cameras(0).extrinsic()).linear();
  }
  route.Add(v1::ToEigen(req.start().position()));
  route.Add(v1::ToEigen(req.goal()));
  for (const v1::Obstacle& o : req.scene().obstacles()) pic.solids.push_back(ToSolid(o));
  pic.bounds = FitBounds(pic, resp);
  return pic;
}

std::string Number(double v, int decimals) {
  std::ostringstream os;
  os << std::fixed << std::setprecision(decimals) << v;
  return os.str();
}

// "AquaVis: CONVERGED, M 0.83 (25 of 30 states), length 12.41 m, clearance 0.612 m"
std::string Summary(const Picture::Run& run) {
  const v1::PlanResponse& r = *run.response;
  const v1::TrajectoryMetrics& m = r.metrics();
  std::string s = run.mode + ": " + v1::PlanResponse::Outcome_Name(r.outcome());
  if (r.trajectory_size() == 0) return s + " (no trajectory)";
  return s + ", M " + Number(m.m(), 2) + " (" + std::to_string(m.states_seeing()) + " of " +
         std::to_string(r.trajectory_size()) + " states), length " + Number(m.path_length(), 2) +
         " m, clearance " +
         (std::isfinite(m.min_segment_clearance()) ? Number(m.min_segment_clearance(), 3) + " m"
                                                   : std::string("none (no obstacle)"));
}

std::vector<std::string> Title(const Picture& pic, const std::string& what) {
  std::vector<std::string> t = {pic.scene + " — " + what};
  for (const Picture::Run& run : pic.runs) t.push_back(Summary(run));
  return t;
}

bool Sees(const v1::PlanResponse& r, std::size_t i) {
  return static_cast<int>(i) < r.metrics().states_size() &&
         r.metrics().states(static_cast<int>(i)).visible_objectives_size() > 0;
}

// One run's trajectory: each segment coloured by what its first state sees (the compared run
// dashed), a dot per state; #trajectory (the plan) or #trajectory-compare underneath.
void DrawRun(const Picture::Run& run, bool compare, Canvas* c) {
  c->out() << "<polyline id=\"trajectory" << (compare ? "-compare" : "")
           << "\" fill=\"none\" stroke=\"#333\" stroke-width=\"1\" points=\"";
  for (const auto& p : run.poses) {
    c->out() << c->X(p.translation()) << "," << c->Y(p.translation()) << " ";
  }
  c->out() << "\"/>\n";
  for (std::size_t i = 0; i + 1 < run.poses.size(); ++i) {
    const bool sees = Sees(*run.response, i);
    const Eigen::Vector3d a = run.poses[i].translation(), b = run.poses[i + 1].translation();
    c->out() << "<line class=\"segment " << (sees ? "seeing" : "blind")
             << (compare ? " compare" : "") << "\" x1=\"" << c->X(a) << "\" y1=\"" << c->Y(a)
             << "\" x2=\"" << c->X(b) << "\" y2=\"" << c->Y(b) << "\" stroke=\""
             << (sees ? kSeeing : kBlind) << "\" stroke-width=\"3\""
             << (compare ? " stroke-dasharray=\"7 4\"" : "") << "/>\n";
  }
  for (const auto& p : run.poses) {
    c->out() << "<circle class=\"state" << (compare ? " compare" : "") << "\" cx=\""
             << c->X(p.translation()) << "\" cy=\"" << c->Y(p.translation())
             << "\" r=\"2.5\" fill=\"#333\"/>\n";
  }
}

// The obstacles and map points (those in the band, at most kMaxPoints), the objectives, start
// and goal.
Drawn DrawScene(const Band& band, const Picture& pic, const v1::PlanRequest& req,
                const v1::PlanResponse& resp, Canvas* c) {
  Drawn drawn;
  c->out() << "<g id=\"obstacles\">\n";
  for (const Solid& s : pic.solids) DrawObstacle(s, band, c, &drawn);
  c->out() << "</g>\n<g id=\"cloud\">\n";
  std::vector<Eigen::Vector3d> in_band;
  for (const Eigen::Vector3f& q : pic.cloud) {
    if (q[band.depth] >= band.lo && q[band.depth] <= band.hi) in_band.push_back(q.cast<double>());
  }
  const std::size_t step = std::max<std::size_t>(1, in_band.size() / kMaxPoints);
  for (std::size_t i = 0; i < in_band.size(); i += step, ++drawn.points) {
    c->out() << "<circle class=\"point\" cx=\"" << c->X(in_band[i]) << "\" cy=\""
             << c->Y(in_band[i]) << "\" r=\"1\" fill=\"" << kPoint << "\"/>\n";
  }
  c->out() << "</g>\n<g id=\"objectives\">\n";
  for (const v1::Vector3& o : resp.objectives()) {
    const Eigen::Vector3d p = v1::ToEigen(o);
    c->out() << "<circle class=\"objective\" cx=\"" << c->X(p) << "\" cy=\"" << c->Y(p)
             << "\" r=\"6\" fill=\"" << kObjective << "\" stroke=\"black\"/>\n";
  }
  c->out() << "</g>\n";
  for (const auto& [p, cls] : {std::pair{v1::ToEigen(req.start().position()), "start"},
                               std::pair{v1::ToEigen(req.goal()), "goal"}}) {
    c->out() << "<rect class=\"" << cls << "\" x=\"" << c->X(p) - 5 << "\" y=\"" << c->Y(p) - 5
             << "\" width=\"10\" height=\"10\" fill=\"none\" stroke=\"black\" "
                "stroke-width=\"2\"/>\n";
  }
  return drawn;
}

// The legend: only what the view drew.
void Legend(const Picture& pic, const v1::PlanResponse& resp, const Band& band, const Drawn& drawn,
            plot::Figure* f) {
  using S = plot::Figure::Swatch;
  const Picture::Run& run = pic.runs.front();
  int seeing = 0, segments = 0;  // over every run drawn: the compared one has the colours too
  for (const Picture::Run& r : pic.runs) {
    for (std::size_t i = 0; i + 1 < r.poses.size(); ++i, ++segments) seeing += Sees(*r.response, i);
  }
  const std::string who = pic.runs.size() > 1 ? "" : run.mode + ": ";
  if (seeing > 0) f->Legend(S::kLine, kSeeing, who + "state sees an objective");
  if (seeing < segments) f->Legend(S::kLine, kBlind, who + "state sees none");
  if (pic.runs.size() > 1 && !pic.runs[1].poses.empty()) {
    f->Legend(S::kDashed, "#555", pic.runs[1].mode + " (dashed)");
  }
  if (!run.poses.empty()) f->Legend(S::kLine, "#999", "camera direction (0.6 m)");
  if (resp.objectives_size() > 0) f->Legend(S::kDot, kObjective, "objective");
  const std::string axis(1, "xyz"[band.depth]);
  const std::string within = "within path's " + axis + " ± " + Number(kBand, 1) + " m";
  if (drawn.filled > 0) f->Legend(S::kArea, kObstacle, "obstacle " + within);
  if (drawn.outlined > 0) f->Legend(S::kOutline, "#888", "obstacle beyond (outline)");
  if (drawn.points > 0) f->Legend(S::kDot, kPoint, "map points " + within);
  f->Legend(S::kSquare, "#000", "start, goal (squares)");
}

// One view: the scene, each run's trajectory, the plan's camera directions; axes in metres.
std::string DrawView(const View& v, const Picture& pic, const v1::PlanRequest& req,
                     const v1::PlanResponse& resp) {
  const char* names = "xyz";
  const Eigen::Vector3d span = pic.bounds.hi - pic.bounds.lo;
  const double scale = std::clamp(kTargetWidth / std::max(span[v.right], span[v.up]), 8.0, 60.0);
  plot::Figure f = plot::Figure::Map(
      Title(pic, std::string(v.name) + " view"),
      {pic.bounds.lo[v.right], pic.bounds.hi[v.right], std::string(1, names[v.right]) + " (m)"},
      {pic.bounds.lo[v.up], pic.bounds.hi[v.up], std::string(1, names[v.up]) + " (m)"}, scale);
  Canvas c(&f, v);
  const int depth = 3 - v.right - v.up;
  const Band band{depth, pic.route.lo[depth] - kBand, pic.route.hi[depth] + kBand};
  const Drawn drawn = DrawScene(band, pic, req, resp, &c);
  for (std::size_t k = pic.runs.size(); k-- > 0;) DrawRun(pic.runs[k], k > 0, &c);
  c.out() << "<g id=\"cameras\">\n";
  const Picture::Run& run = pic.runs.front();
  for (std::size_t i = 0; i < run.poses.size(); ++i) {
    const bool sees = Sees(resp, i);
    const Eigen::Vector3d p = run.poses[i].translation();
    const Eigen::Vector3d q = p + 0.6 * (run.poses[i].linear() * pic.camera).col(0);
    c.out() << "<line class=\"camera " << (sees ? "seeing" : "blind") << "\" x1=\"" << c.X(p)
            << "\" y1=\"" << c.Y(p) << "\" x2=\"" << c.X(q) << "\" y2=\"" << c.Y(q)
            << "\" stroke=\"" << (sees ? kSeeing : kBlind) << "\" stroke-width=\"1.2\"/>\n";
  }
  c.out() << "</g>\n";
  Legend(pic, resp, band, drawn, &f);
  const std::vector<double> ticks = plot::Ticks(0, std::max(span[v.right], span[v.up]), 6);
  f.ScaleBar(ticks.size() > 1 ? ticks[1] : 1.0);
  return f.Svg();
}

// Visible objectives per state (the paper's Fig. 7c and 7f): the plan as bars, the compared
// plan as a dashed step line.
std::string VisibilityChart(const Picture& pic) {
  int n = 1, most = 1;
  for (const Picture::Run& run : pic.runs) {
    n = std::max(n, run.response->metrics().states_size());
    for (const v1::StateMetrics& s : run.response->metrics().states()) {
      most = std::max(most, s.visible_objectives_size());
    }
  }
  plot::Figure f = plot::Figure::Chart(Title(pic, "visible objectives per state"),
                                       {-0.5, n - 0.5, "state (index along the trajectory)", true},
                                       {0, most + 0.5, "visible objectives", true},
                                       std::max(300.0, 18.0 * n), 200);
  const v1::PlanResponse& resp = *pic.runs.front().response;
  for (int i = 0; i < resp.metrics().states_size(); ++i) {
    const int k = resp.metrics().states(i).visible_objectives_size();
    f.plot() << "<rect class=\"bar\" data-state=\"" << i << "\" data-visible=\"" << k << "\" x=\""
             << f.X(i - 0.4) << "\" y=\"" << f.Y(k) << "\" width=\"" << f.X(0.4) - f.X(-0.4)
             << "\" height=\"" << f.Y(0) - f.Y(k) << "\" fill=\"" << (k > 0 ? kSeeing : kBlind)
             << "\"/>\n";
  }
  using S = plot::Figure::Swatch;
  f.Legend(S::kSquare, kSeeing, pic.runs.front().mode + ": sees an objective");
  f.Legend(S::kSquare, kBlind, pic.runs.front().mode + ": sees none (no bar)");
  if (pic.runs.size() > 1) {
    f.plot() << "<polyline class=\"compare\" fill=\"none\" stroke=\"#333\" stroke-width=\"2\" "
                "stroke-dasharray=\"6 3\" points=\"";
    const v1::TrajectoryMetrics& m = pic.runs[1].response->metrics();
    for (int i = 0; i < m.states_size(); ++i) {
      const int k = m.states(i).visible_objectives_size();
      f.plot() << f.X(i - 0.5) << "," << f.Y(k) << " " << f.X(i + 0.5) << "," << f.Y(k) << " ";
    }
    f.plot() << "\"/>\n";
    f.Legend(S::kDashed, "#333", pic.runs[1].mode);
  }
  return f.Svg();
}

}  // namespace

bool WriteSvg(const v1::PlanRequest& req, const v1::PlanResponse& resp, const std::string& dir,
              const PictureOptions& options, std::string* error) {
  ::mkdir(dir.c_str(), 0755);
  const Picture pic = Gather(req, resp, options);
  for (const View& v : {View{"top", 0, 1}, View{"side", 0, 2}}) {
    if (!Write(dir + "/" + v.name + ".svg", DrawView(v, pic, req, resp), error)) return false;
  }
  return Write(dir + "/visibility.svg", VisibilityChart(pic), error);
}

}  // namespace aquavis::cli
