// The `aquavis` CLI against a real server: every subcommand, JSON and flag inputs with PCD and
// PLY clouds, JSON, CSV and SVG outputs, and its error lines and exit codes.
#include <google/protobuf/util/json_util.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <fstream>
#include <regex>
#include <sstream>

#include "aquavis/convert/convert.h"
#include "aquavis/planner/robot_model.h"
#include "aquavis/scenes/builtin_scenes.h"
#include "aquavis/v1/planner_service.pb.h"
#include "server_process.h"

namespace aquavis::testing {
namespace {

namespace v1 = aquavis::v1;

struct CliRun {
  int code = -1;
  std::string out;  // stdout and stderr
};

CliRun Cli(const std::string& args) {
  CliRun r;
  FILE* p = ::popen((std::string(AQUAVIS_CLI_BINARY) + " " + args + " 2>&1").c_str(), "r");
  if (p == nullptr) return r;
  char buf[4096];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) r.out.append(buf, n);
  const int st = ::pclose(p);
  r.code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

std::string Read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The CLI links no planner, so its --robot choices are written out (client/cli/main.cc): they
// must be the planner's presets, as the completion offers them.
TEST(CliCompletionTest, TheRobotFlagCompletesThePlannersPresets) {
  const CliRun r = Cli("--list-flags");  // the top table; the commands' flags are in completion
  const CliRun bash = Cli("completion bash");
  ASSERT_EQ(bash.code, 0) << bash.out;
  std::string presets;
  for (const std::string& n : RobotPresetNames()) presets += (presets.empty() ? "" : " ") + n;
  EXPECT_NE(bash.out.find("--robot) words=\"" + presets + "\""), std::string::npos)
      << "the completion's --robot choices are not '" << presets << "':\n"
      << bash.out << r.out;
}

class CliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    char tmpl[] = "/tmp/aquavis-cli-XXXXXX";
    dir_ = ::mkdtemp(tmpl);
    std::string json;
    google::protobuf::util::MessageToJsonString(convert::ToPlanRequest(PillarsScene()), &json);
    std::ofstream(dir_ + "/pillars.json") << json;
  }
  void TearDown() override { std::system(("rm -rf " + dir_).c_str()); }
  std::string Conn() const { return "--server " + server_.address() + " --deadline 120"; }

  ServerProcess server_{{"--workers", "1"}};
  std::string dir_;
};

