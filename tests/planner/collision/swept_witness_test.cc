// The swept-hull maths (planner/src/collision/swept_witness.h), alone: GapAlong is a lower bound
// on the distance between any point of the query volume and any point of the obstacle, and tight
// along the true witness direction; SplitSweptWitness writes the witness as a convex combination
// of a point on each body.
#include "collision/swept_witness.h"

#include <gtest/gtest.h>

#include <cmath>

#include "aquavis/planner/rng.h"
#include "collision/fcl_shapes.h"

namespace aquavis::internal {
namespace {

Eigen::Vector3d Unit(Rng* r) {
  Eigen::Vector3d v;
  do {
    v = {r->Uniform(-1, 1), r->Uniform(-1, 1), r->Uniform(-1, 1)};
  } while (v.norm() < 0.1 || v.norm() > 1);
  return v.normalized();
}

Pose RandomPose(Rng* r, double spread) {
  Pose p;
  p.position = {r->Uniform(-spread, spread), r->Uniform(-spread, spread), r->Uniform(-1, 1)};
  p.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(r->Uniform(-3, 3), Unit(r)));
  return p;
}

// A random point of the hull of the box at a and at b: a convex combination of its 16 corners.
Eigen::Vector3d PointInHull(Rng* r, const QueryVolume& q) {
  const auto c = BoxCorners(q.body_size);
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  double total = 0;
  for (int i = 0; i < 16; ++i) {
    const double w = std::pow(r->Uniform(0, 1), 8);  // most weight on few corners
    sum += w * (i < 8 ? q.a.ToWorld(c[i]) : q.b.ToWorld(c[i - 8]));
    total += w;
  }
  return sum / total;
}

// A random point of the obstacle (a box, a sphere, a cylinder or one triangle).
Eigen::Vector3d PointInObstacle(Rng* r, const Obstacle& o) {
  Eigen::Vector3d local = Eigen::Vector3d::Zero();
  switch (o.type) {
    case ShapeType::kBox:
    case ShapeType::kVoxel:
      local = {r->Uniform(-0.5, 0.5) * o.size.x(), r->Uniform(-0.5, 0.5) * o.size.y(),
               r->Uniform(-0.5, 0.5) * o.size.z()};
      break;
    case ShapeType::kSphere:
      local = Unit(r) * o.radius * r->Uniform(0, 1);
      break;
    case ShapeType::kCylinder: {
      const double t = r->Uniform(0, 6.283), s = o.radius * std::sqrt(r->Uniform(0, 1));
      local = {s * std::cos(t), s * std::sin(t), r->Uniform(-0.5, 0.5) * o.length};
      break;
    }
    case ShapeType::kMesh: {
      double u = r->Uniform(0, 1), v = r->Uniform(0, 1);
      if (u + v > 1) u = 1 - u, v = 1 - v;
      local =
          o.vertices[0] + u * (o.vertices[1] - o.vertices[0]) + v * (o.vertices[2] - o.vertices[0]);
      break;
    }
  }
  return o.pose * local;
}

Obstacle RandomObstacle(Rng* r, int kind) {
  Obstacle o;
  o.pose = Eigen::Isometry3d::Identity();
  o.pose.linear() = Eigen::AngleAxisd(r->Uniform(-3, 3), Unit(r)).toRotationMatrix();
  o.pose.translation() = Eigen::Vector3d(r->Uniform(-4, 4), r->Uniform(-4, 4), r->Uniform(-2, 2));
  switch (kind) {
    case 0:
      o.type = ShapeType::kBox;
      o.size = {r->Uniform(0.05, 2), r->Uniform(0.05, 2), r->Uniform(0.01, 1)};
      break;
    case 1:
      o.type = ShapeType::kSphere;
      o.radius = r->Uniform(0.05, 1);
      break;
    case 2:
      o.type = ShapeType::kCylinder;
      o.radius = r->Uniform(0.02, 0.5);
      o.length = r->Uniform(0.2, 3);
      break;
    default:
      o.type = ShapeType::kMesh;
      o.vertices = {
          Eigen::Vector3d::Zero(), {r->Uniform(0.2, 1), 0, 0}, {0, r->Uniform(0.2, 1), 0}};
      o.triangles = {Eigen::Vector3i(0, 1, 2)};
  }
  return o;
}

TEST(SweptWitnessTest, GapAlongBoundsEveryPairOfPointsFromBelow) {
  Rng r(21);
  const Eigen::Vector3d size(0.65, 0.45, 0.25);
  for (int k = 0; k < 400; ++k) {
    const Pose a = RandomPose(&r, 1), b = RandomPose(&r, 1);
    const QueryVolume q = k % 2 ? SweptVolume(size, a, b) : BodyVolume(size, a);
    const Obstacle o = RandomObstacle(&r, k % 4);
    const Eigen::Vector3d n = Unit(&r);
    const double gap = GapAlong(q, o, n);
    for (int s = 0; s < 50; ++s) {
      const Eigen::Vector3d x = PointInHull(&r, q), y = PointInObstacle(&r, o);
      ASSERT_LE(gap, n.dot(x - y) + 1e-12) << "case " << k;
      ASSERT_LE(gap, (x - y).norm() + 1e-12) << "case " << k;
    }
  }
}

TEST(SweptWitnessTest, GapAlongIsTheDistanceAlongTheTrueWitnessDirection) {
  // A level box and a sphere beside it: the distance is known in closed form.
  const Eigen::Vector3d size(1, 1, 1);
  Pose at;
  Obstacle ball;
  ball.type = ShapeType::kSphere;
  ball.radius = 0.25;
  ball.pose = Eigen::Isometry3d::Identity();
  Rng r(22);
  for (int k = 0; k < 100; ++k) {
    ball.pose.translation() = Eigen::Vector3d(r.Uniform(-3, 3), r.Uniform(-3, 3), r.Uniform(-3, 3));
    const Eigen::Vector3d c = ball.pose.translation();
    const Eigen::Vector3d nearest = c.cwiseMax(-0.5 * size).cwiseMin(0.5 * size);
    if ((c - nearest).norm() < ball.radius + 0.01) continue;  // overlapping: no separation
    const double distance = (c - nearest).norm() - ball.radius;
    const Eigen::Vector3d n = (nearest - c).normalized();  // obstacle towards robot
    EXPECT_NEAR(GapAlong(BodyVolume(size, at), ball, n), distance, 1e-12);
  }
}

TEST(SweptWitnessTest, AnExactSplitRebuildsTheWitnessFromAPointOnEachBody) {
  const Eigen::Vector3d size(1, 1, 1), h = 0.5 * size;
  Rng r(23);
  for (int k = 0; k < 200; ++k) {
    Pose a, b;
    b.position = {r.Uniform(1, 3), r.Uniform(-0.3, 0.3), 0};  // translated boxes, side by side
    const QueryVolume q = SweptVolume(size, a, b);
    // A witness on the hull's top face, between the two boxes' tops; the obstacle above it.
    ObstacleDistance d;
    d.distance = 1;
    d.normal = -Eigen::Vector3d::UnitZ();
    const double x = r.Uniform(0, b.position.x());
    d.point_on_robot = {x, r.Uniform(-0.2, 0.2) + x / b.position.x() * b.position.y(), h.z()};
    SplitSweptWitness(q, /*exact=*/true, &d);
    ASSERT_GE(d.alpha, 0);
    ASSERT_LE(d.alpha, 1);
    const Eigen::Vector3d rebuilt = d.alpha * d.witness_a + (1 - d.alpha) * d.witness_b;
    EXPECT_LT((rebuilt - d.point_on_robot).norm(), 1e-6) << "case " << k;
    // Each part lies on its own body.
    EXPECT_TRUE(((a.orientation.conjugate() * (d.witness_a - a.position)).cwiseAbs().array() <=
                 h.array() + 1e-9)
                    .all());
    EXPECT_TRUE(((b.orientation.conjugate() * (d.witness_b - b.position)).cwiseAbs().array() <=
                 h.array() + 1e-9)
                    .all());
  }
}

TEST(SweptWitnessTest, WithoutAnExactSplitTheBodyNearerTheObstacleOwnsTheGradient) {
  const Eigen::Vector3d size(1, 1, 1);
  Pose a, b;
  b.position = {0.5, 0, -1};  // b below a; the obstacle above both
  const QueryVolume q = SweptVolume(size, a, b);
  ObstacleDistance d;
  d.distance = 1;
  d.normal = -Eigen::Vector3d::UnitZ();
  d.point_on_robot = {0, 0, 0.5};
  SplitSweptWitness(q, /*exact=*/false, &d);
  EXPECT_DOUBLE_EQ(d.alpha, 1.0);
  EXPECT_NEAR(d.witness_a.z(), 0.5, 1e-12);
  EXPECT_NEAR(d.witness_b.z(), -0.5, 1e-12);
}

}  // namespace
}  // namespace aquavis::internal
