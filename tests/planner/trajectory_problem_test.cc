#include "aquavis/planner/trajectory_problem.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <optional>
#include <sstream>

#include "aquavis/planner/builtin_scenes.h"
#include "aquavis/planner/ipopt_solver.h"
#include "aquavis/planner/rrt_connect.h"

namespace aquavis {
namespace {

// A wavy, rolled, pitched initial trajectory: generic, so that no term sits at a kink.
Trajectory Wavy(const Pose& start, const Eigen::Vector3d& goal, int n, double lateral) {
  Trajectory t;
  for (int i = 0; i < n; ++i) {
    const double s = double(i) / (n - 1);
    const Eigen::Vector3d p =
        start.position + s * (goal - start.position) +
        Eigen::Vector3d(0, lateral * std::sin(3.1 * s), 0.4 * std::sin(5.3 * s));
    t.push_back(Pose::FromXyzRpy(p.x(), p.y(), p.z(), 0.7 * std::sin(2.3 * s),
                                 0.2 * std::cos(1.7 * s), 0.3 * std::sin(4.1 * s)));
  }
  t.front() = start;
  return t;
}

// Runs Ipopt's first-order derivative checker at the reference point and returns its report.
std::string DerivativeReport(const TrajectoryProblem& p, const std::string& name) {
  const std::string file = ::testing::TempDir() + "/derivative_" + name + ".txt";
  IpoptSolverOptions o;
  o.derivative_test = true;
  o.derivative_report_file = file;
  IpoptSolver::Solve(p, p.ReferencePoint(), o, {});
  std::ifstream in(file);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

struct TermCase {
  const char* name;
  CostWeights w;
};

CostWeights Only(double CostWeights::*field, double value) {
  CostWeights w;
  w.t_w = w.r_w = w.o_w = w.d_w = w.a_w = w.v_w = 0;
  w.*field = value;
  return w;
}

// Every cost term alone, then all together, and the collision constraints (rows of the Jacobian)
// in both forms: Ipopt's checker must report no error. (Ipopt returns success even when the
// checker finds errors, so the report itself is read.)
TEST(TrajectoryProblemTest, IpoptDerivativeCheckerFindsNoErrorInAnyTerm) {
  // A clutter scene and wavy trajectory where several segments have obstacles within reach but
  // none penetrates: penetration depths come from FCL's MPR, whose gradient is a descent direction
  // rather than an exact derivative (documented in trajectory_problem.h).
  const Eigen::Vector3d body = RobotModel::Aqua2().body_size;
  std::optional<BuiltinScene> scene;
  std::optional<CollisionWorld> world;
  Trajectory wavy;
  for (std::uint64_t seed = 1; seed < 40 && !scene; ++seed) {
    BuiltinScene sc = ClutterScene(seed);
    auto w = CollisionWorld::Create(sc.scene);
    ASSERT_TRUE(w.ok());
    const Trajectory t = Wavy(sc.start, sc.goal, 12, 1.2);
    int near = 0;
    bool free = true;
    DistanceQuery q;
    q.reach = 2.1;
    q.all_within_reach = true;
    for (int k = 0; k + 1 < 12; ++k) {
      const DistanceResult r = w->SweptDistance(body, t[k], t[k + 1], q);
      free = free && (r.empty() || r.min_distance() > 0.05);
      near += !r.empty() && r.min_distance() < 1.0;
    }
    if (free && near >= 3) {
      scene = std::move(sc);
      world.emplace(std::move(w).value());
      wavy = t;
    }
  }
  ASSERT_TRUE(scene.has_value()) << "no clutter seed gives a free wavy trajectory";
  const std::vector<Eigen::Vector3d> objectives = {{3, 1.5, 0.5}, {7, -1.0, 1.0}, {9, 2.0, -0.5}};
  const std::vector<std::pair<std::string, CostWeights>> terms = {
      {"translation", Only(&CostWeights::t_w, 1.3)},
      {"rotation", Only(&CostWeights::r_w, 0.7)},
      {"uniformity", Only(&CostWeights::d_w, 2.0)},
      {"alignment", Only(&CostWeights::a_w, 1.1)},
      {"visibility", Only(&CostWeights::v_w, 0.9)},
      {"obstacle", Only(&CostWeights::o_w, 5.0)},
      {"all", CostWeights{}}};
  for (const CollisionForm form : {CollisionForm::kConstraint, CollisionForm::kPenalty}) {
    for (const auto& [name, w] : terms) {
      OptimizerOptions opt;
      opt.states = 12;
      opt.collision = form;
      opt.collision_margin = 1.5;  // so that many segments have active contacts
      TrajectoryProblem p(RobotModel::Aqua2DualCamera(), *world, objectives, w, opt, scene->start,
                          scene->goal);
      p.SetReference(wavy);
      const std::string report = DerivativeReport(p, name + "_" + ToString(form));
      ASSERT_NE(report.find("Starting derivative checker"), std::string::npos) << report;
      EXPECT_NE(report.find("No errors detected by derivative checker"), std::string::npos)
          << name << " (" << ToString(form) << "):\n"
          << report.substr(0, 4000);
      // The constraints really are active somewhere, so the Jacobian was exercised.
      const std::vector<double> c = p.SegmentClearance(p.ReferencePoint().data());
      EXPECT_LT(*std::min_element(c.begin(), c.end()), 0.6 + 1.5 - 1e-3);
    }
  }
}

}  // namespace
}  // namespace aquavis
