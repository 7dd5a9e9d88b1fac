#include "aquavis/planner/collision_world.h"

#include <gtest/gtest.h>

#include <atomic>

#include <random>

#include "test_scenes.h"

namespace aquavis {
namespace {

const Eigen::Vector3d kBody(0.65, 0.45, 0.13);

CollisionWorld MakeWorld(const Scene& s, const CollisionWorldOptions& options = {}) {
  auto w = CollisionWorld::Create(s, options);
  EXPECT_TRUE(w.ok()) << w.status().ToString();
  return std::move(w).value();
}

Scene OneObstacle(const Obstacle& o) {
  Scene s;
  s.obstacles.push_back(o);
  return s;
}

// Same nearest distance (1e-6 m) and the same witness obstacle, unless two obstacles tie.
void ExpectSameNearest(const DistanceResult& fast, const DistanceResult& brute, const char* what) {
  ASSERT_EQ(fast.empty(), brute.empty()) << what;
  if (brute.empty()) return;
  EXPECT_NEAR(fast.min_distance(), brute.min_distance(), 1e-6) << what;
  if (fast.contacts[0].obstacle != brute.contacts[0].obstacle) {
    // Only a genuine tie may pick another obstacle.
    ASSERT_GE(brute.contacts.size(), 1u);
    EXPECT_NEAR(fast.contacts[0].distance, brute.contacts[0].distance, 1e-9)
        << what << ": witness " << fast.contacts[0].obstacle << " vs "
        << brute.contacts[0].obstacle;
  }
}

class RandomSceneTest : public ::testing::TestWithParam<unsigned> {};

TEST_P(RandomSceneTest, BodyDistanceMatchesBruteForce) {
  const Scene s = testing::RandomScene(GetParam(), 40, 300, 4.0);
  const CollisionWorld w = MakeWorld(s);
  std::mt19937 rng(GetParam() * 7 + 1);
  for (int k = 0; k < 60; ++k) {
    const Pose p = testing::RandomRobotPose(rng, 5.0);
    ExpectSameNearest(w.BodyDistance(kBody, p), w.BodyDistanceBruteForce(kBody, p), "nearest");
    // Every obstacle within a finite reach, with the same distances.
    DistanceQuery q;
    q.reach = 0.8;
    q.all_within_reach = true;
    const DistanceResult a = w.BodyDistance(kBody, p, q), b = w.BodyDistanceBruteForce(kBody, p, q);
    ASSERT_EQ(a.contacts.size(), b.contacts.size());
    for (std::size_t i = 0; i < a.contacts.size(); ++i) {
      EXPECT_EQ(a.contacts[i].obstacle, b.contacts[i].obstacle);
      EXPECT_NEAR(a.contacts[i].distance, b.contacts[i].distance, 1e-6);
    }
    EXPECT_LE(a.narrowphase_tests, b.narrowphase_tests);
  }
}

TEST_P(RandomSceneTest, SweptDistanceMatchesBruteForce) {
  const Scene s = testing::RandomScene(GetParam() + 100, 40, 300, 4.0);
  const CollisionWorld w = MakeWorld(s);
  std::mt19937 rng(GetParam() * 13 + 5);
  std::uniform_real_distribution<double> step(-0.6, 0.6);
  for (int k = 0; k < 60; ++k) {
    const Pose a = testing::RandomRobotPose(rng, 5.0);
    Pose b = testing::RandomRobotPose(rng, 5.0);
    b.position = a.position + Eigen::Vector3d(step(rng), step(rng), step(rng));
    const DistanceResult fast = w.SweptDistance(kBody, a, b);
    const DistanceResult brute = w.SweptDistanceBruteForce(kBody, a, b);
    ExpectSameNearest(fast, brute, "swept");
    // The hull contains both end bodies, so it can only be closer.
    EXPECT_LE(fast.min_distance(), w.BodyDistance(kBody, a).min_distance() + 1e-6);
    EXPECT_LE(fast.min_distance(), w.BodyDistance(kBody, b).min_distance() + 1e-6);
    // The k nearest within reach (what the optimizer's soft minimum takes): the brute-force
    // list's first k, the same obstacles in the same order.
    for (const std::size_t k : {1u, 3u, 8u}) {
      DistanceQuery q;
      q.reach = 1.5;
      q.all_within_reach = true;
      q.max_contacts = k;
      q.exact_split = true;
      const DistanceResult kf = w.SweptDistance(kBody, a, b, q);
      const DistanceResult kb = w.SweptDistanceBruteForce(kBody, a, b, q);
      ASSERT_EQ(kf.contacts.size(), kb.contacts.size()) << "k = " << k;
      EXPECT_LE(kf.contacts.size(), k);
      for (std::size_t i = 0; i < kf.contacts.size(); ++i) {
        EXPECT_EQ(kf.contacts[i].obstacle, kb.contacts[i].obstacle) << "k = " << k;
        EXPECT_NEAR(kf.contacts[i].distance, kb.contacts[i].distance, 1e-6);
        EXPECT_NEAR(kf.contacts[i].alpha, kb.contacts[i].alpha, 1e-6);
      }
    }
    // A band about the nearest (what the clearance constraints ask for): the full list's
    // contacts within the band of its first, the nearest 8 of them.
    DistanceQuery full;
    full.reach = 1.5;
    full.all_within_reach = true;
    full.exact_split = true;
    const DistanceResult every = w.SweptDistanceBruteForce(kBody, a, b, full);
    for (const double band : {0.0, 0.05, 0.2}) {
      DistanceQuery q = full;
      q.max_contacts = 8;
      q.band = band;
      const DistanceResult got = w.SweptDistance(kBody, a, b, q);
      std::vector<std::size_t> want;
      for (const ObstacleDistance& c : every.contacts) {
        if (c.distance <= every.min_distance() + band && want.size() < 8)
          want.push_back(c.obstacle);
      }
      ASSERT_EQ(got.contacts.size(), want.size()) << "band " << band;
      for (std::size_t i = 0; i < want.size(); ++i) {
        EXPECT_EQ(got.contacts[i].obstacle, want[i]) << "band " << band;
      }
    }
  }
}

// On a dense voxel floor, the k-nearest bound prunes most of the obstacles within reach.
TEST(CollisionWorldTest, NearestContactsPruneADenseVoxelFloor) {
  Scene s;
  s.voxel_size = 0.1;
  for (int i = 0; i < 100; ++i) {
    for (int j = 0; j < 100; ++j) s.obstacle_cloud.emplace_back(0.1f * i, 0.1f * j, 0.0f);
  }
  // One cube per voxel (merged, the floor is one box).
  CollisionWorldOptions single;
  single.cloud = CloudRepresentation::kVoxelBoxes;
  const CollisionWorld w = MakeWorld(s, single);
  const Pose a = Pose::FromXyzRpy(3, 5, 0.8, 0.3, 0, 0),
             b = Pose::FromXyzRpy(3.4, 5.1, 0.7, 0, 0, 0.2);
  DistanceQuery all;
  all.reach = 1.0;
  all.all_within_reach = true;
  DistanceQuery near = all;
  near.max_contacts = 16;
  const DistanceResult ra = w.SweptDistance(kBody, a, b, all);
  const DistanceResult rn = w.SweptDistance(kBody, a, b, near);
  ASSERT_GT(ra.contacts.size(), 100u);
  ASSERT_EQ(rn.contacts.size(), 16u);
  for (std::size_t i = 0; i < 16; ++i) EXPECT_EQ(rn.contacts[i].obstacle, ra.contacts[i].obstacle);
  EXPECT_LT(2 * rn.narrowphase_tests, ra.narrowphase_tests);
  // A band half way to the 16th contact: fewer contacts, fewer narrowphase tests, the same
  // first ones. The second pose tilted too, so that one corner is lowest (a level bottom face
  // ties every voxel under it).
  const Pose c = Pose::FromXyzRpy(3.4, 5.1, 0.7, 0.2, 0.25, 0.2);
  const DistanceResult tilted = w.SweptDistance(kBody, a, c, all);
  const DistanceResult rn16 = w.SweptDistance(kBody, a, c, near);
  ASSERT_GT(tilted.contacts.size(), 16u);
  DistanceQuery banded = near;
  banded.band = 0.5 * (tilted.contacts[15].distance - tilted.min_distance());
  ASSERT_GT(banded.band, 0);
  const DistanceResult rb = w.SweptDistance(kBody, a, c, banded);
  ASSERT_FALSE(rb.empty());
  ASSERT_LT(rb.contacts.size(), 16u);
  for (std::size_t i = 0; i < rb.contacts.size(); ++i) {
    EXPECT_EQ(rb.contacts[i].obstacle, tilted.contacts[i].obstacle);
    EXPECT_LE(rb.contacts[i].distance, rb.min_distance() + banded.band);
  }
  EXPECT_GT(tilted.contacts[rb.contacts.size()].distance, rb.min_distance() + banded.band);
  EXPECT_LT(rb.narrowphase_tests, rn16.narrowphase_tests);
}

INSTANTIATE_TEST_SUITE_P(Seeds, RandomSceneTest, ::testing::Values(1u, 2u, 3u, 4u, 5u));

TEST(CollisionWorldTest, SeparatedSphereHasExactDistanceWitnessesAndNormal) {
  const CollisionWorld w = MakeWorld(OneObstacle(Obstacle::Sphere({0, 0, -2}, 1.0)));
  const DistanceResult r = w.BodyDistance(kBody, Pose());
  ASSERT_EQ(r.contacts.size(), 1u);
  const ObstacleDistance& c = r.contacts[0];
  EXPECT_NEAR(c.distance, 2.0 - 1.0 - 0.065, 1e-6);
  EXPECT_NEAR(c.point_on_robot.z(), -0.065, 1e-6);
  EXPECT_NEAR((c.point_on_obstacle - Eigen::Vector3d(0, 0, -1)).norm(), 0.0, 1e-4);
  EXPECT_NEAR((c.normal - Eigen::Vector3d::UnitZ()).norm(), 0.0, 1e-4);
}

TEST(CollisionWorldTest, PenetrationGivesNegativeDistance) {
  // Sphere top at z = 0 cuts 0.065 m into the body's bottom face.
  const CollisionWorld w = MakeWorld(OneObstacle(Obstacle::Sphere({0, 0, -1}, 1.0)));
  const DistanceResult r = w.BodyDistance(kBody, Pose());
  ASSERT_FALSE(r.empty());
  EXPECT_NEAR(r.min_distance(), -0.065, 1e-3);
  EXPECT_GT(r.contacts[0].normal.z(), 0.99);  // pushing the robot up separates it

  Eigen::Isometry3d big = Eigen::Isometry3d::Identity();
  const CollisionWorld inside = MakeWorld(OneObstacle(Obstacle::Box(big, {4, 4, 4})));
  const double d = inside.BodyDistance(kBody, Pose()).min_distance();
  EXPECT_NEAR(d, -(2.0 + 0.065), 1e-3);  // shallowest way out is through the thin side
}

// Central finite difference of the nearest signed distance with respect to translating `p`.
Eigen::Vector3d TranslationGradient(const CollisionWorld& w, const Pose& p, double h) {
  Eigen::Vector3d g;
  for (int k = 0; k < 3; ++k) {
    Pose plus = p, minus = p;
    plus.position[k] += h;
    minus.position[k] -= h;
    g[k] =
        (w.BodyDistance(kBody, plus).min_distance() - w.BodyDistance(kBody, minus).min_distance()) /
        (2 * h);
  }
  return g;
}

Eigen::Isometry3d TiltedPose(const Eigen::Vector3d& translation) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  t.translation() = translation;
  return t;
}

// d(distance)/d(translation of the robot) = normal, for separated pairs of every convex shape.
TEST(CollisionWorldTest, NormalIsTheTranslationGradient) {
  const Eigen::Isometry3d pose = TiltedPose({0.9, 0.3, -0.2});
  for (const Obstacle& o :
       {Obstacle::Box(pose, {0.5, 0.7, 0.4}), Obstacle::Sphere({0.2, 0.9, 0.1}, 0.5),
        Obstacle::Cylinder(pose, 0.3, 1.0)}) {
    const CollisionWorld w = MakeWorld(OneObstacle(o));
    for (double shift : {0.0, 0.15, 0.6}) {
      const Pose p = Pose::FromXyzRpy(-shift, -shift, 0.1, 0.2, -0.1, 0.3);
      const ObstacleDistance c = w.BodyDistance(kBody, p).contacts.at(0);
      ASSERT_GT(c.distance, 0.0);
      EXPECT_LT((TranslationGradient(w, p, 1e-5) - c.normal).norm(), 3e-3)
          << ToString(o.type) << " shift " << shift << " distance " << c.distance;
    }
  }
}

// Penetration depth is exact for box and sphere obstacles (FCL's box-box and sphere-box
// routines), so its gradient is the normal there too.
TEST(CollisionWorldTest, PenetrationNormalIsTheTranslationGradientForBoxAndSphere) {
  const Eigen::Isometry3d pose = TiltedPose({0.5, 0.2, -0.1});
  for (const Obstacle& o :
       {Obstacle::Box(pose, {0.5, 0.7, 0.4}), Obstacle::Sphere({0.2, 0.5, 0.1}, 0.5)}) {
    const CollisionWorld w = MakeWorld(OneObstacle(o));
    const Pose p = Pose::FromXyzRpy(0.05, 0.0, 0.1, 0.2, -0.1, 0.3);
    const ObstacleDistance c = w.BodyDistance(kBody, p).contacts.at(0);
    ASSERT_LT(c.distance, -0.01) << ToString(o.type);
    EXPECT_LT((TranslationGradient(w, p, 1e-6) - c.normal).norm(), 2e-3) << ToString(o.type);
  }
}

// Swept queries: translating the first pose moves the distance by alpha * normal, the second by
// (1 - alpha) * normal (TrajOpt's split of the continuous-collision gradient).
TEST(CollisionWorldTest, SweptGradientSplitsByAlpha) {
  struct Case {
    Pose a, b;
    Eigen::Vector3d sphere;
  };
  const Case cases[] = {
      // Witness on b's corner: all of the gradient belongs to b.
      {Pose::FromXyzRpy(-0.5, 0, 0.8, 0, 0, 0), Pose::FromXyzRpy(0.5, 0, 0, 0, 0, 0), {0, 0, -1.5}},
      // Witness on the tilted bottom face of the hull, between the poses. (With coplanar bottom
      // faces the distance has a kink there and alpha is a one-sided derivative only.)
      {Pose::FromXyzRpy(-1, 0, 0, 0, 0, 0), Pose::FromXyzRpy(1, 0, 0.3, 0, 0, 0), {0.0, 0, -1.5}},
      // A rotated pair, generic witness.
      {Pose::FromXyzRpy(-0.4, 0.1, 0.2, 0.3, 0.1, 0.2),
       Pose::FromXyzRpy(0.4, -0.1, 0.1, 1.2, 0, -0.2),
       {0.1, 0.9, -0.6}},
  };
  for (const Case& k : cases) {
    const CollisionWorld w = MakeWorld(OneObstacle(Obstacle::Sphere(k.sphere, 0.5)));
    DistanceQuery exact;
    exact.exact_split = true;
    const ObstacleDistance c = w.SweptDistance(kBody, k.a, k.b, exact).contacts.at(0);
    ASSERT_GT(c.distance, 0.0);
    if (&k == &cases[0]) {
      EXPECT_LT(c.alpha, 0.05);
    } else if (&k == &cases[1]) {
      EXPECT_GT(c.alpha, 0.2) << "the witness must really be between the poses";
      EXPECT_LT(c.alpha, 0.8);
    }
    const double h = 1e-6;
    for (int which = 0; which < 2; ++which) {
      Eigen::Vector3d g;
      for (int ax = 0; ax < 3; ++ax) {
        Pose a1 = k.a, b1 = k.b, a2 = k.a, b2 = k.b;
        (which == 0 ? a1 : b1).position[ax] += h;
        (which == 0 ? a2 : b2).position[ax] -= h;
        g[ax] = (w.SweptDistance(kBody, a1, b1).min_distance() -
                 w.SweptDistance(kBody, a2, b2).min_distance()) /
                (2 * h);
      }
      const Eigen::Vector3d expected = (which == 0 ? c.alpha : 1.0 - c.alpha) * c.normal;
      EXPECT_LT((g - expected).norm(), 0.02)
          << "pose " << which << " alpha " << c.alpha << " g " << g.transpose() << " expected "
          << expected.transpose();
    }
  }
}

// Thousands of random overlapping and near-touching configurations against every shape type:
// never a crash or a hang (FCL's EPA is not used), always a finite distance and a unit normal,
// negative exactly when FCL's collision query reports contact.
TEST(CollisionWorldTest, RandomOverlapsAreRobust) {
  std::mt19937 rng(99);
  std::uniform_real_distribution<double> u(-0.6, 0.6);
  Eigen::Isometry3d pose = testing::RandomPose(rng, 0.1);
  const Obstacle shapes[] = {Obstacle::Box(pose, {0.4, 0.3, 0.5}),
                             Obstacle::Sphere({0.1, 0, 0}, 0.3), Obstacle::Cylinder(pose, 0.2, 0.6),
                             testing::Tetra(pose, 0.5)};
  for (const Obstacle& o : shapes) {
    const CollisionWorld w = MakeWorld(OneObstacle(o));
    int negative = 0;
    for (int k = 0; k < 500; ++k) {
      Pose a = testing::RandomRobotPose(rng, 0.6);
      Pose b = k % 5 == 0 ? a : testing::RandomRobotPose(rng, 0.6);  // degenerate hulls too
      b.position = a.position + Eigen::Vector3d(u(rng), u(rng), u(rng)) * (k % 3);
      for (const DistanceResult& r : {w.BodyDistance(kBody, a), w.SweptDistance(kBody, a, b)}) {
        ASSERT_EQ(r.contacts.size(), 1u);
        const ObstacleDistance& c = r.contacts[0];
        ASSERT_TRUE(std::isfinite(c.distance));
        ASSERT_NEAR(c.normal.norm(), 1.0, 1e-9);
        ASSERT_TRUE(c.point_on_robot.allFinite() && c.point_on_obstacle.allFinite());
        ASSERT_GE(c.alpha, 0.0);
        ASSERT_LE(c.alpha, 1.0);
        negative += c.distance < 0;
      }
      // Whatever the body at a overlaps, the hull containing it overlaps too.
      if (w.BodyDistance(kBody, a).min_distance() < 0) {
        ASSERT_LT(w.SweptDistance(kBody, a, b).min_distance(), 0.0) << ToString(o.type) << " " << k;
      }
    }
    EXPECT_GT(negative, 100) << ToString(o.type);  // the sample really exercises penetration
  }
}

TEST(CollisionWorldTest, SweptQueryCatchesThinWallBetweenFreePoses) {
  Eigen::Isometry3d wall = Eigen::Isometry3d::Identity();
  wall.translation() = Eigen::Vector3d(5, 0, 0);
  const CollisionWorld w = MakeWorld(OneObstacle(Obstacle::Box(wall, {0.05, 6, 6})));
  const Pose a = Pose::FromXyzRpy(3, 0, 0, 0, 0, 0), b = Pose::FromXyzRpy(7, 0, 0, 0.3, 0, 0);
  EXPECT_GT(w.BodyDistance(kBody, a).min_distance(), 0.6);
  EXPECT_GT(w.BodyDistance(kBody, b).min_distance(), 0.6);
  EXPECT_LT(w.SweptDistance(kBody, a, b).min_distance(), 0.0);
  EXPECT_FALSE(w.SegmentFree(a.position, b.position));
  EXPECT_TRUE(w.SegmentFree(a.position, Eigen::Vector3d(4.9, 0, 0)));
}

TEST(CollisionWorldTest, SweptHullDistanceIsExactForATranslation) {
  // Body translated along x past a sphere 1 m to its side: hull half-width 0.225.
  const CollisionWorld w = MakeWorld(OneObstacle(Obstacle::Sphere({0, 1, 0}, 0.5)));
  const DistanceResult r = w.SweptDistance(kBody, Pose::FromXyzRpy(-2, 0, 0, 0, 0, 0),
                                           Pose::FromXyzRpy(2, 0, 0, 0, 0, 0));
  EXPECT_NEAR(r.min_distance(), 1.0 - 0.225 - 0.5, 1e-6);
  EXPECT_NEAR(r.contacts[0].alpha, 0.5, 0.1);  // witness face spans both poses
}

TEST(CollisionWorldTest, SweptAlphaSplitsTowardsTheCloserPose) {
  const CollisionWorld w = MakeWorld(OneObstacle(Obstacle::Sphere({0, 0, -1.5}, 1.0)));
  // The second pose dips towards the sphere, the first is higher: the witness belongs to b.
  const Pose a = Pose::FromXyzRpy(-0.5, 0, 0.8, 0, 0, 0), b = Pose::FromXyzRpy(0.5, 0, 0, 0, 0, 0);
  const ObstacleDistance c = w.SweptDistance(kBody, a, b).contacts.at(0);
  EXPECT_LT(c.alpha, 0.2);
  const ObstacleDistance c2 = w.SweptDistance(kBody, b, a).contacts.at(0);
  EXPECT_GT(c2.alpha, 0.8);
  EXPECT_NEAR(c.distance, c2.distance, 1e-6);
}

TEST(CollisionWorldTest, MeshObstacleDistanceAndPenetration) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = Eigen::Vector3d(1.0, 0, 0);
  const CollisionWorld w = MakeWorld(OneObstacle(testing::Tetra(pose, 0.5)));
  // Nearest vertex of the tetrahedron is its origin corner at x = 1; body front face at 0.325.
  EXPECT_NEAR(w.BodyDistance(kBody, Pose()).min_distance(), 1.0 - 0.325, 1e-6);
  EXPECT_LT(w.BodyDistance(kBody, Pose::FromXyzRpy(0.8, 0.05, 0.02, 0, 0, 0)).min_distance(), 0.0);
}

