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

// Obstacles as the outline of their bounding boxes in the view (circles for spheres and for
// cylinders seen along their axis).
void DrawObstacle(const v1::Obstacle& o, const View& v, Canvas* c) {
  const Eigen::Isometry3d t = v1::ToIsometry(o.pose());
  std::vector<Eigen::Vector3d> corners;
  Eigen::Vector3d half;
  switch (o.type()) {
    case v1::Obstacle::BOX:
      half = 0.5 * v1::ToEigen(o.size());
      break;
    case v1::Obstacle::SPHERE: {
      const Eigen::Vector3d p = t.translation();
      c->out() << "<circle class=\"obstacle\" cx=\"" << c->X(p) << "\" cy=\"" << c->Y(p)
               << "\" r=\"" << o.radius() * c->Scale() << "\" fill=\"#bbb\" stroke=\"#555\"/>\n";
      return;
    }
    case v1::Obstacle::CYLINDER: {
      const Eigen::Vector3d axis = t.linear().col(2);
      const int depth = 3 - v.right - v.up;
      if (std::abs(axis[depth]) > 0.99) {  // seen end-on
        const Eigen::Vector3d p = t.translation();
        c->out() << "<circle class=\"obstacle\" cx=\"" << c->X(p) << "\" cy=\"" << c->Y(p)
                 << "\" r=\"" << o.radius() * c->Scale() << "\" fill=\"#bbb\" stroke=\"#555\"/>\n";
        return;
      }
      half = Eigen::Vector3d(o.radius(), o.radius(), 0.5 * o.length());
      break;
    }
    case v1::Obstacle::MESH: {
      Bounds m;
      for (const v1::Vector3& p : o.vertices()) m.Add(t * v1::ToEigen(p));
      const Eigen::Vector3d lo = m.lo, hi = m.hi;
      c->out() << "<rect class=\"obstacle\" x=\"" << std::min(c->X(lo), c->X(hi)) << "\" y=\""
               << std::min(c->Y(lo), c->Y(hi)) << "\" width=\"" << std::abs(c->X(hi) - c->X(lo))
               << "\" height=\"" << std::abs(c->Y(hi) - c->Y(lo))
               << "\" fill=\"#bbb\" stroke=\"#555\"/>\n";
      return;
    }
    default:
      return;
  }
  std::ostringstream pts;
  // The eight corners' outline: draw the convex polygon of their projection.
  std::vector<std::pair<double, double>> p2;
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d corner(i & 1 ? half.x() : -half.x(), i & 2 ? half.y() : -half.y(),
                                 i & 4 ? half.z() : -half.z());
    const Eigen::Vector3d w = t * corner;
    p2.emplace_back(c->X(w), c->Y(w));
  }
  std::sort(p2.begin(), p2.end());
  auto cross = [](auto o, auto a, auto b) {
    return (a.first - o.first) * (b.second - o.second) -
           (a.second - o.second) * (b.first - o.first);
  };
  std::vector<std::pair<double, double>> hull;
  for (int pass = 0; pass < 2; ++pass) {  // monotone chain
    const std::size_t start = hull.size();
    for (const auto& q : p2) {
      while (hull.size() >= start + 2 && cross(hull[hull.size() - 2], hull.back(), q) <= 0) {
        hull.pop_back();
      }
      hull.push_back(q);
    }
    hull.pop_back();
    std::reverse(p2.begin(), p2.end());
  }
  for (const auto& q : hull) pts << q.first << "," << q.second << " ";
  c->out() << "<polygon class=\"obstacle\" points=\"" << pts.str()
           << "\" fill=\"#bbb\" stroke=\"#555\"/>\n";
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
  Bounds bounds;
  std::string scene;
};

std::string Mode(bool aquanav) { return aquanav ? "AquaNav" : "AquaVis"; }

