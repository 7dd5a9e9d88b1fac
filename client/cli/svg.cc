#include "svg.h"

#include <sys/stat.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <vector>

#include "aquavis/v1/eigen_conversions.h"

namespace aquavis::cli {
namespace {

constexpr double kScale = 40.0;   // pixels per metre
constexpr double kMargin = 30.0;  // pixels
constexpr std::size_t kMaxPoints = 4000;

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

class Canvas {
 public:
  Canvas(const View& v, const Bounds& b) : v_(v), b_(b) {
    w_ = (b.hi[v.right] - b.lo[v.right]) * kScale + 2 * kMargin;
    h_ = (b.hi[v.up] - b.lo[v.up]) * kScale + 2 * kMargin;
  }
  double X(const Eigen::Vector3d& p) const {
    return kMargin + (p[v_.right] - b_.lo[v_.right]) * kScale;
  }
  double Y(const Eigen::Vector3d& p) const {
    return h_ - kMargin - (p[v_.up] - b_.lo[v_.up]) * kScale;
  }
  std::ostringstream& out() { return os_; }
  std::string Finish(const std::string& title) const {
    std::ostringstream s;
    s << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << w_ << "\" height=\"" << h_
      << "\" viewBox=\"0 0 " << w_ << " " << h_ << "\">\n<title>" << title << "</title>\n"
      << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
      << os_.str() << "</svg>\n";
    return s.str();
  }

