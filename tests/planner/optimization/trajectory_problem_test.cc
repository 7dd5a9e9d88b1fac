#include "aquavis/planner/trajectory_problem.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include <cstdio>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>

#include "aquavis/planner/ipopt_solver.h"
#include "aquavis/planner/rrt_connect.h"
#include "aquavis/scenes/builtin_scenes.h"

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

// A clutter scene and a 12-state wavy trajectory where several segments have obstacles within
// 1 m but none comes closer than 5 cm.
void FindFreeWavyClutter(std::optional<BuiltinScene>* scene, std::optional<CollisionWorld>* world,
                         Trajectory* wavy) {
  const Eigen::Vector3d body = RobotModel::Aqua2().body_size;
  for (std::uint64_t seed = 1; seed < 40 && !scene->has_value(); ++seed) {
    BuiltinScene sc = ClutterScene(seed);
    auto w = CollisionWorld::Create(sc.scene);
    if (!w.ok()) continue;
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
      *scene = std::move(sc);
      world->emplace(std::move(w).value());
      *wavy = t;
    }
  }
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
  std::optional<BuiltinScene> scene;
  std::optional<CollisionWorld> world;
  Trajectory wavy;
  FindFreeWavyClutter(&scene, &world, &wavy);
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
      TrajectoryProblem p(
          {RobotModel::Aqua2DualCamera(), objectives, w, opt, scene->start, scene->goal}, *world);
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

// Dense symmetric matrix from the lower-triangle Hessian of `p` at x.
Eigen::MatrixXd DenseHessian(const TrajectoryProblem& p, const Eigen::VectorXd& x, double factor,
                             const double* lambda) {
  const int nnz = p.hessian_nonzeros();
  std::vector<int> rows(nnz), cols(nnz);
  std::vector<double> values(nnz);
  p.HessianStructure(rows.data(), cols.data());
  p.HessianValues(x.data(), factor, lambda, values.data());
  Eigen::MatrixXd h = Eigen::MatrixXd::Zero(x.size(), x.size());
  for (int e = 0; e < nnz; ++e) {
    h(rows[e], cols[e]) += values[e];
    if (rows[e] != cols[e]) h(cols[e], rows[e]) += values[e];
  }
  return h;
}

// The clearance constraints' curvature in the Lagrangian Hessian (trajectory_problem.h): zero for
// zero or positive multipliers, positive semi-definite for negative ones, and along a translation
// of a whole segment it is the soft minimum's exact curvature: with d_j the contact distances,
//   c_k'' = sum_j w_j d_j'' + (the term's quadratic form),
// every second derivative by finite differences. (The sum is the sd curvature the term leaves out;
// each box-box distance is convex in a translation, so c_k'' is never below the term's.)
TEST(TrajectoryProblemTest, ConstraintCurvatureIsTheSoftMinimumsConcavity) {
  std::optional<BuiltinScene> found;
  std::optional<CollisionWorld> world;
  Trajectory wavy;
  FindFreeWavyClutter(&found, &world, &wavy);
  ASSERT_TRUE(found.has_value());
  const BuiltinScene& scene = *found;
  const int n = 12;
  OptimizerOptions opt;
  opt.states = n;
  opt.collision_margin = 1.5;
  opt.collision_temperature = 0.2;  // several contacts share the weight
  const RobotModel robot = RobotModel::Aqua2();
  TrajectoryProblem p({robot, {}, CostWeights{}, opt, scene.start, scene.goal}, *world);
  p.SetReference(wavy);
  const Eigen::VectorXd x = p.ReferencePoint();
  const Eigen::MatrixXd base = DenseHessian(p, x, 1.0, nullptr);
  std::vector<double> zero(p.num_constraints(), 0.0), plus(p.num_constraints(), 1.0);
  EXPECT_EQ((DenseHessian(p, x, 1.0, zero.data()) - base).norm(), 0.0);
  EXPECT_EQ((DenseHessian(p, x, 1.0, plus.data()) - base).norm(), 0.0);

  const double cap = robot.clearance + opt.collision_margin;
  const double beta = opt.collision_temperature;
  DistanceQuery q;
  q.reach = cap;
  q.all_within_reach = true;
  q.exact_split = true;
  // Contact distances of segment k at x, by obstacle.
  auto contacts = [&](const Eigen::VectorXd& at, int k) {
    const Trajectory t = p.ToTrajectory(at.data());
    std::map<std::size_t, double> d;
    for (const ObstacleDistance& c :
         world->SweptDistance(robot.body_size, t[k], t[k + 1], q).contacts) {
      d[c.obstacle] = c.distance;
    }
    return d;
  };
  int checked = 0;
  const double h = 1e-4;
  for (int k = 1; k + 2 < n; ++k) {  // segments whose both states have free positions
    std::vector<double> lambda(p.num_constraints(), 0.0);
    lambda[k] = -1.0;
    const Eigen::MatrixXd term = DenseHessian(p, x, 1.0, lambda.data()) - base;
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(term);
    EXPECT_GE(eig.eigenvalues().minCoeff(), -1e-9 * (1 + term.norm())) << "segment " << k;
    for (const Eigen::Vector3d& dir : {Eigen::Vector3d(0, 1, 0), Eigen::Vector3d(0, 0.6, 0.8)}) {
      Eigen::VectorXd v = Eigen::VectorXd::Zero(x.size());
      v.segment<3>(3 * (k - 1)) = dir;       // p_k
      v.segment<3>(3 * k) = dir;             // p_{k+1}
      const double ours = -v.dot(term * v);  // the term is -lambda_k * (concave part of c_k'')
      if (std::abs(ours) < 1e-3) continue;
      const Eigen::VectorXd xp = x + h * v, xm = x - h * v;
      const std::map<std::size_t, double> d0 = contacts(x, k), dp = contacts(xp, k),
                                          dm = contacts(xm, k);
      if (dp.size() != d0.size() || dm.size() != d0.size()) continue;  // a contact enters or leaves
      // Soft-min weights at x (the cap is one more element with no gradient).
      double lo = cap;
      for (const auto& [id, d] : d0) lo = std::min(lo, d);
      double z = std::exp(-(cap - lo) / beta);
      for (const auto& [id, d] : d0) z += std::exp(-(d - lo) / beta);
      double sd_curvature = 0;
      for (const auto& [id, d] : d0) {
        ASSERT_TRUE(dp.count(id) && dm.count(id));
        const double w = std::exp(-(d - lo) / beta) / z;
        sd_curvature += w * (dp.at(id) - 2 * d + dm.at(id)) / (h * h);
      }
      const double c0 = p.SegmentClearance(x.data())[k];
      const double fd =
          (p.SegmentClearance(xp.data())[k] - 2 * c0 + p.SegmentClearance(xm.data())[k]) / (h * h);
      ++checked;
      EXPECT_GE(fd, ours - 1e-3) << "segment " << k;
      EXPECT_NEAR(fd, sd_curvature + ours, 0.02 * std::abs(ours) + 2e-3) << "segment " << k;
    }
  }
  EXPECT_GE(checked, 6);
}

}  // namespace
}  // namespace aquavis
