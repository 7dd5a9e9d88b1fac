// The randomized safety property: over many random problems, every trajectory the planner reports
// safe keeps d_safe - acceptance_tolerance from every obstacle along the continuous motion the
// follower executes (position linear, orientation slerp between states), as judged by an
// independent distance routine (convex_distance.h, GJK written here) against the exact obstacles:
// the primitives, each mesh triangle, and the occupied voxels recomputed from the cloud.
//
// Problems (each a pure function of --seed and its index, so any one is reproducible with
// --first I --problems 1): a start and a goal 3-12 m apart in any direction, the start at any yaw
// and often a large roll; 1-7 boxes, spheres, cylinders and triangle meshes near the straight line;
// often an obstacle cloud (a seabed patch or a box's surface) at a voxel size in [0.05, 0.3] m;
// feature clusters; either robot preset with d_safe in [0.2, 0.8] m; AquaVis or AquaNav mode,
// objectives_ahead_only either way; every cost weight from 0 to 30x its default; 6-25 states.
//
// Sampling: each segment is cut so that no body point moves more than --step metres between
// samples; at each sample the body box's distance to every obstacle near it is bracketed by GJK.
// A violation is a sample whose distance's upper bound is below the required clearance.
//
// Usage: safety_property [--problems N] [--first I] [--seed S] [--budget SECONDS] [--step M]
// Exit status 1 when any reported-safe trajectory fails the check.
#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "aquavis/planner/collision_world.h"
#include "aquavis/planner/motion_clearance.h"
#include "aquavis/planner/planner.h"
#include "convex_distance.h"
#include "motion_check.h"

namespace {

using aquavis::property::CheckMotion;
using aquavis::property::MotionCheck;
using aquavis::property::Pieces;
using Eigen::Matrix3d;
using Eigen::Vector3d;

struct Args {
  long problems = 200;
  long first = 0;
  unsigned seed = 1;
  double budget = 1.0;
  double step = 0.005;
};

bool ParseArgs(int argc, char** argv, Args* a) {
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string f = argv[i];
    const char* v = argv[i + 1];
    if (f == "--problems") {
      a->problems = std::atol(v);
    } else if (f == "--first") {
      a->first = std::atol(v);
    } else if (f == "--seed") {
      a->seed = static_cast<unsigned>(std::atol(v));
    } else if (f == "--budget") {
      a->budget = std::atof(v);
    } else if (f == "--step") {
      a->step = std::atof(v);
    } else {
      return false;
    }
  }
  return argc % 2 == 1 && a->problems > 0 && a->budget > 0 && a->step > 0;
}

class Draw {
 public:
  explicit Draw(std::uint64_t seed) : rng_(seed) {}
  double U(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng_); }
  int I(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng_); }
  bool P(double p) { return U(0, 1) < p; }
  Matrix3d Rotation() {
    Eigen::Quaterniond q(U(-1, 1), U(-1, 1), U(-1, 1), U(-1, 1));
    return q.normalized().toRotationMatrix();
  }

 private:
  std::mt19937_64 rng_;
};

Eigen::Isometry3d At(const Vector3d& p, const Matrix3d& r) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = r;
  t.translation() = p;
  return t;
}

void AddPrimitive(Draw& d, const Vector3d& at, aquavis::Scene* scene) {
  const Matrix3d r = d.Rotation();
  switch (d.I(0, 3)) {
    case 0:
      scene->obstacles.push_back(
          aquavis::Obstacle::Box(At(at, r), {d.U(0.1, 2), d.U(0.1, 2), d.U(0.1, 2)}));
      break;
    case 1:
      scene->obstacles.push_back(aquavis::Obstacle::Sphere(at, d.U(0.1, 1.2)));
      break;
    case 2:
      scene->obstacles.push_back(
          aquavis::Obstacle::Cylinder(At(at, r), d.U(0.05, 0.8), d.U(0.2, 3)));
      break;
    default: {  // a thin wall of two triangles, or a tetrahedron's surface
      const double w = d.U(0.3, 2.5), h = d.U(0.3, 2.5);
      if (d.P(0.5)) {
        scene->obstacles.push_back(aquavis::Obstacle::Mesh(
            At(at, r), {{-w, -h, 0}, {w, -h, 0}, {w, h, 0}, {-w, h, 0}}, {{0, 1, 2}, {0, 2, 3}}));
      } else {
        scene->obstacles.push_back(
            aquavis::Obstacle::Mesh(At(at, r), {{0, 0, 0}, {w, 0, 0}, {0, h, 0}, {0, 0, w}},
                                    {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}}));
      }
    }
  }
}