// An SVG as elements: tag name and attributes (enough of XML for the files the CLI writes).
struct Element {
  std::string tag;
  std::map<std::string, std::string> attr;
  std::string text;  // the character data right after the start tag
  bool Has(const std::string& cls) const {
    const auto it = attr.find("class");
    if (it == attr.end()) return false;
    std::istringstream words(it->second);
    for (std::string w; words >> w;) {
      if (w == cls) return true;
    }
    return false;
  }
};
std::vector<Element> ParseSvg(const std::string& text) {
  std::vector<Element> out;
  const std::regex tag(R"re(<([a-zA-Z]+)((?:\s+[a-zA-Z0-9:_-]+="[^"]*")*)\s*/?>([^<]*))re");
  const std::regex attr(R"re(([a-zA-Z0-9:_-]+)="([^"]*)")re");
  for (std::sregex_iterator it(text.begin(), text.end(), tag), end; it != end; ++it) {
    Element e;
    e.tag = (*it)[1];
    e.text = (*it)[3];
    const std::string attrs = (*it)[2];
    for (std::sregex_iterator a(attrs.begin(), attrs.end(), attr); a != end; ++a) {
      e.attr[(*a)[1]] = (*a)[2];
    }
    out.push_back(std::move(e));
  }
  return out;
}
// Elements with this tag and, unless empty, this word in their class attribute.
int Count(const std::vector<Element>& els, const std::string& tag, const std::string& cls) {
  int n = 0;
  for (const Element& e : els) {
    if (e.tag != tag) continue;
    if (!cls.empty()) {
      const auto it = e.attr.find("class");
      if (it == e.attr.end()) continue;
      std::istringstream words(it->second);
      std::string w;
      bool hit = false;
      while (words >> w) hit = hit || w == cls;
      if (!hit) continue;
    }
    ++n;
  }
  return n;
}

TEST_F(CliTest, PlanWritesJsonCsvAndPictures) {
  const CliRun r = Cli("plan " + Conn() + " --request " + dir_ + "/pillars.json --out " + dir_ +
                       "/plan.json --csv " + dir_ + "/plan.csv --svg " + dir_ + "/svg");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("CONVERGED"), std::string::npos) << r.out;
  v1::PlanResponse resp;
  ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(Read(dir_ + "/plan.json"), &resp).ok());
  EXPECT_EQ(resp.outcome(), v1::PlanResponse::CONVERGED);
  ASSERT_EQ(resp.trajectory_size(), 30);
  // CSV: a header and one row per waypoint, the last at the goal.
  std::istringstream csv(Read(dir_ + "/plan.csv"));
  std::string line, last;
  int rows = 0;
  std::getline(csv, line);
  EXPECT_EQ(line, "index,time,x,y,z,roll");
  while (std::getline(csv, line)) ++rows, last = line;
  EXPECT_EQ(rows, 30);
  EXPECT_EQ(last.rfind("29,", 0), 0u) << last;
  // Pictures: the elements are there, one camera line per state, coloured by what it sees.
  int seeing_total = 0;
  for (const char* view : {"top", "side"}) {
    const auto els = ParseSvg(Read(dir_ + "/svg/" + view + ".svg"));
    ASSERT_FALSE(els.empty()) << view;
    EXPECT_EQ(els.front().tag, "svg");
    EXPECT_EQ(Count(els, "polyline", ""), 1) << view;
    EXPECT_EQ(Count(els, "line", "camera"), 30) << view;
    EXPECT_EQ(Count(els, "circle", "objective"), resp.objectives_size()) << view;
    EXPECT_GE(Count(els, "circle", "obstacle") + Count(els, "polygon", "obstacle"), 3) << view;
    seeing_total = 0;
    for (const Element& e : els)
      seeing_total += e.tag == "line" && e.Has("camera") && e.Has("seeing");
  }
  EXPECT_EQ(seeing_total, resp.metrics().states_seeing());
  const auto bars = ParseSvg(Read(dir_ + "/svg/visibility.svg"));
  EXPECT_EQ(Count(bars, "rect", "bar"), 30);
  int visible = 0;
  for (const Element& e : bars) {
    if (e.attr.count("class") && e.attr.at("class") == "bar") {
      visible += std::stoi(e.attr.at("data-visible")) > 0;
    }
  }
  EXPECT_EQ(visible, resp.metrics().states_seeing());
}

// The pixel -> data map of an axis, read back from two of its tick labels (value and position).
struct AxisMap {
  double a = 0, b = 0;  // value = a + b * pixel
  double operator()(double pixel) const { return a + b * pixel; }
};
AxisMap ReadAxis(const std::vector<Element>& els, const std::string& axis) {
  std::vector<std::pair<double, double>> ticks;  // (pixel, value)
  for (const Element& e : els) {
    if (e.tag != "text" || !e.Has("tick") || !e.Has(axis)) continue;
    EXPECT_NEAR(std::stod(e.text), std::stod(e.attr.at("data-value")), 1e-9) << e.text;
    ticks.emplace_back(std::stod(e.attr.at(axis == "x" ? "x" : "y")), std::stod(e.text));
  }
  AxisMap m;
  if (ticks.size() < 2) {
    ADD_FAILURE() << "fewer than 2 ticks on " << axis;
    return m;
  }
  const auto& [p0, v0] = ticks.front();
  const auto& [p1, v1] = ticks.back();
  m.b = (v1 - v0) / (p1 - p0);
  m.a = v0 - m.b * p0;
  if (axis == "y") m.a += m.b * 4;  // the y labels sit 4 px below their tick (baseline)
  return m;
}

std::string TextOf(const std::vector<Element>& els, const std::string& a, const std::string& b) {
  std::string out;
  for (const Element& e : els) {
    if (e.tag == "text" && e.Has(a) && (b.empty() || e.Has(b))) out += e.text + "\n";
  }
  return out;
}