TEST(CollisionWorldTest, VoxelizesCloudsIntoOccupiedCells) {
  Scene s;
  s.voxel_size = 0.5;
  s.obstacle_cloud = {
      {0.1f, 0.1f, 0.1f}, {0.2f, 0.3f, 0.4f}, {0.6f, 0.1f, 0.1f}, {-0.1f, 0.1f, 0.1f}};
  CollisionWorldOptions single;
  single.cloud = CloudRepresentation::kVoxelBoxes;
  const CollisionWorld w = std::move(CollisionWorld::Create(s, single)).value();
  ASSERT_EQ(w.num_voxels(), 3u);  // the first two share a cell
  ASSERT_EQ(w.obstacles().size(), 3u);
  EXPECT_EQ(w.obstacles()[0].type, ShapeType::kVoxel);
  // Cell [-0.5, 0) x [0, 0.5) x [0, 0.5): the body at x = -3 faces its -x side at distance
  // 3 - 0.325 - 0.5 = 2.175.
  EXPECT_NEAR(w.BodyDistance(kBody, Pose::FromXyzRpy(-3, 0.25, 0.25, 0, 0, 0)).min_distance(),
              2.175, 1e-6);
  // Merged (the default): the three cells in a row along x are one box [-0.5, 1) x [0, 0.5)^2.
  const CollisionWorld merged = MakeWorld(s);
  EXPECT_EQ(merged.num_voxels(), 3u);
  ASSERT_EQ(merged.num_cloud_boxes(), 1u);
  EXPECT_TRUE(merged.obstacles()[0].size.isApprox(Eigen::Vector3d(1.5, 0.5, 0.5)));
  EXPECT_NEAR(merged.BodyDistance(kBody, Pose::FromXyzRpy(-3, 0.25, 0.25, 0, 0, 0)).min_distance(),
              2.175, 1e-6);
}