void AddCloud(Draw& d, const Vector3d& a, const Vector3d& b, aquavis::Scene* scene) {
  scene->voxel_size = d.U(0.05, 0.3);
  const double spacing = scene->voxel_size * d.U(0.4, 1.0);
  if (d.P(0.5)) {  // a seabed patch under the path
    const double z = std::min(a.z(), b.z()) - d.U(0.8, 2.0);
    const Vector3d lo = a.cwiseMin(b).array() - 2.0, hi = a.cwiseMax(b).array() + 2.0;
    for (double x = lo.x(); x <= hi.x(); x += spacing) {
      for (double y = lo.y(); y <= hi.y(); y += spacing) {
        scene->obstacle_cloud.emplace_back(x, y, z + d.U(-0.1, 0.1));
      }
    }
  } else {  // the surface of a box near the path
    const Vector3d c = a + d.U(0.3, 0.7) * (b - a) + Vector3d(d.U(-1.5, 1.5), d.U(-1.5, 1.5), 0);
    const Vector3d h(d.U(0.2, 1.0), d.U(0.2, 1.0), d.U(0.2, 1.0));
    const int n = static_cast<int>(6 * 4 * h.prod() / (spacing * spacing)) + 50;
    for (int i = 0; i < std::min(n, 20000); ++i) {
      Vector3d p(d.U(-1, 1), d.U(-1, 1), d.U(-1, 1));
      p[d.I(0, 2)] = d.P(0.5) ? 1 : -1;
      scene->obstacle_cloud.push_back((c + p.cwiseProduct(h)).cast<float>());
    }
  }
}

aquavis::PlanRequest MakeProblem(Draw& d) {
  aquavis::PlanRequest r;
  r.robot = d.P(0.5) ? aquavis::RobotModel::Aqua2() : aquavis::RobotModel::Aqua2DualCamera();
  r.robot.clearance = d.U(0.2, 0.8);
  const double yaw = d.U(-M_PI, M_PI), dist = d.U(3, 12), climb = d.U(-0.5, 0.5);
  const Vector3d start(d.U(-2, 2), d.U(-2, 2), d.U(-3, -1));
  const Vector3d dir(std::cos(yaw) * std::cos(climb), std::sin(yaw) * std::cos(climb),
                     std::sin(climb));
  r.goal = start + dist * dir;
  const double roll = d.P(0.3) ? d.U(-M_PI / 2, M_PI / 2) : d.U(-0.2, 0.2);
  r.start = aquavis::Pose::FromXyzRpy(start.x(), start.y(), start.z(), roll, d.U(-0.4, 0.4),
                                      d.U(-M_PI, M_PI));
  const int n = d.I(1, 7);
  for (int i = 0; i < n; ++i) {
    // Near the path but not on the start or the goal (those problems are refused, not planned).
    Vector3d at;
    for (int tries = 0; tries < 20; ++tries) {
      at = start + d.U(0.1, 0.9) * (r.goal - start) +
           Vector3d(d.U(-1.5, 1.5), d.U(-1.5, 1.5), d.U(-1.0, 1.0));
      const double keep = r.robot.clearance + 1.8;
      if ((at - start).norm() > keep && (at - r.goal).norm() > keep) break;
    }
    AddPrimitive(d, at, &r.scene);
  }
  if (d.P(0.4)) AddCloud(d, start, r.goal, &r.scene);
  for (int c = d.I(0, 3); c > 0; --c) {
    const Vector3d centre =
        start + d.U(0.2, 0.9) * (r.goal - start) + Vector3d(d.U(-2, 2), d.U(-2, 2), d.U(-1, 1));
    for (int i = 0; i < 60; ++i) {
      r.scene.feature_cloud.push_back(
          (centre + Vector3d(d.U(-0.1, 0.1), d.U(-0.1, 0.1), d.U(-0.1, 0.1))).cast<float>());
    }
  }
  for (double* w : {&r.weights.t_w, &r.weights.r_w, &r.weights.o_w, &r.weights.d_w, &r.weights.a_w,
                    &r.weights.v_w}) {
    *w = d.P(0.1) ? 0.0 : *w * std::pow(10.0, d.U(-1.5, 1.5));
  }
  r.aquanav_mode = d.P(0.4);
  r.planner.objectives_ahead_only = d.P(0.5);
  r.optimizer.states = d.I(6, 25);
  return r;
}

