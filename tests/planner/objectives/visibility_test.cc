// visibility.h: what a camera sees. Occluder scenes (a plate, a grate, a pillar's ring of
// features, a wall's far side) and a conformance test against a ray caster written in the tests
// (tests/property/ray_caster.h), on primitives and on voxelized clouds.
#include "aquavis/planner/visibility.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "aquavis/planner/objective_extractor.h"
#include "aquavis/planner/rng.h"
#include "ray_caster.h"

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
  EXPECT_GT(PointsSeen(World(open), robot, state, {V(0, 0, 0), patch, {}}), 0);
  EXPECT_EQ(PointsSeen(World(covered), robot, state, {V(0, 0, 0), patch, {}}), 0);
}

// A mapped wall whose face (y = 2.095) stands in the voxel layer y in [2.0, 2.1): its voxels
// reach 0.085 m in front of a feature 1 cm off the face. Cameras on the line y = 0 see the
// feature at 17 to 90 degrees to the face.
TEST(VisibilityTest, ANormalKeepsASurfacesOwnVoxelsFromHidingItFromObliqueCameras) {
  Scene wall;
  wall.voxel_size = 0.1;
  for (double x = -6; x <= 2; x += 0.05) {
    for (double z = -1; z <= 1; z += 0.05) wall.obstacle_cloud.emplace_back(x, 2.095, z);
  }
  const V p(0, 2.085, 0), n(0, 1, 0);
  Scene truth;  // the wall as it is
  truth.obstacles.push_back(BoxAt({-2, 2.245, 0}, {8, 0.3, 2}));
  Scene plated = wall;  // and with a 1 cm plate 0.3 m in front of the feature
  for (double x = -1.5; x <= 0.5; x += 0.05) {  // wide enough to cover the oblique lines
    for (double z = -0.5; z <= 0.5; z += 0.05) plated.obstacle_cloud.emplace_back(x, 1.785, z);
  }
  const CollisionWorld w = World(wall), w_plated = World(plated);
  const Camera c;
  for (const double x : {-5.0, -3.0, -1.5, 0.0}) {
    const V eye(x, 0, 0);
    const Eigen::Isometry3d cam = CameraAt(eye, p - eye);
    // Against the true face the feature is in sight from every one of these cameras ...
    EXPECT_TRUE(property::CasterSightFree(truth.obstacles, {}, 0, eye, p, 1e-3)) << x;
    // ... and with its normal the map agrees; without it the face's own voxels hide it from
    // the most oblique camera (23 degrees: the line leaves the layer 0.22 m from p, beyond the
    // 0.173 m tolerance).
    EXPECT_TRUE(SeesPoint(w, c, cam, p, n)) << x;
    if (x == -5.0) {
      EXPECT_FALSE(SeesPoint(w, c, cam, p)) << x;
    }
    // The plate hides it from every angle, with the normal or without.
    EXPECT_FALSE(SeesPoint(w_plated, c, cam, p, n)) << x;
    EXPECT_FALSE(SeesPoint(w_plated, c, cam, p)) << x;
  }
  // The untested end: tolerance / sin(angle), never more than at 15 degrees.
  EXPECT_NEAR(SightEnd(V(0, 0, 0), p, n, 0.1), 0.1, 1e-12);
  EXPECT_NEAR(SightEnd(V(-100, 2.0, 0), p, n, 0.1), 0.1 / kMinSightSine, 1e-12);
  EXPECT_NEAR(SightEnd(V(-5, 0, 0), p, V::Zero(), 0.1), 0.1, 1e-12);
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
    EXPECT_EQ(PointsSeen(w, robot, state, {ring.centre, {}, {}}), 0) << "side " << side;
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

// The independent answer (tests/property/ray_caster.h): its own entry tests and frustum.
using property::CasterSees;

struct Triple {
  Eigen::Isometry3d cam;
  V point;
  V normal = V::Zero();  ///< every other triple: a random unit normal (the rule for any normal)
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
    const V n = random_point(1);
    out.push_back({CameraAt(eye, p - eye + 0.3 * random_point(1)), p,
                   out.size() % 2 == 0 && n.norm() > 0.1 ? V(n.normalized()) : V::Zero()});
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
      const bool ours = SeesPoint(w, Camera{}, t.cam, t.point, t.normal);
      EXPECT_EQ(ours, SeesPoint(w_tree, Camera{}, t.cam, t.point, t.normal));  // either broadphase
      const bool theirs = CasterSees(s.obstacles, {}, 0, t.cam, t.point, tol, {}, t.normal);
      ++compared;
      seen += theirs ? 1 : 0;
      // In the frustum and hidden: what the occlusion test decides.
      occluded += !theirs && CasterSees({}, {}, 0, t.cam, t.point, tol) ? 1 : 0;
      if (ours == theirs) continue;
      // Within the stated tolerance: the caster's answer flips when the tolerance moves by 1 mm.
      if (CasterSees(s.obstacles, {}, 0, t.cam, t.point, tol + 1e-3, {}, t.normal) !=
          CasterSees(s.obstacles, {}, 0, t.cam, t.point, std::max(0.0, tol - 1e-3), {}, t.normal)) {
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
      const bool ours = SeesPoint(w, Camera{}, t.cam, t.point, t.normal);
      EXPECT_EQ(ours, SeesPoint(w_tree, Camera{}, t.cam, t.point, t.normal));  // either broadphase
      const bool theirs = CasterSees({}, voxels, 0.1, t.cam, t.point, tol, {}, t.normal);
      ++compared;
      seen += theirs ? 1 : 0;
      // In the frustum and hidden: what the occlusion test decides.
      occluded += !theirs && CasterSees({}, {}, 0, t.cam, t.point, tol) ? 1 : 0;
      if (ours == theirs) continue;
      if (CasterSees({}, voxels, 0.1, t.cam, t.point, tol + 1e-3, {}, t.normal) !=
          CasterSees({}, voxels, 0.1, t.cam, t.point, std::max(0.0, tol - 1e-3), {}, t.normal)) {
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