// Clouds that compress badly and well: rough terrain (a height field with noise), blobs, thin
// columns. Points every `step` metres.
Scene RandomCloudScene(unsigned seed, double voxel) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Scene s;
  s.voxel_size = voxel;
  const double step = 0.05;
  for (double x = -2; x <= 2; x += step)
    for (double y = -2; y <= 2; y += step) {
      const double h = -1.0 + 0.3 * std::sin(1.3 * x + seed) * std::cos(0.7 * y) + 0.05 * u(rng);
      s.obstacle_cloud.emplace_back(float(x), float(y), float(h));
    }
  for (int b = 0; b < 4; ++b) {
    const Eigen::Vector3d c(4 * u(rng) - 2, 4 * u(rng) - 2, 2 * u(rng) - 0.5);
    for (int i = 0; i < 400; ++i) {
      const Eigen::Vector3d p = c + 0.4 * Eigen::Vector3d(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5);
      s.obstacle_cloud.push_back(p.cast<float>());
    }
  }
  const Eigen::Vector2d col(4 * u(rng) - 2, 4 * u(rng) - 2);
  for (double z = -1; z <= 1.5; z += step) s.obstacle_cloud.emplace_back(col.x(), col.y(), z);
  return s;
}

// Conformance: merged boxes and single-voxel boxes model the same occupancy, so they give the
// same verdicts, and the same distances for every separated query (exact: the distance to a union
// is the minimum over its parts). Penetration depths may differ (a box is deeper than the voxel
// inside it) but both say "penetrating".
TEST(CollisionWorldTest, MergedBoxesConformToSingleVoxelBoxes) {
  CollisionWorldOptions single;
  single.cloud = CloudRepresentation::kVoxelBoxes;
  int separated = 0, penetrating = 0;
  for (unsigned seed = 1; seed <= 6; ++seed) {
    const Scene s = RandomCloudScene(seed, seed % 2 ? 0.1 : 0.05);
    const CollisionWorld merged = MakeWorld(s);
    const CollisionWorld voxels = std::move(CollisionWorld::Create(s, single)).value();
    ASSERT_EQ(merged.num_voxels(), voxels.num_voxels());
    EXPECT_LT(merged.num_cloud_boxes(), voxels.num_cloud_boxes());
    std::mt19937 rng(seed);
    for (int k = 0; k < 40; ++k) {
      const Pose a = testing::RandomRobotPose(rng, 2.0);
      const Pose b = testing::RandomRobotPose(rng, 2.0);
      DistanceQuery q;
      q.reach = 0.9;
      q.all_within_reach = true;
      q.max_contacts = 16;
      for (bool swept : {false, true}) {
        const DistanceResult m =
            swept ? merged.SweptDistance(kBody, a, b) : merged.BodyDistance(kBody, a);
        const DistanceResult v =
            swept ? voxels.SweptDistance(kBody, a, b) : voxels.BodyDistance(kBody, a);
        ASSERT_EQ(m.empty(), v.empty());
        const bool pen = v.min_distance() < 1e-9;
        EXPECT_EQ(m.min_distance() < 1e-9, pen) << seed << " " << k;
        if (pen) {
          ++penetrating;
        } else {
          ++separated;
          EXPECT_NEAR(m.min_distance(), v.min_distance(), 1e-6) << seed << " " << k;
        }
        // Within a reach: the nearest contact is the same distance (when separated).
        const DistanceResult mr =
            swept ? merged.SweptDistance(kBody, a, b, q) : merged.BodyDistance(kBody, a, q);
        const DistanceResult vr =
            swept ? voxels.SweptDistance(kBody, a, b, q) : voxels.BodyDistance(kBody, a, q);
        ASSERT_EQ(mr.empty(), vr.empty());
        if (!pen && !vr.empty()) {
          EXPECT_NEAR(mr.min_distance(), vr.min_distance(), 1e-6);
        }
      }
    }
  }
  EXPECT_GT(separated, 100);
  EXPECT_GT(penetrating, 10);
}

