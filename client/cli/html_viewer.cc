#include "html_viewer.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <vector>

#include "aquavis/plot/figure.h"
#include "aquavis/v1/eigen_conversions.h"

namespace aquavis::cli {
namespace {

using plot::Escape;  // text for HTML as for SVG

// A minimal JSON writer for the viewer's data: numbers rounded to the millimetre where they are
// coordinates, non-finite numbers as null (JSON has no infinity), strings escaped so that the
// text may sit inside a <script> element ("<" as \u003c).
class Json {
 public:
  Json& Num(double v, int decimals = 6) {
    if (!std::isfinite(v)) {
      os_ << "null";
    } else {
      std::ostringstream s;
      s << std::setprecision(decimals + 4)
        << std::round(v * std::pow(10, decimals)) / std::pow(10, decimals);
      os_ << s.str();
    }
    return *this;
  }
  Json& Str(const std::string& s) {
    os_ << '"';
    for (unsigned char c : s) {
      if (c == '"' || c == '\\') {
        os_ << '\\' << c;
      } else if (c < 0x20 || c == '<' || c == '>' || c == '&') {
        char buf[8];
        std::snprintf(buf, sizeof buf, "\\u%04x", c);
        os_ << buf;
      } else {
        os_ << c;
      }
    }
    os_ << '"';
    return *this;
  }
  Json& Raw(const std::string& s) {
    os_ << s;
    return *this;
  }
  Json& Key(const std::string& k) {
    Str(k);
    os_ << ':';
    return *this;
  }
  Json& Vec(const Eigen::Vector3d& v) {
    os_ << '[';
    Num(v.x(), 3).Raw(",").Num(v.y(), 3).Raw(",").Num(v.z(), 3);
    os_ << ']';
    return *this;
  }
  Json& Quat(const Eigen::Quaterniond& q) {
    os_ << '[';
    Num(q.w()).Raw(",").Num(q.x()).Raw(",").Num(q.y()).Raw(",").Num(q.z());
    os_ << ']';
    return *this;
  }
  std::string str() const { return os_.str(); }