TEST_F(CliTest, PicturesHaveAxesInMetresALegendATitleAndTheComparedPlan) {
  const CliRun r = Cli("plan " + Conn() + " --request " + dir_ + "/pillars.json --out " + dir_ +
                       "/plan.json --svg " + dir_ + "/svg --compare");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("compare, AquaNav: CONVERGED"), std::string::npos) << r.out;
  v1::PlanResponse resp;
  ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(Read(dir_ + "/plan.json"), &resp).ok());
  const std::map<std::string, std::string> up = {{"top", "y (m)"}, {"side", "z (m)"}};
  for (const auto& [view, up_label] : up) {
    SCOPED_TRACE(view);
    const auto els = ParseSvg(Read(dir_ + "/svg/" + view + ".svg"));
    EXPECT_EQ(TextOf(els, "axis-label", "x"), "x (m)\n");
    EXPECT_EQ(TextOf(els, "axis-label", "y"), up_label + "\n");
    const std::string title = TextOf(els, "title", "");
    EXPECT_EQ(title.rfind("pillars — " + view + " view\nAquaVis: CONVERGED, M ", 0), 0U) << title;
    EXPECT_NE(title.find("length " + std::to_string(resp.metrics().path_length()).substr(0, 4)),
              std::string::npos)
        << title;
    EXPECT_NE(title.find("\nAquaNav: CONVERGED, M 0.00"), std::string::npos) << title;
    EXPECT_NE(title.find("clearance 0."), std::string::npos) << title;
    // The ticks say metres: the trajectory's pixels, read back through them, are its positions.
    const AxisMap x = ReadAxis(els, "x"), y = ReadAxis(els, "y");
    const int up_axis = view == "top" ? 1 : 2;
    for (const Element& e : els) {
      if (e.tag != "polyline" || e.attr.count("id") == 0 || e.attr.at("id") != "trajectory") {
        continue;
      }
      std::istringstream pts(e.attr.at("points"));
      int i = 0;
      for (std::string xy; pts >> xy; ++i) {
        ASSERT_LT(i, resp.trajectory_size());
        const double px = std::stod(xy.substr(0, xy.find(','))),
                     py = std::stod(xy.substr(xy.find(',') + 1));
        const v1::Vector3& p = resp.trajectory(i).pose().position();
        EXPECT_NEAR(x(px), p.x(), 0.01) << i;
        EXPECT_NEAR(y(py), up_axis == 1 ? p.y() : p.z(), 0.01) << i;
      }
      EXPECT_EQ(i, resp.trajectory_size());
    }
    int legend = 0, compare = 0, seeing = 0, scale = 0;
    for (const Element& e : els) {
      legend += e.tag == "g" && e.Has("legend-entry");
      compare +=
          e.tag == "polyline" && e.attr.count("id") && e.attr.at("id") == "trajectory-compare";
      seeing += e.tag == "line" && e.Has("segment") && e.Has("seeing") && !e.Has("compare");
      scale += e.tag == "g" && e.Has("scale-bar");
    }
    EXPECT_GE(legend, 7);
    EXPECT_EQ(compare, 1);
    EXPECT_EQ(scale, 1);
    EXPECT_GT(seeing, 0);
  }
  const auto chart = ParseSvg(Read(dir_ + "/svg/visibility.svg"));
  EXPECT_EQ(TextOf(chart, "axis-label", "y"), "visible objectives\n");
  EXPECT_EQ(TextOf(chart, "axis-label", "x"), "state (index along the trajectory)\n");
  for (const Element& e : chart) {  // counts: whole-number ticks only
    if (e.tag == "text" && e.Has("tick")) {
      EXPECT_EQ(e.text.find('.'), std::string::npos) << e.text;
    }
  }
  // Every picture renders (rsvg-convert, librsvg) to a PNG.
  for (const char* pic : {"top", "side", "visibility"}) {
    const std::string png = dir_ + "/" + pic + ".png";
    ASSERT_EQ(std::system(("rsvg-convert -o " + png + " " + dir_ + "/svg/" + pic + ".svg").c_str()),
              0)
        << pic;
    EXPECT_EQ(Read(png).substr(1, 3), "PNG") << pic;
  }
}

// A polygon's "points" attribute as pixels.
std::vector<std::pair<double, double>> Points(const Element& e) {
  std::vector<std::pair<double, double>> out;
  std::istringstream pts(e.attr.at("points"));
  for (std::string xy; pts >> xy;) {
    out.emplace_back(std::stod(xy.substr(0, xy.find(','))), std::stod(xy.substr(xy.find(',') + 1)));
  }
  return out;
}
bool Inside(const std::vector<std::pair<double, double>>& poly, double x, double y) {
  bool in = false;
  for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const auto& [xi, yi] = poly[i];
    const auto& [xj, yj] = poly[j];
    if ((yi > y) != (yj > y) && x < (xj - xi) * (y - yi) / (yj - yi) + xi) in = !in;
  }
  return in;
}
std::string Labels(const std::vector<Element>& els) {
  std::string out;
  for (const Element& e : els) {
    if (e.tag == "g" && e.Has("legend-entry")) out += e.attr.at("data-label") + "\n";
  }
  return out;
}
// The centre of the first element of this tag and class, in pixels.
std::pair<double, double> Centre(const std::vector<Element>& els, const std::string& cls) {
  for (const Element& e : els) {
    if (e.tag == "rect" && e.Has(cls)) {
      return {std::stod(e.attr.at("x")) + 5, std::stod(e.attr.at("y")) + 5};
    }
  }
  ADD_FAILURE() << "no ." << cls;
  return {0, 0};
}