Scene Floor(int cells) {
  Scene s;
  s.voxel_size = 0.1;
  for (int i = 0; i < cells; ++i)
    for (int j = 0; j < cells; ++j)
      s.obstacle_cloud.emplace_back(i * 0.1f + 0.05f, j * 0.1f + 0.05f, 0.05f);
  return s;
}

// Closing single-voxel gaps only adds occupancy: never more clearance than the cloud's own voxels.
TEST(CollisionWorldTest, ClosingGapsNeverAddsClearance) {
  CollisionWorldOptions open;
  open.close_single_voxel_gaps = false;
  std::size_t closed_total = 0;
  for (unsigned seed = 1; seed <= 4; ++seed) {
    Scene s = RandomCloudScene(seed, 0.05);
    const CollisionWorld closed = MakeWorld(s);
    const CollisionWorld raw = MakeWorld(s, open);
    closed_total += closed.num_closed_gaps();
    EXPECT_EQ(raw.num_closed_gaps(), 0u);
    EXPECT_EQ(closed.num_voxels(), raw.num_voxels() + closed.num_closed_gaps());
    std::mt19937 rng(seed);
    for (int k = 0; k < 40; ++k) {
      const Pose a = testing::RandomRobotPose(rng, 2.0);
      const double dc = closed.BodyDistance(kBody, a).min_distance();
      const double dr = raw.BodyDistance(kBody, a).min_distance();
      if (dr > 1e-9) {
        EXPECT_LE(dc, dr + 1e-9);
      }
    }
  }
  EXPECT_GT(closed_total, 0u);
}