// An obstacle's extent: the corners of its box (a cylinder's bounding box), a sphere's centre
// plus or minus its radius, a mesh's vertices.
void AddObstacle(const v1::Obstacle& o, Bounds* b) {
  const Eigen::Isometry3d t = v1::ToIsometry(o.pose());
  Eigen::Vector3d half;
  switch (o.type()) {
    case v1::Obstacle::BOX:
      half = 0.5 * v1::ToEigen(o.size());
      break;
    case v1::Obstacle::CYLINDER:
      half = Eigen::Vector3d(o.radius(), o.radius(), 0.5 * o.length());
      break;
    case v1::Obstacle::SPHERE:
      b->Add(t.translation() + Eigen::Vector3d::Constant(o.radius()));
      b->Add(t.translation() - Eigen::Vector3d::Constant(o.radius()));
      return;
    case v1::Obstacle::MESH:
      for (const v1::Vector3& v : o.vertices()) b->Add(t * v1::ToEigen(v));
      return;
    default:
      return;
  }
  for (int i = 0; i < 8; ++i) {
    b->Add(t * Eigen::Vector3d(i & 1 ? half.x() : -half.x(), i & 2 ? half.y() : -half.y(),
                               i & 4 ? half.z() : -half.z()));
  }
}

Picture Gather(const v1::PlanRequest& req, const v1::PlanResponse& resp,
               const PictureOptions& options) {
  Picture pic;
  pic.scene = options.title.empty() ? "plan" : options.title;
  v1::UnpackCloud(req.scene().obstacle_cloud().xyz(), &pic.cloud);
  const bool aquanav = req.options().aquanav_mode();
  pic.runs.push_back({Mode(aquanav), &resp, {}});
  if (options.compare != nullptr) pic.runs.push_back({Mode(!aquanav), options.compare, {}});
  Bounds& b = pic.bounds;
  for (Picture::Run& run : pic.runs) {
    for (const v1::TimedPose& t : run.response->trajectory()) {
      run.poses.push_back(v1::ToIsometry(t.pose()));
      b.Add(run.poses.back().translation());
    }
  }
  // The camera direction of each state: the first camera's optical axis (body x if none).
  if (resp.robot().cameras_size() > 0) {
    pic.camera = v1::ToIsometry(resp.robot().cameras(0).extrinsic()).linear();
  }
  b.Add(v1::ToEigen(req.start().position()));
  b.Add(v1::ToEigen(req.goal()));
  for (const v1::Vector3& o : resp.objectives()) b.Add(v1::ToEigen(o));
  for (const v1::Obstacle& o : req.scene().obstacles()) AddObstacle(o, &b);
  b.lo -= Eigen::Vector3d::Constant(1.0);
  b.hi += Eigen::Vector3d::Constant(1.0);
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

void DrawScene(const View& v, const Picture& pic, const v1::PlanRequest& req,
               const v1::PlanResponse& resp, Canvas* c) {
  c->out() << "<g id=\"obstacles\">\n";
  for (const v1::Obstacle& o : req.scene().obstacles()) DrawObstacle(o, v, c);
  c->out() << "</g>\n<g id=\"cloud\">\n";
  const std::size_t step = std::max<std::size_t>(1, pic.cloud.size() / kMaxPoints);
  for (std::size_t i = 0; i < pic.cloud.size(); i += step) {
    const Eigen::Vector3d p = pic.cloud[i].cast<double>();
    c->out() << "<circle class=\"point\" cx=\"" << c->X(p) << "\" cy=\"" << c->Y(p)
             << "\" r=\"1\" fill=\"" << kPoint << "\"/>\n";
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
  DrawScene(v, pic, req, resp, &c);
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
  using S = plot::Figure::Swatch;
  f.Legend(S::kLine, kSeeing, run.mode + ": state sees an objective");
  f.Legend(S::kLine, kBlind, run.mode + ": state sees none");
  if (pic.runs.size() > 1) f.Legend(S::kDashed, "#555", pic.runs[1].mode + " (dashed)");
  f.Legend(S::kLine, "#999", "camera direction (0.6 m)");
  f.Legend(S::kDot, kObjective, "objective");
  f.Legend(S::kArea, kObstacle, "obstacle");
  f.Legend(S::kDot, kPoint, "obstacle points");
  f.Legend(S::kSquare, "#000", "start, goal (squares)");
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