 private:
  View v_;
  Bounds b_;
  double w_ = 0, h_ = 0;
  std::ostringstream os_;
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
               << "\" r=\"" << o.radius() * kScale << "\" fill=\"#999\" stroke=\"#555\"/>\n";
      return;
    }
    case v1::Obstacle::CYLINDER: {
      const Eigen::Vector3d axis = t.linear().col(2);
      const int depth = 3 - v.right - v.up;
      if (std::abs(axis[depth]) > 0.99) {  // seen end-on
        const Eigen::Vector3d p = t.translation();
        c->out() << "<circle class=\"obstacle\" cx=\"" << c->X(p) << "\" cy=\"" << c->Y(p)
                 << "\" r=\"" << o.radius() * kScale << "\" fill=\"#999\" stroke=\"#555\"/>\n";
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

// What the pictures show, gathered once from the request and the response.
struct Picture {
  std::vector<Eigen::Vector3f> cloud;
  std::vector<Eigen::Isometry3d> poses;
  Eigen::Matrix3d camera = Eigen::Matrix3d::Identity();  // the first camera's axes in the body
  Bounds bounds;
};

Picture Gather(const v1::PlanRequest& req, const v1::PlanResponse& resp) {
  Picture pic;
  v1::UnpackCloud(req.scene().obstacle_cloud().xyz(), &pic.cloud);
  for (const v1::TimedPose& t : resp.trajectory()) pic.poses.push_back(v1::ToIsometry(t.pose()));
  // The camera direction of each state: the first camera's optical axis (body x if none).
  if (resp.robot().cameras_size() > 0) {
    pic.camera = v1::ToIsometry(resp.robot().cameras(0).extrinsic()).linear();
  }
  Bounds& b = pic.bounds;
  b.Add(v1::ToEigen(req.start().position()));
  b.Add(v1::ToEigen(req.goal()));
  for (const auto& p : pic.poses) b.Add(p.translation());
  for (const v1::Vector3& o : resp.objectives()) b.Add(v1::ToEigen(o));
  for (const v1::Obstacle& o : req.scene().obstacles()) {
    const Eigen::Vector3d c = v1::ToEigen(o.pose().position());
    const double r = std::max({o.radius(), 0.5 * o.length(), 0.5 * v1::ToEigen(o.size()).norm()});
    b.Add(c + Eigen::Vector3d::Constant(r));
    b.Add(c - Eigen::Vector3d::Constant(r));
  }
  b.lo -= Eigen::Vector3d::Constant(1.0);
  b.hi += Eigen::Vector3d::Constant(1.0);
  return pic;
}

// One view: obstacles, cloud points, objectives, camera directions, the trajectory.
std::string DrawView(const View& v, const Picture& pic, const v1::PlanRequest& req,
                     const v1::PlanResponse& resp) {
  Canvas c(v, pic.bounds);
  c.out() << "<g id=\"obstacles\">\n";
  for (const v1::Obstacle& o : req.scene().obstacles()) DrawObstacle(o, v, &c);
  c.out() << "</g>\n<g id=\"cloud\">\n";
  const std::size_t step = std::max<std::size_t>(1, pic.cloud.size() / kMaxPoints);
  for (std::size_t i = 0; i < pic.cloud.size(); i += step) {
    const Eigen::Vector3d p = pic.cloud[i].cast<double>();
    c.out() << "<circle class=\"point\" cx=\"" << c.X(p) << "\" cy=\"" << c.Y(p)
            << "\" r=\"1\" fill=\"#777\"/>\n";
  }
  c.out() << "</g>\n<g id=\"objectives\">\n";
  for (const v1::Vector3& o : resp.objectives()) {
    const Eigen::Vector3d p = v1::ToEigen(o);
    c.out() << "<circle class=\"objective\" cx=\"" << c.X(p) << "\" cy=\"" << c.Y(p)
            << "\" r=\"6\" fill=\"gold\" stroke=\"black\"/>\n";
  }
  c.out() << "</g>\n<g id=\"cameras\">\n";
  for (std::size_t i = 0; i < pic.poses.size(); ++i) {
    const bool sees = static_cast<int>(i) < resp.metrics().states_size() &&
                      resp.metrics().states(static_cast<int>(i)).visible_objectives_size() > 0;
    const Eigen::Vector3d p = pic.poses[i].translation();
    const Eigen::Vector3d q = p + 0.6 * (pic.poses[i].linear() * pic.camera).col(0);
    c.out() << "<line class=\"camera " << (sees ? "seeing" : "blind") << "\" x1=\"" << c.X(p)
            << "\" y1=\"" << c.Y(p) << "\" x2=\"" << c.X(q) << "\" y2=\"" << c.Y(q)
            << "\" stroke=\"" << (sees ? "green" : "red") << "\" stroke-width=\"2\"/>\n";
  }
  c.out() << "</g>\n<polyline id=\"trajectory\" fill=\"none\" stroke=\"blue\" stroke-width=\"2\" "
             "points=\"";
  for (const auto& p : pic.poses)
    c.out() << c.X(p.translation()) << "," << c.Y(p.translation()) << " ";
  c.out() << "\"/>\n";
  return c.Finish(std::string(v.name) + " view: " + v1::PlanResponse::Outcome_Name(resp.outcome()) +
                  ", M " + std::to_string(resp.metrics().m()));
}

// Visible objectives per state (the paper's Fig. 7c and 7f).
std::string VisibilityChart(const v1::PlanResponse& resp) {
  const int n = resp.metrics().states_size();
  int most = 1;
  for (const v1::StateMetrics& s : resp.metrics().states())
    most = std::max(most, s.visible_objectives_size());
  const double bw = 16, ch = 160, w = kMargin * 2 + bw * std::max(n, 1), h = ch + 2 * kMargin;
  std::ostringstream s;
  s << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << w << "\" height=\"" << h
    << "\">\n<title>visible objectives per state</title>\n"
    << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  for (int i = 0; i < n; ++i) {
    const int k = resp.metrics().states(i).visible_objectives_size();
    const double bh = ch * k / most;
    s << "<rect class=\"bar\" data-state=\"" << i << "\" data-visible=\"" << k << "\" x=\""
      << kMargin + bw * i << "\" y=\"" << kMargin + ch - bh << "\" width=\"" << bw - 2
      << "\" height=\"" << bh << "\" fill=\"" << (k > 0 ? "green" : "red") << "\"/>\n";
  }
  s << "<line x1=\"" << kMargin << "\" y1=\"" << kMargin + ch << "\" x2=\"" << w - kMargin
    << "\" y2=\"" << kMargin + ch << "\" stroke=\"black\"/>\n</svg>\n";
  return s.str();
}

}  // namespace

bool WriteSvg(const v1::PlanRequest& req, const v1::PlanResponse& resp, const std::string& dir,
              std::string* error) {
  ::mkdir(dir.c_str(), 0755);
  const Picture pic = Gather(req, resp);
  for (const View& v : {View{"top", 0, 1}, View{"side", 0, 2}}) {
    if (!Write(dir + "/" + v.name + ".svg", DrawView(v, pic, req, resp), error)) return false;
  }
  return Write(dir + "/visibility.svg", VisibilityChart(resp), error);
}

}  // namespace aquavis::cli