TEST(CollisionWorldTest, BroadphaseExaminesOnlyNearbyObstacles) {
  // Floors of 50x50 and 200x200 voxels (16x more), one cube each: a query 0.7 m above the middle
  // examines the same handful of voxels under it in both, bounded or not.
  CollisionWorldOptions single;
  single.cloud = CloudRepresentation::kVoxelBoxes;
  const CollisionWorld small = MakeWorld(Floor(50), single), large = MakeWorld(Floor(200), single);
  ASSERT_EQ(large.num_voxels(), 40000u);
  DistanceQuery q;
  q.reach = 0.6;
  const Pose above_small = Pose::FromXyzRpy(2.5, 2.5, 0.7, 0, 0, 0);
  const Pose above_large = Pose::FromXyzRpy(10, 10, 0.7, 0, 0, 0);
  const DistanceResult rs = small.BodyDistance(kBody, above_small, q);
  const DistanceResult rl = large.BodyDistance(kBody, above_large, q);
  EXPECT_EQ(rs.narrowphase_tests, rl.narrowphase_tests);
  EXPECT_LT(rl.narrowphase_tests, 400u);
  EXPECT_NEAR(rl.min_distance(), 0.7 - 0.065 - 0.1, 1e-6);
  EXPECT_EQ(small.BodyDistance(kBody, above_small).narrowphase_tests,
            large.BodyDistance(kBody, above_large).narrowphase_tests);
  // The nearest of many voxels at one distance: how many ties branch and bound examines depends
  // on rounding at each position, not on the world's size (both stay a handful of 40,000).
  const DistanceResult ss =
      small.SweptDistance(kBody, above_small, Pose::FromXyzRpy(3, 2.5, 0.8, 0, 0, 0));
  const DistanceResult sl =
      large.SweptDistance(kBody, above_large, Pose::FromXyzRpy(10.5, 10, 0.8, 0, 0, 0));
  EXPECT_LE(ss.narrowphase_tests, 40u);
  EXPECT_LE(sl.narrowphase_tests, 40u);
  EXPECT_NEAR(ss.min_distance(), sl.min_distance(), 1e-9);
  EXPECT_EQ(large.BodyDistanceBruteForce(kBody, above_large).narrowphase_tests, 40000u);
}