// wall_gap: a seabed 1 m under the route and a wall across it with one gap. In the top view the
// seabed is a dashed outline (below the route's heights), the wall filled, and neither start nor
// goal lies inside a filled obstacle; the side view fits the wall's top (4 m); the legend lists
// only what is drawn (no map points: the scene has none). Its cloud form draws map points only
// at the route's heights: none on the seabed under the start.
TEST_F(CliTest, PicturesDrawObstaclesByDepthAndListOnlyWhatIsDrawn) {
  for (const char* name : {"wall_gap", "wall_gap.cloud"}) {
    SCOPED_TRACE(name);
    const bool cloud = std::string(name) == "wall_gap.cloud";
    std::string json;
    google::protobuf::util::MessageToJsonString(convert::ToPlanRequest(*MakeBuiltinScene(name)),
                                                &json);
    std::ofstream(dir_ + "/scene.json") << json;
    const std::string svg = dir_ + "/" + name;
    const CliRun r = Cli("plan " + Conn() + " --request " + dir_ + "/scene.json --out " + dir_ +
                         "/plan.json --svg " + svg);
    ASSERT_EQ(r.code, 0) << r.out;
    const auto top = ParseSvg(Read(svg + "/top.svg")), side = ParseSvg(Read(svg + "/side.svg"));
    const std::string top_legend = Labels(top);
    EXPECT_EQ(top_legend.find("map points") != std::string::npos, cloud) << top_legend;
    if (!cloud) {
      EXPECT_NE(top_legend.find("obstacle within path's z ± 0.5 m\nobstacle beyond (outline)"),
                std::string::npos)
          << top_legend;
      EXPECT_GE(Count(top, "polygon", "outside"), 1);  // the seabed
      EXPECT_GE(Count(top, "polygon", "obstacle") - Count(top, "polygon", "outside"), 2);
      for (const char* end : {"start", "goal"}) {
        const auto [x, y] = Centre(top, end);
        for (const Element& e : top) {
          if (e.tag == "polygon" && e.Has("obstacle") && !e.Has("outside")) {
            EXPECT_FALSE(Inside(Points(e), x, y)) << end << " inside " << e.attr.at("points");
          }
        }
      }
      EXPECT_NE(Labels(side).find("obstacle within path's y ± 0.5 m"), std::string::npos);
    } else {
      const auto [x, y] = Centre(top, "start");
      int near_start = 0, points = 0;
      for (const Element& e : top) {
        if (e.tag != "circle" || !e.Has("point")) continue;
        ++points;
        near_start +=
            std::hypot(std::stod(e.attr.at("cx")) - x, std::stod(e.attr.at("cy")) - y) < 20;
      }
      EXPECT_GT(points, 100);
      EXPECT_EQ(near_start, 0);
    }
    // The side view shows the wall up to its top, 4 m up.
    double top_z = -1e9;
    const AxisMap z = ReadAxis(side, "y");
    for (const Element& e : side) {
      if (e.tag == "rect" && e.Has("plot-area")) top_z = z(std::stod(e.attr.at("y")));
    }
    EXPECT_GE(top_z, 4.0);
  }
}

TEST_F(CliTest, PlanFromFlagsWithPcdAndPlyClouds) {
  // Two feature patches as PCD (ASCII) and a few obstacle points as PLY.
  {
    std::ofstream pcd(dir_ + "/features.pcd");
    pcd << "VERSION .7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 40\nHEIGHT 1\n"
           "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS 40\nDATA ascii\n";
    for (int i = 0; i < 40; ++i)
      pcd << 5 + 0.02 * (i % 10) << " " << 2.0 << " " << 0.02 * (i / 10) << "\n";
    std::ofstream ply(dir_ + "/obstacles.ply");
    ply << "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
           "property float z\nend_header\n5 2.3 0\n5.1 2.3 0\n5.2 2.3 0\n";
  }
  const CliRun r = Cli("plan " + Conn() + " --start 0,0,0 --goal 10,0,0 --features " + dir_ +
                       "/features.pcd --obstacles " + dir_ + "/obstacles.ply --robot aqua2_dual " +
                       "--states 20 --out " + dir_ + "/p.json");
  ASSERT_EQ(r.code, 0) << r.out;
  v1::PlanResponse resp;
  ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(Read(dir_ + "/p.json"), &resp).ok());
  EXPECT_EQ(resp.trajectory_size(), 20);
  EXPECT_EQ(resp.extracted_size(), 1);  // the 40 features are one cluster
  EXPECT_EQ(resp.robot().cameras_size(), 2);
  // AquaNav mode from the same flags.
  const CliRun nav = Cli("plan " + Conn() + " --start 0,0,0 --goal 10,0,0 --aquanav");
  EXPECT_EQ(nav.code, 0) << nav.out;
}