// What the planner's own collision world says at the violating sample and over its segment.
void Explain(const aquavis::PlanRequest& req, const aquavis::PlanResult& res,
             const MotionCheck& c) {
  const auto world = aquavis::CollisionWorld::Create(req.scene);
  if (!world.ok()) return;
  const auto& body = req.robot.body_size;
  const aquavis::Pose& a = res.trajectory[c.worst_segment];
  const aquavis::Pose& b = res.trajectory[c.worst_segment + 1];
  std::printf(
      "  worst sample: segment %zu, piece %zu; the planner's world there: body %.6f m, "
      "segment motion clearance %.6f m, swept hull %.6f m, rotation %.4f rad\n",
      c.worst_segment, c.worst_piece, world->BodyDistance(body, c.worst_pose).min_distance(),
      aquavis::MotionClearance(*world, body, a, b, 2.0),
      world->SweptDistance(body, a, b).min_distance(), aquavis::RotationAngle(a, b));
  std::printf(
      "  segment a (%.6f %.6f %.6f | %.6f %.6f %.6f %.6f) b (%.6f %.6f %.6f | %.6f %.6f %.6f "
      "%.6f)\n",
      a.position.x(), a.position.y(), a.position.z(), a.orientation.w(), a.orientation.x(),
      a.orientation.y(), a.orientation.z(), b.position.x(), b.position.y(), b.position.z(),
      b.orientation.w(), b.orientation.x(), b.orientation.y(), b.orientation.z());
  const std::size_t n_prim = req.scene.obstacles.size();
  if (c.worst_piece < n_prim || req.scene.obstacles.empty()) {
    std::printf("  piece: primitive or mesh triangle (%zu primitives)\n", n_prim);
  } else {
    std::printf("  piece: likely a voxel of the cloud (voxel %.4f m)\n", req.scene.voxel_size);
  }
  std::printf("  metrics as reported: min segment clearance %.6f, min state clearance %.6f\n",
              res.metrics.min_segment_clearance, res.metrics.min_state_clearance);
}

}  // namespace

int main(int argc, char** argv) {
  Args args;
  if (!ParseArgs(argc, argv, &args)) {
    std::fprintf(stderr,
                 "usage: safety_property [--problems N] [--first I] [--seed S] [--budget SECONDS] "
                 "[--step METRES]\n");
    return 2;
  }
  std::map<std::string, long> outcomes;
  long safe = 0, violations = 0, samples = 0;
  double worst_margin = INFINITY;
  for (long i = args.first; i < args.first + args.problems; ++i) {
    Draw d((static_cast<std::uint64_t>(args.seed) << 32) ^ static_cast<std::uint64_t>(i));
    aquavis::PlanRequest req = MakeProblem(d);
    req.planner.time_budget = args.budget;
    if (std::getenv("AQUAVIS_DESCRIBE") != nullptr) {  // the problem, for reading a finding
      for (const aquavis::Obstacle& o : req.scene.obstacles) {
        std::printf("  %s at (%.3f %.3f %.3f) size (%.3f %.3f %.3f) r %.3f l %.3f, %zu triangles\n",
                    aquavis::ToString(o.type), o.pose.translation().x(), o.pose.translation().y(),
                    o.pose.translation().z(), o.size.x(), o.size.y(), o.size.z(), o.radius,
                    o.length, o.triangles.size());
      }
      std::printf(
          "  cloud %zu points, voxel %.3f; d_safe %.3f, states %d, %s, body (%.2f %.2f %.2f)\n",
          req.scene.obstacle_cloud.size(), req.scene.voxel_size, req.robot.clearance,
          req.optimizer.states, req.aquanav_mode ? "AquaNav" : "AquaVis", req.robot.body_size.x(),
          req.robot.body_size.y(), req.robot.body_size.z());
    }
    const aquavis::PlanResult res = aquavis::Planner::Plan(req);
    ++outcomes[aquavis::ToString(res.outcome)];
    if (!aquavis::IsSafe(res.outcome)) continue;
    ++safe;
    const double required = req.robot.clearance - req.planner.acceptance_tolerance - 1e-6;
    const MotionCheck c =
        CheckMotion(res.trajectory, req.robot.body_size, required, Pieces(req.scene), args.step);
    samples += c.samples;
    worst_margin = std::min(worst_margin, c.min_clearance - req.robot.clearance);
    if (c.violated) {
      ++violations;
      Explain(req, res, c);
      std::printf(
          "VIOLATION problem %ld (--seed %u --first %ld --problems 1): %s, clearance %.6f "
          "m < required %.6f m (d_safe %.3f), %s mode\n",
          i, args.seed, i, aquavis::ToString(res.outcome), c.min_clearance, required,
          req.robot.clearance, req.aquanav_mode ? "AquaNav" : "AquaVis");
    }
  }
  std::printf(
      "safety property: %ld problems (seed %u, first %ld), %ld reported safe, %ld motion "
      "samples checked, worst margin over d_safe %.4f m, %ld violations\n",
      args.problems, args.seed, args.first, safe, samples, worst_margin, violations);
  for (const auto& [outcome, count] : outcomes)
    std::printf("  %-22s %ld\n", outcome.c_str(), count);
  return violations == 0 ? 0 : 1;
}