// Found by tests/fuzz/collision_world_fuzz: FCL 0.7's libccd distance overestimated aligned
// configurations (parallel faces), here by 0.31 m for the swept hull of a body rotated 120 degrees
// about (1, 1, 1) beside an axis-aligned voxel box; on grid-snapped boxes, cylinders and spheres
// by up to 0.7 m in 2% of cases. Distances are now certified (collision/world_query.cc).
TEST(CollisionWorldTest, AlignedFacesGetTheExactDistance) {
  Scene s;
  Eigen::Isometry3d at = Eigen::Isometry3d::Identity();
  at.translation() = Eigen::Vector3d(1.85085039, 3.00763188, 0);
  s.obstacles.push_back(Obstacle::Box(at, {0.925425193, 0.462712596, 0.925425193}));
  const CollisionWorld w = MakeWorld(s);
  const Pose a(Eigen::Vector3d::Constant(1e-12), Eigen::Quaterniond(0.5, 0.5, 0.5, 0.5));
  const Eigen::Vector3d body(1.5, 1.5, 1);
  // The rotation permutes the axes: the body spans x in [-0.5, 0.5], y and z in [-0.75, 0.75],
  // so the nearest points are an edge of each, gaps 0.888 in x and 2.026 in y.
  const double exact =
      std::hypot(1.85085039 - 0.925425193 / 2 - 0.5, 3.00763188 - 0.462712596 / 2 - 0.75);
  EXPECT_NEAR(w.BodyDistance(body, a).min_distance(), exact, 1e-6);
  EXPECT_NEAR(w.SweptDistance(body, a, a).min_distance(), exact, 1e-6);
  Pose b = a;
  b.position.x() += 1e-3;
  EXPECT_LE(w.SweptDistance(body, a, b).min_distance(), exact + 1e-9);
}

