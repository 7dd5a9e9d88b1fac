// visibility.h: what a camera sees. Occluder scenes (a plate, a grate, a pillar's ring of
// features, a wall's far side) and a conformance test against a ray caster written here, on
// primitives and on voxelized clouds.
#include "aquavis/planner/visibility.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "aquavis/planner/objective_extractor.h"
#include "aquavis/planner/rng.h"

namespace aquavis {
namespace {

using V = Eigen::Vector3d;
constexpr double kPi = 3.14159265358979323846;

CollisionWorld World(const Scene& s, const CollisionWorldOptions& o = {}) {
  return std::move(CollisionWorld::Create(s, o)).value();
}

// A camera at `eye` looking along `forward` (its x axis), 120 x 90 degrees, range [0, 6].
Eigen::Isometry3d CameraAt(const V& eye, const V& forward) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::Quaterniond::FromTwoVectors(V::UnitX(), forward.normalized()).matrix();
  t.translation() = eye;
  return t;
}

Obstacle BoxAt(const V& centre, const V& size) {
  Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
  p.translation() = centre;
  return Obstacle::Box(p, size);
}

// A patch of points on the face x = 0 of a wall (the wall spans x in [0, 0.3]), y, z in
// [-0.2, 0.2], every 5 cm.
std::vector<V> Patch() {
  std::vector<V> out;
  for (double y = -0.2; y <= 0.2 + 1e-9; y += 0.05) {
    for (double z = -0.2; z <= 0.2 + 1e-9; z += 0.05) out.emplace_back(0, y, z);
  }
  return out;
}

int SeenCount(const CollisionWorld& w, const Eigen::Isometry3d& cam, const std::vector<V>& pts) {
  const Camera c;
  int n = 0;
  for (const V& p : pts) n += SeesPoint(w, c, cam, p) ? 1 : 0;
  return n;
}

TEST(VisibilityTest, ACentimetrePlateInFrontOfAPatchHidesIt) {
  Scene open;
  open.obstacles.push_back(BoxAt({0.15, 0, 0}, {0.3, 2, 2}));  // the wall behind the patch
  const Eigen::Isometry3d cam = CameraAt({-2, 0, 0}, V::UnitX());
  const std::vector<V> patch = Patch();
  EXPECT_EQ(SeenCount(World(open), cam, patch), int(patch.size()));
  Scene covered = open;
  covered.obstacles.push_back(BoxAt({-0.3, 0, 0}, {0.01, 0.6, 0.6}));  // 1 cm, 0.3 m in front
  EXPECT_EQ(SeenCount(World(covered), cam, patch), 0);
  // With a mapped sea floor in the scene (voxel 0.2 m, its tolerance 0.35 m), the primitive plate
  // still hides: a primitive's tolerance stays 1 mm.
  Scene mixed = covered;
  mixed.voxel_size = 0.2;
  for (double x = -3; x <= 3; x += 0.1) {
    for (double y = -3; y <= 3; y += 0.1) mixed.obstacle_cloud.emplace_back(x, y, -2.0);
  }
  EXPECT_NEAR(World(mixed).sight_tolerance(), std::sqrt(3.0) * 0.2, 1e-12);
  EXPECT_EQ(SeenCount(World(mixed), cam, patch), 0);
  // Through the planner's objective view: the covered objective is not seen.
  RobotModel robot;
  robot.cameras = {Camera{}};
  const Pose state(V(-2, 0, 0), Eigen::Quaterniond::Identity());
  EXPECT_GT(PointsSeen(World(open), robot, state, {V(0, 0, 0), patch}), 0);
  EXPECT_EQ(PointsSeen(World(covered), robot, state, {V(0, 0, 0), patch}), 0);
}

TEST(VisibilityTest, AGrateHidesWhatIsBehindItsSlatsAndShowsWhatIsBetween) {
  Scene s;
  s.obstacles.push_back(BoxAt({0.15, 0, 0}, {0.3, 2, 2}));
  // Horizontal slats 4 cm tall every 10 cm, 0.5 m in front of the wall: slat k covers
  // z in [0.1 k - 0.02, 0.1 k + 0.02].
  for (int k = -3; k <= 3; ++k) s.obstacles.push_back(BoxAt({-0.5, 0, 0.1 * k}, {0.02, 1.0, 0.04}));
  const CollisionWorld w = World(s);
  const Camera c;
  // A camera level with each row: points behind a slat (same height) are hidden, points half way
  // between two slats are seen.
  for (int k = -2; k <= 2; ++k) {
    const Eigen::Isometry3d behind = CameraAt({-2, 0, 0.1 * k}, V::UnitX());
    EXPECT_FALSE(SeesPoint(w, c, behind, V(0, 0, 0.1 * k))) << "slat " << k;
    const Eigen::Isometry3d between = CameraAt({-2, 0, 0.1 * k + 0.05}, V::UnitX());
    EXPECT_TRUE(SeesPoint(w, c, between, V(0, 0, 0.1 * k + 0.05))) << "gap above slat " << k;
  }
}

TEST(VisibilityTest, FeaturesAllRoundAPillarAreSeenFromEverySide) {
  // A pillar of radius 0.4 m, features on its whole surface between z = -0.3 and 0.3 (a vehicle
  // circling it recorded them): DBSCAN makes one ring whose centroid lies on the axis.
  Scene s;
  s.obstacles.push_back(Obstacle::Cylinder(Eigen::Isometry3d::Identity(), 0.4, 4.0));
  PointCloud features;
  for (int a = 0; a < 120; ++a) {
    for (double z = -0.3; z <= 0.3 + 1e-9; z += 0.05) {
      const double t = 2 * kPi * a / 120;
      features.emplace_back(float(0.401 * std::cos(t)), float(0.401 * std::sin(t)), float(z));
    }
  }
  ExtractionOptions eo;
  ObjectiveMemory memory;
  const auto ex = ExtractObjectives(features, eo, &memory);
  ASSERT_TRUE(ex.ok());
  ASSERT_EQ(ex->objectives.size(), 1u);
  const ObjectivePoints& ring = ex->objectives[0];
  EXPECT_LT(ring.centre.head<2>().norm(), 0.05);  // on the axis, inside the pillar
  EXPECT_EQ(ring.points.size(), 16u);
  const CollisionWorld w = World(s);
  RobotModel robot;
  robot.cameras = {Camera{}};
  for (int side = 0; side < 8; ++side) {
    const double t = 2 * kPi * side / 8;
    const V eye(2.0 * std::cos(t), 2.0 * std::sin(t), 0);
    const Pose state(eye, Eigen::Quaterniond::FromTwoVectors(V::UnitX(), -eye));
    EXPECT_GT(PointsSeen(w, robot, state, ring), 0) << "side " << side;
    // The centre alone (what a centroid-only objective was) is inside the pillar: never seen.
    EXPECT_EQ(PointsSeen(w, robot, state, {ring.centre, {}}), 0) << "side " << side;
  }
  // The memory keeps the ring's points.
  ASSERT_EQ(memory.stored().size(), 1u);
  EXPECT_EQ(memory.stored()[0].points.size(), ring.points.size());
}

TEST(VisibilityTest, ASurfaceIsHiddenFromBehindOnPrimitivesAndOnClouds) {
  Scene prim;
  prim.obstacles.push_back(BoxAt({0.15, 0, 0}, {0.3, 2, 2}));
  Scene cloud;
  cloud.voxel_size = 0.1;
  for (double x = 0.0; x <= 0.3 + 1e-9; x += 0.05) {
    for (double y = -1; y <= 1 + 1e-9; y += 0.05) {
      for (double z = -1; z <= 1 + 1e-9; z += 0.05) cloud.obstacle_cloud.emplace_back(x, y, z);
    }
  }
  const std::vector<V> patch = Patch();
  for (const Scene* s : {&prim, &cloud}) {
    const CollisionWorld w = World(*s);
    EXPECT_EQ(SeenCount(w, CameraAt({-2, 0, 0}, V::UnitX()), patch), int(patch.size()));
    EXPECT_EQ(SeenCount(w, CameraAt({2.3, 0, 0}, -V::UnitX()), patch), 0);
  }
  EXPECT_NEAR(World(cloud).sight_tolerance(), std::sqrt(3.0) * 0.1, 1e-12);
  EXPECT_NEAR(World(prim).sight_tolerance(), kPrimitiveSightTolerance, 1e-15);
}

TEST(VisibilityTest, TheMapStagesMarginsDoNotHide) {
  // A wall cloud whose boxes the stage grows by a noise margin of 0.3 m (sigma 0.3, k 1): the
  // body keeps clear of the grown boxes, but what hides what is the voxels'.
  Scene cloud;
  cloud.voxel_size = 0.1;
  for (double y = -1; y <= 1 + 1e-9; y += 0.05) {
    for (double z = -1; z <= 1 + 1e-9; z += 0.05) cloud.obstacle_cloud.emplace_back(0.05, y, z);
  }
  MapInterpretationOptions mo;
  mo.noise_sigma = 0.3;
  CollisionWorldOptions wo;
  wo.interpretation = ResolveMapInterpretation(mo, RobotModel::Aqua2());
  const CollisionWorld w = World(cloud, wo);
  ASSERT_NEAR(w.map_report().margin, 0.3, 1e-12);
  const Camera c;
  // A point 0.25 m in front of the wall, inside the grown box but outside every voxel.
  EXPECT_TRUE(SeesPoint(w, c, CameraAt({-2, 0, 0}, V::UnitX()), V(-0.25, 0, 0)));
  EXPECT_FALSE(w.SegmentFree(V(-2, 0, 0), V(-0.25, 0, 0)));
}

// ---- conformance: the definition against a ray caster written here --------------------------

// The first parameter t in [0, 1] at which a + t (b - a) enters the primitive (shape frame
// given by `pose`), or +inf. Boxes by slabs, spheres and cylinders by their quadrics.
double EntryBox(const V& a, const V& b, const V& h) {
  double t0 = 0, t1 = 1;
  const V d = b - a;
  for (int k = 0; k < 3; ++k) {
    if (std::abs(d[k]) < 1e-15) {
      if (std::abs(a[k]) > h[k]) return INFINITY;
      continue;
    }
    double u = (-h[k] - a[k]) / d[k], w = (h[k] - a[k]) / d[k];
    if (u > w) std::swap(u, w);
    t0 = std::max(t0, u);
    t1 = std::min(t1, w);
    if (t0 > t1) return INFINITY;
  }
  return t0;
}

double EntrySphere(const V& a, const V& b, double r) {
  const V d = b - a;
  const double A = d.squaredNorm(), B = 2 * a.dot(d), C = a.squaredNorm() - r * r;
  if (C <= 0) return 0;
  const double disc = B * B - 4 * A * C;
  if (disc < 0) return INFINITY;
  const double t = (-B - std::sqrt(disc)) / (2 * A);
  return t >= 0 && t <= 1 ? t : INFINITY;
}

double EntryCylinder(const V& a, const V& b, double r, double half) {
  const V d = b - a;
  double t0 = 0, t1 = 1;
  // The slab |z| <= half.
  if (std::abs(d.z()) < 1e-15) {
    if (std::abs(a.z()) > half) return INFINITY;
  } else {
    double u = (-half - a.z()) / d.z(), w = (half - a.z()) / d.z();
    if (u > w) std::swap(u, w);
    t0 = std::max(t0, u);
    t1 = std::min(t1, w);
  }
  // The infinite cylinder x^2 + y^2 <= r^2.
  const double A = d.x() * d.x() + d.y() * d.y();
  const double B = 2 * (a.x() * d.x() + a.y() * d.y());
  const double C = a.x() * a.x() + a.y() * a.y() - r * r;
  if (A < 1e-15) {
    if (C > 0) return INFINITY;
  } else {
    const double disc = B * B - 4 * A * C;
    if (disc < 0) return INFINITY;
    t0 = std::max(t0, (-B - std::sqrt(disc)) / (2 * A));
    t1 = std::min(t1, (-B + std::sqrt(disc)) / (2 * A));
  }
  return t0 <= t1 ? t0 : INFINITY;
}

// The independent answer: in the frustum (azimuth and elevation computed here) and no primitive
// or voxel met by the sight line short of `tol` from the point. `margin` widens or narrows the
// tolerance (to find the cases on its edge).
bool CasterSees(const std::vector<Obstacle>& prims, const std::set<std::array<long, 3>>& voxels,
                double voxel, const Eigen::Isometry3d& cam, const V& p, double tol) {
  const V q = cam.inverse() * p;
  const double range = q.norm();
  if (q.x() <= 0 || range > 6.0) return false;
  if (std::abs(std::atan2(q.y(), q.x())) > kPi / 3 || std::abs(std::atan2(q.z(), q.x())) > kPi / 4)
    return false;
  const V eye = cam.translation();
  const double len = (p - eye).norm();
  if (len <= tol) return true;
  const V end = eye + (p - eye) * ((len - tol) / len);
  for (const Obstacle& o : prims) {
    const Eigen::Isometry3d inv = o.pose.inverse();
    const V a = inv * eye, b = inv * end;
    double t = INFINITY;
    if (o.type == ShapeType::kBox) t = EntryBox(a, b, 0.5 * o.size);
    if (o.type == ShapeType::kSphere) t = EntrySphere(a, b, o.radius);
    if (o.type == ShapeType::kCylinder) t = EntryCylinder(a, b, o.radius, 0.5 * o.length);
    if (std::isfinite(t)) return false;
  }
  for (const auto& k : voxels) {
    const V lo(k[0] * voxel, k[1] * voxel, k[2] * voxel);
    const V c = lo + V::Constant(0.5 * voxel);
    if (std::isfinite(EntryBox(eye - c, end - c, V::Constant(0.5 * voxel)))) return false;
  }
  return true;
}

struct Triple {
  Eigen::Isometry3d cam;
  V point;
};

// Random cameras (positions in the 8 m cube, facing near the point) and points: a third on a
// surface facing the camera (the first hit of a ray from the camera), a third on a surface found
// from elsewhere (often behind or hidden), a third in space.
std::vector<Triple> RandomTriples(Rng* rng, const CollisionWorld& w, int n) {
  const auto random_point = [&](double r) {
    return V(rng->Uniform(-r, r), rng->Uniform(-r, r), rng->Uniform(-r, r));
  };
  std::vector<Triple> out;
  while (static_cast<int>(out.size()) < n) {
    const int kind = static_cast<int>(out.size() % 3);
    const V eye = random_point(4);
    V p = random_point(3);
    if (kind < 2) {
      // Walk from a probe towards p until the first obstacle: a point on a surface it faces.
      const V probe = kind == 0 ? eye : random_point(4);
      const V d = (p - probe).normalized();
      double lo = 0, hi = 12;
      if (w.SightLineFree(probe, probe + hi * d, 0)) continue;
      for (int it = 0; it < 50; ++it) {
        const double mid = 0.5 * (lo + hi);
        (w.SightLineFree(probe, probe + mid * d, 0) ? lo : hi) = mid;
      }
      p = probe + hi * d;
    }
    out.push_back({CameraAt(eye, p - eye + 0.3 * random_point(1)), p});
  }
  return out;
}

TEST(VisibilityTest, TheDefinitionAgreesWithAnIndependentCasterOnPrimitives) {
  Rng rng(2027);
  int compared = 0, disagreements = 0, edge = 0, seen = 0, occluded = 0;
  for (int scene = 0; scene < 10; ++scene) {
    Scene s;
    for (int i = 0; i < 6; ++i) {
      Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
      pose.translation() =
          V(rng.Uniform(-2.5, 2.5), rng.Uniform(-2.5, 2.5), rng.Uniform(-2.5, 2.5));
      pose.linear() = Eigen::Quaterniond(rng.Uniform(-1, 1), rng.Uniform(-1, 1), rng.Uniform(-1, 1),
                                         rng.Uniform(-1, 1))
                          .normalized()
                          .matrix();
      const int kind = i % 3;
      if (kind == 0) {
        s.obstacles.push_back(Obstacle::Box(
            pose, V(rng.Uniform(0.01, 1.5), rng.Uniform(0.2, 1.5), rng.Uniform(0.2, 1.5))));
      } else if (kind == 1) {
        s.obstacles.push_back(Obstacle::Sphere(pose.translation(), rng.Uniform(0.1, 0.8)));
      } else {
        s.obstacles.push_back(
            Obstacle::Cylinder(pose, rng.Uniform(0.05, 0.6), rng.Uniform(0.3, 2.0)));
      }
    }
    const CollisionWorld w = World(s);
    CollisionWorldOptions tree;
    tree.candidates = CandidateIndex::kFclTree;
    const CollisionWorld w_tree = World(s, tree);
    const double tol = w.sight_tolerance();
    for (const Triple& t : RandomTriples(&rng, w, 120)) {
      const bool ours = SeesPoint(w, Camera{}, t.cam, t.point);
      EXPECT_EQ(ours, SeesPoint(w_tree, Camera{}, t.cam, t.point));  // either broadphase
      const bool theirs = CasterSees(s.obstacles, {}, 0, t.cam, t.point, tol);
      ++compared;
      seen += theirs ? 1 : 0;
      // In the frustum and hidden: what the occlusion test decides.
      occluded += !theirs && CasterSees({}, {}, 0, t.cam, t.point, tol) ? 1 : 0;
      if (ours == theirs) continue;
      // Within the stated tolerance: the caster's answer flips when the tolerance moves by 1 mm.
      if (CasterSees(s.obstacles, {}, 0, t.cam, t.point, tol + 1e-3) !=
          CasterSees(s.obstacles, {}, 0, t.cam, t.point, std::max(0.0, tol - 1e-3))) {
        ++edge;
        continue;
      }
      ++disagreements;
      ADD_FAILURE() << "ours " << ours << " caster " << theirs << " eye "
                    << t.cam.translation().transpose() << " point " << t.point.transpose();
    }
  }
  EXPECT_GE(compared, 1000);
  EXPECT_EQ(disagreements, 0) << "of " << compared << " (" << edge << " on the tolerance's edge)";
  EXPECT_LE(edge, compared / 50);
  // Both answers, and hidden points in view, are common: the comparison tests the occlusion.
  EXPECT_GE(seen, compared / 5) << seen << " seen of " << compared;
  EXPECT_GE(occluded, compared / 10) << occluded << " hidden in view of " << compared;
}

TEST(VisibilityTest, TheDefinitionAgreesWithAnIndependentCasterOnClouds) {
  Rng rng(2028);
  int compared = 0, disagreements = 0, edge = 0, seen = 0, occluded = 0;
  for (int scene = 0; scene < 5; ++scene) {
    Scene s;
    s.voxel_size = 0.1;
    std::set<std::array<long, 3>> voxels;
    // Random blobs of points: the occupancy is their voxels (no gap closing, no map stage).
    for (int blob = 0; blob < 8; ++blob) {
      const V c(rng.Uniform(-2.5, 2.5), rng.Uniform(-2.5, 2.5), rng.Uniform(-2.5, 2.5));
      const V half(rng.Uniform(0.05, 0.8), rng.Uniform(0.05, 0.8), rng.Uniform(0.05, 0.8));
      for (int k = 0; k < 600; ++k) {
        const V p =
            c + V(rng.Uniform(-1, 1), rng.Uniform(-1, 1), rng.Uniform(-1, 1)).cwiseProduct(half);
        s.obstacle_cloud.push_back(p.cast<float>());
        const Eigen::Vector3f f = s.obstacle_cloud.back();
        voxels.insert({long(std::floor(double(f.x()) / 0.1)), long(std::floor(double(f.y()) / 0.1)),
                       long(std::floor(double(f.z()) / 0.1))});
      }
    }
    CollisionWorldOptions wo;
    wo.close_single_voxel_gaps = false;
    const CollisionWorld w = World(s, wo);
    wo.candidates = CandidateIndex::kFclTree;
    const CollisionWorld w_tree = World(s, wo);
    ASSERT_EQ(w.num_voxels(), voxels.size());
    const double tol = w.sight_tolerance();
    for (const Triple& t : RandomTriples(&rng, w, 220)) {
      const bool ours = SeesPoint(w, Camera{}, t.cam, t.point);
      EXPECT_EQ(ours, SeesPoint(w_tree, Camera{}, t.cam, t.point));  // either broadphase
      const bool theirs = CasterSees({}, voxels, 0.1, t.cam, t.point, tol);
      ++compared;
      seen += theirs ? 1 : 0;
      // In the frustum and hidden: what the occlusion test decides.
      occluded += !theirs && CasterSees({}, {}, 0, t.cam, t.point, tol) ? 1 : 0;
      if (ours == theirs) continue;
      if (CasterSees({}, voxels, 0.1, t.cam, t.point, tol + 1e-3) !=
          CasterSees({}, voxels, 0.1, t.cam, t.point, std::max(0.0, tol - 1e-3))) {
        ++edge;
        continue;
      }
      ++disagreements;
    }
  }
  EXPECT_GE(compared, 1000);
  EXPECT_EQ(disagreements, 0) << "of " << compared << " (" << edge << " on the tolerance's edge)";
  EXPECT_LE(edge, compared / 50);
  // Both answers, and hidden points in view, are common: the comparison tests the occlusion.
  EXPECT_GE(seen, compared / 5) << seen << " seen of " << compared;
  EXPECT_GE(occluded, compared / 10) << occluded << " hidden in view of " << compared;
}

}  // namespace
}  // namespace aquavis