 private:
  std::ostringstream os_;
};

std::string Mode(bool aquanav) { return aquanav ? "AquaNav" : "AquaVis"; }

// Every `step`-th point of a packed cloud so that at most kMaxViewerPoints remain.
void Cloud(const std::string& xyz, Json* j) {
  std::vector<Eigen::Vector3f> points;
  v1::UnpackCloud(xyz, &points);
  const std::size_t step =
      std::max<std::size_t>(1, (points.size() + kMaxViewerPoints - 1) / kMaxViewerPoints);
  j->Raw("[");
  for (std::size_t i = 0; i < points.size(); i += step) {
    if (i > 0) j->Raw(",");
    j->Num(points[i].x(), 3).Raw(",").Num(points[i].y(), 3).Raw(",").Num(points[i].z(), 3);
  }
  j->Raw("]");
}

void Obstacle(const v1::Obstacle& o, Json* j) {
  const Eigen::Isometry3d t = v1::ToIsometry(o.pose());
  j->Raw("{").Key("p").Vec(t.translation()).Raw(",").Key("q").Quat(Eigen::Quaterniond(t.linear()));
  switch (o.type()) {
    case v1::Obstacle::BOX:
      j->Raw(",").Key("type").Str("box").Raw(",").Key("size").Vec(v1::ToEigen(o.size()));
      break;
    case v1::Obstacle::SPHERE:
      j->Raw(",").Key("type").Str("sphere").Raw(",").Key("r").Num(o.radius());
      break;
    case v1::Obstacle::CYLINDER:
      j->Raw(",").Key("type").Str("cylinder").Raw(",").Key("r").Num(o.radius());
      j->Raw(",").Key("len").Num(o.length());
      break;
    case v1::Obstacle::MESH: {
      j->Raw(",").Key("type").Str("mesh").Raw(",").Key("v").Raw("[");
      for (int i = 0; i < o.vertices_size(); ++i) {
        j->Raw(i ? "," : "").Vec(v1::ToEigen(o.vertices(i)));
      }
      j->Raw("],").Key("t").Raw("[");
      for (int i = 0; i < o.triangles_size(); ++i) {
        j->Raw(i ? "," : "").Raw(std::to_string(o.triangles(i)));
      }
      j->Raw("]");
      break;
    }
    default:
      j->Raw(",").Key("type").Str("unknown");
  }
  j->Raw("}");
}

void Run(const std::string& mode, const v1::PlanResponse& r, Json* j) {
  const v1::TrajectoryMetrics& m = r.metrics();
  j->Raw("{").Key("mode").Str(mode).Raw(",").Key("outcome");
  j->Str(v1::PlanResponse::Outcome_Name(r.outcome())).Raw(",").Key("reason").Str(r.reason());
  j->Raw(",").Key("m").Num(m.m()).Raw(",").Key("states_seeing").Num(m.states_seeing());
  j->Raw(",").Key("length").Num(m.path_length()).Raw(",").Key("clearance");
  j->Num(r.trajectory_size() ? m.min_segment_clearance() : NAN).Raw(",").Key("time");
  j->Num(r.timings().total()).Raw(",").Key("iterations").Num(r.iterations());
  j->Raw(",").Key("initialization").Str(r.initialization()).Raw(",").Key("states").Raw("[");
  for (int i = 0; i < r.trajectory_size(); ++i) {
    const v1::TimedPose& t = r.trajectory(i);
    const int visible = i < m.states_size() ? m.states(i).visible_objectives_size() : 0;
    j->Raw(i ? ",{" : "{").Key("p").Vec(v1::ToEigen(t.pose().position())).Raw(",").Key("q");
    j->Quat(v1::ToEigen(t.pose().orientation())).Raw(",").Key("t").Num(t.time());
    j->Raw(",").Key("sees").Raw(visible > 0 ? "true" : "false").Raw(",").Key("visible");
    j->Num(visible)
        .Raw(",")
        .Key("clearance")
        .Num(i < m.states_size() ? m.states(i).clearance() : NAN);
    j->Raw("}");
  }
  j->Raw("]}");
}

std::string Data(const v1::PlanRequest& req, const v1::PlanResponse& resp,
                 const PictureOptions& options) {
  Json j;
  const bool aquanav = req.options().aquanav_mode();
  j.Raw("{").Key("title").Str(options.title.empty() ? "plan" : options.title);
  j.Raw(",").Key("start").Vec(v1::ToEigen(req.start().position()));
  j.Raw(",").Key("goal").Vec(v1::ToEigen(req.goal()));
  j.Raw(",").Key("body").Vec(v1::ToEigen(resp.robot().body_size()));
  j.Raw(",").Key("clearance_required").Num(resp.robot().clearance());
  j.Raw(",").Key("cameras").Raw("[");
  for (int i = 0; i < resp.robot().cameras_size(); ++i) {
    const v1::Camera& c = resp.robot().cameras(i);
    const Eigen::Isometry3d e = v1::ToIsometry(c.extrinsic());
    j.Raw(i ? ",{" : "{").Key("name").Str(c.name()).Raw(",").Key("p").Vec(e.translation());
    j.Raw(",").Key("q").Quat(Eigen::Quaterniond(e.linear())).Raw(",").Key("hfov").Num(c.hfov());
    j.Raw(",").Key("vfov").Num(c.vfov()).Raw(",").Key("max").Num(c.max_range()).Raw("}");
  }
  j.Raw("],").Key("objectives").Raw("[");
  for (int i = 0; i < resp.objectives_size(); ++i) {
    j.Raw(i ? "," : "").Vec(v1::ToEigen(resp.objectives(i)));
  }
  j.Raw("],").Key("obstacles").Raw("[");
  for (int i = 0; i < req.scene().obstacles_size(); ++i) {
    if (i) j.Raw(",");
    Obstacle(req.scene().obstacles(i), &j);
  }
  j.Raw("],").Key("cloud");
  Cloud(req.scene().obstacle_cloud().xyz(), &j);
  j.Raw(",").Key("features");
  Cloud(req.scene().has_feature_cloud() ? req.scene().feature_cloud().xyz() : std::string(), &j);
  j.Raw(",").Key("runs").Raw("[");
  Run(Mode(aquanav), resp, &j);
  if (options.compare != nullptr) {
    j.Raw(",");
    Run(Mode(!aquanav), *options.compare, &j);
  }
  j.Raw("]}");
  return j.str();
}

std::string Number(double v, int decimals) {
  if (!std::isfinite(v)) return "none";
  std::ostringstream os;
  os << std::fixed << std::setprecision(decimals) << v;
  return os.str();
}

// One plan's metrics as a table in the side panel.
std::string Metrics(const std::string& mode, const v1::PlanResponse& r, bool dashed) {
  const v1::TrajectoryMetrics& m = r.metrics();
  std::ostringstream o;
  o << "<table class=\"metrics\" data-mode=\"" << mode << "\"><caption>" << mode
    << (dashed ? " (dashed)" : "") << "</caption>"
    << "<tr><th>outcome</th><td class=\"outcome\">" << v1::PlanResponse::Outcome_Name(r.outcome())
    << "</td></tr><tr><th>M</th><td class=\"m\">" << Number(m.m(), 3) << " (" << m.states_seeing()
    << " of " << r.trajectory_size() << " states)</td></tr><tr><th>length</th><td>"
    << Number(m.path_length(), 2) << " m</td></tr><tr><th>clearance</th><td>"
    << (r.trajectory_size() ? Number(m.min_segment_clearance(), 3) + " m" : "—")
    << "</td></tr><tr><th>objectives</th><td>" << r.objectives_size()
    << "</td></tr><tr><th>start</th><td>" << Escape(r.initialization())
    << "</td></tr><tr><th>iterations</th><td>" << r.iterations()
    << "</td></tr><tr><th>planning</th><td>" << Number(r.timings().total() * 1e3, 0)
    << " ms</td></tr></table>\n";
  if (!r.reason().empty()) o << "<p class=\"reason\">" << Escape(r.reason()) << "</p>\n";
  return o.str();
}

constexpr char kStyle[] = R"css(
html, body { margin: 0; height: 100%; font: 13px sans-serif; color: #222; overflow: hidden; }
#view { position: absolute; left: 0; top: 0; width: calc(100% - 310px); height: 100%;
        cursor: grab; display: block; }
#panel { position: absolute; right: 0; top: 0; width: 310px; height: 100%; padding: 10px 14px;
         overflow-y: auto; border-left: 1px solid #ccc; background: #fafafa;
         box-sizing: border-box; }
h1 { font-size: 16px; margin: 4px 0 8px; }
table.metrics { border-collapse: collapse; margin: 6px 0 10px; width: 100%; }
table.metrics caption { text-align: left; font-weight: bold; padding-bottom: 2px; }
table.metrics th { text-align: left; font-weight: normal; color: #555; padding: 1px 8px 1px 0; }
.reason { color: #555; margin: -4px 0 10px; }
fieldset { border: 1px solid #ddd; margin: 8px 0; padding: 4px 8px; }
label { display: block; margin: 2px 0; }
pre { white-space: pre-wrap; margin: 4px 0; }
.swatch { display: inline-block; width: 18px; height: 4px; vertical-align: middle; margin-right: 6px; }
#errors { color: #d62728; }
)css";

}  // namespace

bool WriteHtml(const v1::PlanRequest& req, const v1::PlanResponse& resp, const std::string& path,
               const PictureOptions& options, std::string* error) {
  const std::string title = options.title.empty() ? "plan" : options.title;
  const bool aquanav = req.options().aquanav_mode();
  std::ostringstream o;
  o << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n<title>AquaVis: "
    << Escape(title) << "</title>\n<style>" << kStyle << "</style></head>\n<body>\n"
    << "<canvas id=\"view\"></canvas>\n<div id=\"panel\">\n<h1>" << Escape(title) << "</h1>\n"
    << Metrics(Mode(aquanav), resp, false);
  if (options.compare != nullptr) o << Metrics(Mode(!aquanav), *options.compare, true);
  o << "<fieldset><legend>show</legend>\n";
  for (const auto& [layer, label, checked] : {std::tuple{"obstacles", "obstacles", true},
                                              {"cloud", "clouds (subsampled)", true},
                                              {"objectives", "objectives", true},
                                              {"bodies", "body boxes", true},
                                              {"frusta", "every state's frusta", false},
                                              {"grid", "1 m grid", true},
                                              {"compare", "compared plan", true}}) {
    if (std::string(layer) == "compare" && options.compare == nullptr) continue;
    o << "<label><input type=\"checkbox\" data-layer=\"" << layer << "\""
      << (checked ? " checked" : "") << "> " << label << "</label>\n";
  }
  o << "<label>frustum depth <input id=\"frustum-depth\" type=\"range\" min=\"0.2\" max=\"6\" "
       "step=\"0.1\" value=\"1\"></label></fieldset>\n"
    << "<fieldset><legend>view</legend><button data-view=\"home\">home</button> "
       "<button data-view=\"top\">top</button> <button data-view=\"side\">side</button>"
       "<p>drag: orbit · shift- or right-drag: pan · wheel: zoom</p></fieldset>\n"
    << "<fieldset><legend>state (its body and frusta drawn bold)</legend><input id=\"state\" "
       "type=\"range\" min=\"0\" max=\"0\" "
       "value=\"0\" style=\"width:100%\"><pre id=\"state-info\"></pre></fieldset>\n"
    << "<fieldset><legend>legend</legend>"
       "<div><span class=\"swatch\" style=\"background:#2ca02c\"></span>state sees an "
       "objective</div><div><span class=\"swatch\" style=\"background:#d62728\"></span>state "
       "sees none</div><div><span class=\"swatch\" style=\"background:gold\"></span>objective"
       "</div><div><span class=\"swatch\" style=\"background:#777\"></span>obstacle points"
       "</div><div><span class=\"swatch\" style=\"background:#1f77b4\"></span>feature points"
       "</div></fieldset>\n<pre id=\"errors\"></pre>\n</div>\n"
    << "<script type=\"application/json\" id=\"plan-data\">" << Data(req, resp, options)
    << "</script>\n<script>" << kViewerJs << "</script>\n</body></html>\n";
  std::ofstream f(path);
  f << o.str();
  if (!f) {
    *error = path + ": cannot write";
    return false;
  }
  return true;
}

}  // namespace aquavis::cli