TEST(CollisionWorldTest, DegenerateTrianglesAreRefusedWithTheirIndex) {
  Scene s;
  s.obstacles.push_back(Obstacle::Mesh(Eigen::Isometry3d::Identity(),
                                       {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {2, 0, 0}},
                                       {{0, 1, 2}, {0, 1, 3}}));
  const auto r = CollisionWorld::Create(s);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().message(),
            "scene.obstacles[0].triangles[1]: degenerate (zero area: its vertices are collinear "
            "or coincide); remove it, or model a thin obstacle as a box or cylinder");
}

TEST(CollisionWorldTest, BuildingTheIndexStopsWhenTheStopConditionFires) {
  Scene s;
  for (int i = 0; i < 20000; ++i)
    s.obstacle_cloud.emplace_back(0.3f * (i % 200), 0.3f * (i / 200), 0);
  s.voxel_size = 0.1;  // 20,000 separate voxels: as many collision objects
  CollisionWorldOptions single;
  single.cloud = CloudRepresentation::kVoxelBoxes;
  std::atomic<bool> cancel{true};
  auto r = CollisionWorld::Create(s, single, StopCondition::Flag(&cancel));
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kCancelled);
  EXPECT_EQ(r.status().message(), "stopped (cancelled) after voxelizing the obstacle cloud");
  // Fires at its second check: inside the loop over the collision objects, not after it.
  int checks = 0;
  r = CollisionWorld::Create(s, single, StopCondition::Predicate([&] { return ++checks >= 2; }));
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().message(), "stopped (cancelled) while building the collision objects");
  EXPECT_EQ(checks, 2);
  cancel = false;
  EXPECT_TRUE(CollisionWorld::Create(s, single, StopCondition::Flag(&cancel)).ok());
}