// A seabed 1 m below the route and one stray point 0.3 m from the goal, as a PLY map: the plan
// goes through and the summary says the point was dropped; with --raw-map the goal is refused,
// naming the point.
TEST_F(CliTest, AStrayPointByTheGoalIsDroppedAndSaidSo) {
  std::size_t n = 0;
  std::ostringstream body;
  for (int i = 0; i <= 120; ++i) {
    for (int j = 0; j <= 60; ++j, ++n) body << -2 + 0.1 * i << " " << -3 + 0.1 * j << " -1\n";
  }
  const std::size_t stray = n++;
  body << "10 0.3 0.05\n";
  std::ofstream(dir_ + "/map.ply") << "ply\nformat ascii 1.0\nelement vertex " << n
                                   << "\nproperty float x\nproperty float y\nproperty float z\n"
                                      "end_header\n"
                                   << body.str();
  const std::string flags = "plan " + Conn() + " --start 0,0,0 --goal 10,0,0 --obstacles " + dir_ +
                            "/map.ply --states 15 --out " + dir_ + "/p.json";
  const CliRun r = Cli(flags);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("map: " + std::to_string(n) + " points, 1 isolated dropped"),
            std::string::npos)
      << r.out;
  v1::PlanResponse resp;
  ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(Read(dir_ + "/p.json"), &resp).ok());
  EXPECT_EQ(resp.map().points_isolated(), 1u);
  EXPECT_TRUE(resp.map().interpreted());
  const CliRun raw = Cli(flags + " --raw-map");
  EXPECT_NE(raw.code, 0);
  EXPECT_NE(raw.out.find("FAILED_PRECONDITION: goal"), std::string::npos) << raw.out;
  EXPECT_NE(raw.out.find("[" + std::to_string(stray) + "]"), std::string::npos) << raw.out;
}

// A seabed 1 m below the route with a slit two samples wide across it: the default closes it as a
// dent of the surface (step 2b) and says so; --no-close-surfaces leaves it to hole closing.
TEST_F(CliTest, SurfaceClosingIsReportedAndCanBeTurnedOff) {
  std::size_t n = 0;
  std::ostringstream body;
  for (int i = 0; i <= 120; ++i) {
    if (i == 50 || i == 51) continue;
    for (int j = 0; j <= 60; ++j, ++n) {
      body << -2 + 0.1 * i + 0.05 << " " << -3 + 0.1 * j + 0.05 << " -0.95\n";
    }
  }
  std::ofstream(dir_ + "/slit.ply") << "ply\nformat ascii 1.0\nelement vertex " << n
                                    << "\nproperty float x\nproperty float y\nproperty float z\n"
                                       "end_header\n"
                                    << body.str();
  const std::string flags = "plan " + Conn() + " --start 0,0,0 --goal 10,0,0 --obstacles " + dir_ +
                            "/slit.ply --voxel-size 0.1 --states 15 --out " + dir_ + "/p.json";
  const CliRun on = Cli(flags);
  ASSERT_EQ(on.code, 0) << on.out;
  v1::PlanResponse resp;
  ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(Read(dir_ + "/p.json"), &resp).ok());
  EXPECT_GE(resp.map().voxels_surface_closed(), 2u * 61);
  EXPECT_NE(
      on.out.find(std::to_string(resp.map().voxels_surface_closed()) + " voxels closing surfaces"),
      std::string::npos)
      << on.out;
  const CliRun off = Cli(flags + " --no-close-surfaces");
  ASSERT_EQ(off.code, 0) << off.out;
  ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(Read(dir_ + "/p.json"), &resp).ok());
  EXPECT_EQ(resp.map().voxels_surface_closed(), 0u);
  EXPECT_GE(resp.map().voxels_closed(), 2u * 61);  // the slit is still a hole in the surface
  EXPECT_NE(off.out.find(" 0 voxels closing surfaces"), std::string::npos) << off.out;
}