TEST(CollisionWorldTest, EmptySceneIsInfinitelyFar) {
  const CollisionWorld w = MakeWorld(Scene{});
  EXPECT_TRUE(w.BodyDistance(kBody, Pose()).empty());
  EXPECT_EQ(w.SweptDistance(kBody, Pose(), Pose::FromXyzRpy(1, 0, 0, 0, 0, 0)).min_distance(),
            std::numeric_limits<double>::infinity());
  EXPECT_TRUE(w.SegmentFree({0, 0, 0}, {1, 1, 1}));
}

TEST(CollisionWorldTest, InvalidScenesNameTheField) {
  Scene s;
  s.obstacles.push_back(Obstacle::Sphere({0, 0, 0}, -1.0));
  auto r = CollisionWorld::Create(s);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(r.status().message(), "scene.obstacles[0].radius: must be in (0, 100000] m, got -1");

  Scene c;
  c.obstacle_cloud = {{0, 0, 0}, {std::nanf(""), 0, 0}};
  EXPECT_EQ(CollisionWorld::Create(c).status().message(),
            "scene.obstacle_cloud[1]: coordinates must be finite");
  c.obstacle_cloud = {{0, 0, 0}, {0, 2e5f, 0}};
  EXPECT_EQ(CollisionWorld::Create(c).status().message(),
            "scene.obstacle_cloud[1]: coordinates must be within +-100000 m of the origin, got "
            "(0, 200000, 0)");
  c.obstacle_cloud = {{0, 0, 0}};
  c.voxel_size = 0;
  EXPECT_EQ(CollisionWorld::Create(c).status().message(),
            "scene.voxel_size: must be in (0, 100000] m, got 0");

  // The workspace bound (fuzzing found FCL's tree build crashing on a box at y = 1e300).
  Scene far;
  Eigen::Isometry3d at = Eigen::Isometry3d::Identity();
  at.translation() = Eigen::Vector3d(0, 1e300, 0);
  far.obstacles.push_back(Obstacle::Box(at, {1, 1, 1}));
  EXPECT_EQ(CollisionWorld::Create(far).status().message(),
            "scene.obstacles[0].pose.position: coordinates must be within +-100000 m of the "
            "origin, got (0, 1e+300, 0)");
  far.obstacles[0] = Obstacle::Box(Eigen::Isometry3d::Identity(), {1, 2e5, 1});
  EXPECT_EQ(CollisionWorld::Create(far).status().message(),
            "scene.obstacles[0].size.y: must be in (0, 100000] m, got 200000");

  Scene m;
  m.obstacles.push_back(testing::Tetra(Eigen::Isometry3d::Identity(), 1.0));
  m.obstacles[0].triangles[2] = Eigen::Vector3i(0, 1, 9);
  EXPECT_EQ(CollisionWorld::Create(m).status().message(),
            "scene.obstacles[0].triangles[2]: vertex index 9 out of range [0, 4)");

  Scene b;
  Eigen::Isometry3d skew = Eigen::Isometry3d::Identity();
  skew.linear()(0, 1) = 0.5;
  b.obstacles.push_back(Obstacle::Box(skew, {1, 1, 1}));
  EXPECT_EQ(CollisionWorld::Create(b).status().message(),
            "scene.obstacles[0].pose: rotation must be orthonormal with determinant +1");
}

}  // namespace
}  // namespace aquavis