// Unknown space from the CLI: a seabed 1 m below the route seen from the start (--scan-origin),
// then with free water along the whole route (--free-points); the summary and the response say
// how much of the plan lies where no sensor looked, and a bad cell is refused by name.
TEST_F(CliTest, TheScanOriginAndFreePointsSayWhereTheSensorLooked) {
  std::size_t n = 0;
  std::ostringstream body;
  for (int i = 0; i <= 120; ++i) {
    for (int j = 0; j <= 60; ++j, ++n) body << -2 + 0.1 * i << " " << -3 + 0.1 * j << " -1\n";
  }
  const std::string header =
      "ply\nformat ascii 1.0\nelement vertex %N%\nproperty float x\nproperty float y\n"
      "property float z\nend_header\n";
  auto ply = [&](const std::string& path, std::size_t count, const std::string& points) {
    std::string h = header;
    h.replace(h.find("%N%"), 3, std::to_string(count));
    std::ofstream(path) << h << points;
  };
  ply(dir_ + "/map.ply", n, body.str());
  std::ostringstream water;
  std::size_t m = 0;
  for (int i = -10; i <= 110; ++i) {
    for (int j = -5; j <= 5; ++j) {
      for (int k = -3; k <= 3; ++k, ++m)
        water << 0.1 * i << " " << 0.1 * j << " " << 0.1 * k << "\n";
    }
  }
  ply(dir_ + "/water.ply", m, water.str());
  const std::string flags = "plan " + Conn() + " --start 0,0,0 --goal 10,0,0 --obstacles " + dir_ +
                            "/map.ply --states 15 --aquanav --scan-origin 0,0,0";
  const CliRun scan = Cli(flags + " --out " + dir_ + "/scan.json");
  ASSERT_EQ(scan.code, 0) << scan.out;
  EXPECT_NE(scan.out.find("unknown space: "), std::string::npos) << scan.out;
  v1::PlanResponse a, b;
  ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(Read(dir_ + "/scan.json"), &a).ok());
  ASSERT_TRUE(a.unknown().measured());
  EXPECT_EQ(a.unknown().segment_unknown_size(), 14);
  EXPECT_EQ(a.unknown().voxel_size(), 0.2);
  // The rays from the start fan down to the seabed: the route 1 m above it is mostly crossed
  // near the start only.
  EXPECT_GT(a.unknown().overall(), 0.3);
  const CliRun both =
      Cli(flags + " --free-points " + dir_ + "/water.ply --out " + dir_ + "/both.json");
  ASSERT_EQ(both.code, 0) << both.out;
  ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(Read(dir_ + "/both.json"), &b).ok());
  EXPECT_LT(b.unknown().overall(), 0.05);               // the water around the whole route was seen
  EXPECT_EQ(a.trajectory_size(), b.trajectory_size());  // the plan itself is the same
  const CliRun bad = Cli(flags + " --observation-voxel 0.001");
  EXPECT_NE(bad.code, 0);
  EXPECT_NE(bad.out.find("scene.observations.voxel_size"), std::string::npos) << bad.out;
}

TEST_F(CliTest, ExtractEvaluateAndHealth) {
  std::string features_pcd = dir_ + "/f.pcd";
  {
    std::ofstream pcd(features_pcd);
    pcd << "VERSION .7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 20\nHEIGHT 1\n"
           "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS 20\nDATA ascii\n";
    for (int i = 0; i < 20; ++i) pcd << 0.01 * i << " 0 0\n";
  }
  CliRun r =
      Cli("extract " + Conn() + " --features " + features_pcd + " --out " + dir_ + "/ex.json");
  ASSERT_EQ(r.code, 0) << r.out;
  v1::ExtractObjectivesResponse ex;
  ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(Read(dir_ + "/ex.json"), &ex).ok());
  EXPECT_EQ(ex.centroids_size(), 1);
  EXPECT_EQ(ex.cluster_sizes(0), 20);

  // Evaluate the straight line through Pillars against that memory.
  v1::EvaluateTrajectoryRequest ev;
  *ev.mutable_scene() = convert::ToPlanRequest(PillarsScene()).scene();
  for (int i = 0; i < 10; ++i) {
    *ev.add_trajectory() = convert::ToProto(Pose::FromXyzRpy(12.0 * i / 9, 0, 0, 0, 0, 0));
  }
  *ev.mutable_memory() = ex.memory();
  std::string json;
  google::protobuf::util::MessageToJsonString(ev, &json);
  std::ofstream(dir_ + "/ev.json") << json;
  r = Cli("evaluate " + Conn() + " --request " + dir_ + "/ev.json");
  ASSERT_EQ(r.code, 0) << r.out;
  v1::EvaluateTrajectoryResponse evr;
  ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(r.out, &evr).ok()) << r.out;
  EXPECT_EQ(evr.metrics().states_size(), 10);
  EXPECT_DOUBLE_EQ(evr.metrics().path_length(), 12.0);

  r = Cli("health " + Conn());
  EXPECT_EQ(r.code, 0);
  EXPECT_EQ(r.out, "SERVING\n");
}

// visibility.h through the service: `extract` keeps each cluster's points in the memory, and
// `evaluate` judges M by them. A ring of features all round a pillar (its centroid on the axis)
// is seen from a path that faces the pillar; a patch behind a 1 cm plate is never seen.
TEST_F(CliTest, APillarsRingIsSeenAndAPlateCoveredPatchIsNot) {
  const auto write_pcd = [](const std::string& path, const std::vector<Eigen::Vector3d>& pts) {
    std::ofstream pcd(path);
    pcd << "VERSION .7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH " << pts.size()
        << "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " << pts.size() << "\nDATA ascii\n";
    for (const Eigen::Vector3d& p : pts) pcd << p.x() << " " << p.y() << " " << p.z() << "\n";
  };
  const auto evaluate = [&](const Scene& scene, const v1::ObjectiveMemory& memory,
                            const std::vector<Pose>& path, v1::EvaluateTrajectoryResponse* out) {
    v1::EvaluateTrajectoryRequest ev;
    convert::ToProto(scene, ev.mutable_scene());
    for (const Pose& p : path) *ev.add_trajectory() = convert::ToProto(p);
    *ev.mutable_memory() = memory;
    std::string json;
    google::protobuf::util::MessageToJsonString(ev, &json);
    std::ofstream(dir_ + "/ev.json") << json;
    const CliRun r = Cli("evaluate " + Conn() + " --request " + dir_ + "/ev.json");
    ASSERT_EQ(r.code, 0) << r.out;
    ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(r.out, out).ok()) << r.out;
  };
  const auto extract = [&](const std::vector<Eigen::Vector3d>& pts,
                           v1::ExtractObjectivesResponse* ex) {
    write_pcd(dir_ + "/f.pcd", pts);
    const CliRun r =
        Cli("extract " + Conn() + " --features " + dir_ + "/f.pcd --out " + dir_ + "/ex.json");
    ASSERT_EQ(r.code, 0) << r.out;
    ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(Read(dir_ + "/ex.json"), ex).ok());
  };
  constexpr double kPi = 3.14159265358979323846;
  // The pillar: radius 0.4 at (6, 2.5), features all round at z in [-0.2, 0.2].
  Scene pillar;
  Eigen::Isometry3d at = Eigen::Isometry3d::Identity();
  at.translation() = Eigen::Vector3d(6, 2.5, 0);
  pillar.obstacles.push_back(Obstacle::Cylinder(at, 0.4, 4.0));
  std::vector<Eigen::Vector3d> ring;
  for (int a = 0; a < 90; ++a) {
    for (double z = -0.2; z <= 0.2 + 1e-9; z += 0.05) {
      const double t = 2 * kPi * a / 90;
      ring.emplace_back(6 + 0.401 * std::cos(t), 2.5 + 0.401 * std::sin(t), z);
    }
  }
  v1::ExtractObjectivesResponse ex;
  extract(ring, &ex);
  ASSERT_EQ(ex.memory().objectives_size(), 1);
  EXPECT_EQ(ex.memory().objectives(0).points_size(), 16);
  // A path along x = 0..12 at y = 0, the body turned so that the (tilted-down, forward) camera
  // faces the pillar at every state; level with the ring, so the camera is raised by the tilt:
  // the states sit 1.6 m above the ring.
  std::vector<Pose> path;
  for (int i = 0; i < 13; ++i) {
    const Eigen::Vector3d p(i, 0, 1.6);
    const Eigen::Vector3d to = Eigen::Vector3d(6, 2.5, 0) - p;
    path.push_back(Pose::FromXyzRpy(p.x(), p.y(), p.z(), 0, 0, std::atan2(to.y(), to.x())));
  }
  v1::EvaluateTrajectoryResponse seen;
  evaluate(pillar, ex.memory(), path, &seen);
  EXPECT_GT(seen.metrics().m(), 0.5);
  ASSERT_EQ(seen.objective_points_size(), 1);
  EXPECT_EQ(seen.objective_points(0).points_size(), 16);
  // The same memory as an old client sends it, centres only: the centroid inside the pillar is
  // never seen.
  v1::ObjectiveMemory centres = ex.memory();
  centres.mutable_objectives(0)->clear_points();
  centres.mutable_objectives(0)->clear_normals();
  v1::EvaluateTrajectoryResponse old;
  evaluate(pillar, centres, path, &old);
  EXPECT_EQ(old.metrics().m(), 0.0);

  // A wall (x = 8) with two patches on its face, one behind a 1 cm plate 0.3 m in front (2 x 2 m:
  // wide enough that no state of the path sees past its edges).
  Scene wall;
  at.translation() = Eigen::Vector3d(8.15, 0, 0);
  wall.obstacles.push_back(Obstacle::Box(at, Eigen::Vector3d(0.3, 6, 4)));
  at.translation() = Eigen::Vector3d(7.7, 1.0, 0);
  wall.obstacles.push_back(Obstacle::Box(at, Eigen::Vector3d(0.01, 2.0, 2.0)));
  std::vector<Eigen::Vector3d> patches;
  for (double y : {1.0, -1.0}) {
    for (double dy = -0.2; dy <= 0.2 + 1e-9; dy += 0.05) {
      for (double dz = -0.2; dz <= 0.2 + 1e-9; dz += 0.05) patches.emplace_back(7.999, y + dy, dz);
    }
  }
  extract(patches, &ex);
  ASSERT_EQ(ex.memory().objectives_size(), 2);
  const int covered = ex.memory().objectives(0).position().y() > 0 ? 0 : 1;
  path.clear();
  for (int i = 0; i < 7; ++i) path.push_back(Pose::FromXyzRpy(i, 0, 1.6, 0, 0, 0));
  v1::EvaluateTrajectoryResponse plate;
  evaluate(wall, ex.memory(), path, &plate);
  int saw_open = 0;
  for (const v1::StateMetrics& st : plate.metrics().states()) {
    for (int v : st.visible_objectives()) {
      EXPECT_NE(v, covered) << "the patch behind the plate was seen";
      saw_open += v == 1 - covered ? 1 : 0;
    }
  }
  EXPECT_GT(saw_open, 0);
}

TEST_F(CliTest, ErrorsNameTheCodeTheFlagOrTheFile) {
  // A server error: the gRPC code and the server's message on one line, exit 1.
  CliRun r = Cli("plan " + Conn() + " --request " + dir_ + "/pillars.json --states 2");
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(r.out, "aquavis: INVALID_ARGUMENT: options.states: must be in [3, 500], got 2\n");
  // No server there.
  r = Cli("health --server 127.0.0.1:1 --deadline 1");
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(r.out.rfind("aquavis: ", 0), 0u) << r.out;
  EXPECT_TRUE(r.out.find("UNAVAILABLE") != std::string::npos ||
              r.out.find("DEADLINE_EXCEEDED") != std::string::npos)
      << r.out;
  // Bad flags and files: named, exit 2.
  r = Cli("plan --frobnicate 3");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.out, "aquavis plan: --frobnicate: unknown flag (see aquavis plan --help)\n");
  r = Cli("plan " + Conn() + " --start 0,0 --goal 1,1,1");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(
      r.out.find("--start: expected 3 or 6 comma-separated numbers, metres and radians, got '0,0'"),
      std::string::npos)
      << r.out;
  r = Cli("plan " + Conn() + " --request /nonexistent.json");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("--request /nonexistent.json: cannot read"), std::string::npos) << r.out;
  r = Cli("plan " + Conn() + " --start 0,0,0 --goal 1,1,1 --features " + dir_ + "/missing.pcd");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find(dir_ + "/missing.pcd: cannot read"), std::string::npos) << r.out;
  std::ofstream(dir_ + "/bad.json") << "{ not json";
  r = Cli("plan " + Conn() + " --request " + dir_ + "/bad.json");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("--request " + dir_ + "/bad.json: not a aquavis.v1.PlanRequest"),
            std::string::npos)
      << r.out;
}

}  // namespace
}  // namespace aquavis::testing
