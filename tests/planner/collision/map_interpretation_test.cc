// The map-interpretation stage (planner/include/aquavis/planner/map_interpretation.h): each step
// alone on clouds made here, then through VoxelizeCloud, the collision world and the planner.
#include "aquavis/planner/map_interpretation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "aquavis/planner/collision_world.h"
#include "aquavis/planner/planner.h"
#include "aquavis/planner/rng.h"
#include "collision/map_stage.h"
#include "collision/voxel_boxes.h"

namespace aquavis {
namespace {

using internal::VoxelKey;

constexpr double kV = 0.1;
constexpr double kPi = 3.14159265358979323846;

// A vertical wall in the plane through `origin` spanned by `along` (horizontal) and z, `width` x
// `height` metres, sampled every `spacing`; samples for which `cut` is true are left out.
template <typename Cut>
PointCloud Wall(const Eigen::Vector3d& origin, const Eigen::Vector3d& along, double width,
                double height, double spacing, Cut cut) {
  PointCloud c;
  for (double u = 0; u <= width + 1e-9; u += spacing) {
    for (double z = 0; z <= height + 1e-9; z += spacing) {
      if (cut(u, z)) continue;
      c.push_back((origin + u * along + z * Eigen::Vector3d::UnitZ()).cast<float>());
    }
  }
  return c;
}

PointCloud Plane(double spacing) {
  return Wall({0.013, 0.021, 0.017}, Eigen::Vector3d::UnitX(), 4, 3, spacing,
              [](double, double) { return false; });
}

// The occupied voxels: the boxes' and the rims'.
std::set<VoxelKey> Keys(const internal::VoxelBoxes& b) {
  std::set<VoxelKey> s;
  for (const auto* list : {&b.boxes, &b.rim_boxes}) {
    for (const internal::VoxelBox& x : *list) {
      for (std::int64_t i = x.lo[0]; i <= x.hi[0]; ++i)
        for (std::int64_t j = x.lo[1]; j <= x.hi[1]; ++j)
          for (std::int64_t k = x.lo[2]; k <= x.hi[2]; ++k) s.insert({i, j, k});
    }
  }
  return s;
}

VoxelKey KeyOf(const Eigen::Vector3d& p) {
  return {static_cast<std::int64_t>(std::floor(p.x() / kV)),
          static_cast<std::int64_t>(std::floor(p.y() / kV)),
          static_cast<std::int64_t>(std::floor(p.z() / kV))};
}

MapInterpretation On() {
  MapInterpretationOptions o;
  return ResolveMapInterpretation(o, RobotModel::Aqua2());
}

TEST(MapInterpretationTest, TheLosslessSpanIsTheSmallestExtentPlusTwoClearances) {
  EXPECT_NEAR(LosslessHoleSpan(RobotModel::Aqua2()), 0.13 + 2 * 0.6, 1e-12);
  const MapInterpretation m = On();
  EXPECT_TRUE(m.enabled);
  EXPECT_NEAR(m.hole_span, 1.33, 1e-12);
  MapInterpretationOptions off;
  off.enabled = false;
  EXPECT_FALSE(ResolveMapInterpretation(off, RobotModel::Aqua2()).enabled);
}

TEST(MapInterpretationTest, SpacingIsMeasuredDenseAndSparse) {
  for (double s : {0.03, 0.05, 0.25, 0.3}) {
    StatusOr<internal::VoxelBoxes> b = internal::VoxelizeCloud(Plane(s), kV, true, true, On());
    ASSERT_TRUE(b.ok());
    EXPECT_NEAR(b->report.spacing, s, 0.35 * s) << "spacing " << s;
  }
}

TEST(MapInterpretationTest, AStrayPointIsDroppedAndCounted) {
  PointCloud c = Plane(0.05);
  const std::size_t stray = c.size();
  c.emplace_back(2.0f, -1.5f, 1.5f);  // 1.5 m in front of the wall
  StatusOr<internal::VoxelBoxes> b = internal::VoxelizeCloud(c, kV, true, true, On());
  ASSERT_TRUE(b.ok());
  EXPECT_EQ(b->report.points_isolated, 1u);
  EXPECT_EQ(b->report.voxels_isolated, 1u);
  EXPECT_EQ(Keys(*b).count(KeyOf(c[stray].cast<double>())), 0u);
  // Off, it stays.
  StatusOr<internal::VoxelBoxes> raw = internal::VoxelizeCloud(c, kV, true, true, {});
  EXPECT_EQ(Keys(*raw).count(KeyOf(c[stray].cast<double>())), 1u);
  EXPECT_FALSE(raw->report.interpreted);
}

TEST(MapInterpretationTest, ASparseWireIsNotIsolated) {
  PointCloud wire;  // a 2 m cable sampled every 12 cm, nothing else near
  for (double z = 0; z <= 2.0; z += 0.12) wire.emplace_back(1.05f, 1.05f, float(z));
  StatusOr<internal::VoxelBoxes> b = internal::VoxelizeCloud(wire, kV, true, true, On());
  ASSERT_TRUE(b.ok());
  EXPECT_EQ(b->report.points_isolated, 0u);
}

// Distance from p to the union of the occupied voxels near it (within two voxels; 1 beyond).
double DistanceToVoxels(const std::set<VoxelKey>& occ, const Eigen::Vector3d& p) {
  const VoxelKey c = KeyOf(p);
  double best = 1.0;
  for (std::int64_t dz = -2; dz <= 2; ++dz)
    for (std::int64_t dy = -2; dy <= 2; ++dy)
      for (std::int64_t dx = -2; dx <= 2; ++dx) {
        const VoxelKey k{c[0] + dx, c[1] + dy, c[2] + dz};
        if (occ.count(k) == 0) continue;
        const Eigen::Vector3d lo = Eigen::Vector3d{double(k[0]), double(k[1]), double(k[2])} * kV;
        const Eigen::Vector3d q = p.cwiseMax(lo).cwiseMin(lo + Eigen::Vector3d::Constant(kV));
        best = std::min(best, (p - q).norm());
      }
  return best;
}

// A 0.5 m untextured spot in a wall: after closing, the true surface in the spot is as near the
// occupancy as it is where the wall has texture; the raw occupancy leaves it far. Walls along x,
// along y and yawed 30 degrees.
TEST(MapInterpretationTest, AHoleInAWallIsClosed) {
  for (double yaw : {0.0, kPi / 2, kPi / 6}) {
    const Eigen::Vector3d along(std::cos(yaw), std::sin(yaw), 0), o(0.013, 0.021, 0.017);
    const double cu = 2.0, cz = 1.5;
    auto spot = [&](double u, double z) { return std::hypot(u - cu, z - cz) < 0.25; };
    const PointCloud c = Wall(o, along, 4, 3, 0.05, spot);
    StatusOr<internal::VoxelBoxes> raw = internal::VoxelizeCloud(c, kV, true, true, {});
    StatusOr<internal::VoxelBoxes> b = internal::VoxelizeCloud(c, kV, true, true, On());
    ASSERT_TRUE(b.ok());
    const std::set<VoxelKey> before = Keys(*raw), after = Keys(*b);
    double textured = 0, in_spot_raw = 0, in_spot = 0;
    for (double u = 0.5; u <= 3.5; u += 0.01) {
      for (double z = 0.5; z <= 2.5; z += 0.01) {
        const Eigen::Vector3d p = o + u * along + z * Eigen::Vector3d::UnitZ();
        if (std::hypot(u - cu, z - cz) < 0.25) {
          in_spot_raw = std::max(in_spot_raw, DistanceToVoxels(before, p));
          in_spot = std::max(in_spot, DistanceToVoxels(after, p));
        } else {
          textured = std::max(textured, DistanceToVoxels(before, p));
        }
      }
    }
    EXPECT_GT(in_spot_raw, 0.15) << "yaw " << yaw << ": the raw map has no hole to close";
    EXPECT_LE(in_spot, textured + 1e-9) << "yaw " << yaw;
    EXPECT_GT(b->report.voxels_closed, 0u);
  }
}

// A slot at least the span wide, across a whole wall, in any of these orientations: no voxel
// whose centre lies inside the slot (farther than half a voxel diagonal from both rims) is
// occupied.
TEST(MapInterpretationTest, APassableGapIsNeverClosed) {
  const double span = LosslessHoleSpan(RobotModel::Aqua2());
  Rng rng(26);
  for (int trial = 0; trial < 12; ++trial) {
    const double yaw = rng.Uniform(0, kPi), width = span + rng.Uniform(0, 0.3);
    const Eigen::Vector3d along(std::cos(yaw), std::sin(yaw), 0);
    const Eigen::Vector3d o(rng.Uniform(-1, 1), rng.Uniform(-1, 1), rng.Uniform(-1, 1));
    const double g0 = 1.5;
    auto slot = [&](double u, double) { return u > g0 && u < g0 + width; };
    const PointCloud c = Wall(o, along, 4.5, 2.5, rng.Uniform(0.03, 0.12), slot);
    StatusOr<internal::VoxelBoxes> b = internal::VoxelizeCloud(c, kV, true, true, On());
    ASSERT_TRUE(b.ok());
    const double rim = 0.5 * std::sqrt(3.0) * kV;
    for (const VoxelKey& k : Keys(*b)) {
      const Eigen::Vector3d centre = (Eigen::Vector3d{double(k[0]), double(k[1]), double(k[2])} +
                                      Eigen::Vector3d::Constant(0.5)) *
                                     kV;
      const double u = (centre - o).dot(along);
      ASSERT_FALSE(u > g0 + rim && u < g0 + width - rim)
          << "trial " << trial << ": a voxel " << u - g0 << " m into a " << width << " m slot (yaw "
          << yaw << ")";
    }
  }
}

// A map whose bounding box is too large for the bit grid (a second wall 2 km away) takes the
// binary-search path: the same voxels closed as the wall alone on the grid.
TEST(MapInterpretationTest, TheSparseLookupClosesWhatTheBitGridCloses) {
  auto spot = [](double u, double z) { return std::hypot(u - 2.0, z - 1.5) < 0.25; };
  const PointCloud near = Wall({0.013, 0.021, 0.017}, Eigen::Vector3d::UnitX(), 4, 3, 0.05, spot);
  PointCloud both = near;
  for (const Eigen::Vector3f& p : near) both.push_back(p + Eigen::Vector3f(2000, 1500, 300));
  const auto alone = internal::VoxelizeCloud(near, kV, true, true, On());
  const auto far = internal::VoxelizeCloud(both, kV, true, true, On());
  ASSERT_TRUE(alone.ok() && far.ok());
  EXPECT_GT(alone->report.voxels_closed, 0u);
  EXPECT_EQ(far->report.voxels_closed, 2 * alone->report.voxels_closed);
  EXPECT_EQ(far->num_voxels, 2 * alone->num_voxels);
}

// A fine voxel size bounds the closing walks and the growth ball in voxels, and the report says
// what was applied: no request can make the stage's work explode.
TEST(MapInterpretationTest, TheStagesWorkIsBoundedInVoxelsAndReported) {
  const PointCloud c = Plane(0.004);  // 4 x 3 m at 4 mm: 750k points
  MapInterpretation m = On();
  m.edge_margin = 1.0;
  const auto b = internal::VoxelizeCloud(c, 0.005, true, true, m);
  ASSERT_TRUE(b.ok());
  EXPECT_NEAR(b->report.hole_span, 64 * 0.005, 1e-12);
  EXPECT_NEAR(b->report.edge_margin, 8 * 0.005, 1e-12);
  const auto coarse = internal::VoxelizeCloud(Plane(0.05), kV, true, true, On());
  EXPECT_NEAR(coarse->report.hole_span, 1.33, 1e-12);
}

TEST(MapInterpretationTest, AGapNarrowerThanTheSpanIsClosed) {
  const Eigen::Vector3d along = Eigen::Vector3d::UnitX(), o(0.013, 0.021, 0.017);
  auto slot = [](double u, double) { return u > 1.5 && u < 2.3; };  // 0.8 m
  const PointCloud c = Wall(o, along, 4, 2, 0.05, slot);
  StatusOr<internal::VoxelBoxes> b = internal::VoxelizeCloud(c, kV, true, true, On());
  ASSERT_TRUE(b.ok());
  const std::set<VoxelKey> after = Keys(*b);
  for (double z = 0.3; z <= 1.7; z += 0.1) {
    EXPECT_EQ(after.count(KeyOf(o + 1.9 * along + z * Eigen::Vector3d::UnitZ())), 1u) << z;
  }
}

TEST(MapInterpretationTest, ClosingOnlyAddsOccupancy) {
  Rng rng(7);
  for (int trial = 0; trial < 5; ++trial) {
    PointCloud c;
    for (int i = 0; i < 3000; ++i) {
      c.emplace_back(float(rng.Uniform(0, 3)), float(rng.Uniform(0, 3)),
                     float(0.3 * std::sin(rng.Uniform(0, 6))));
    }
    MapInterpretation keep_all = On();
    keep_all.isolated_min_points = 0;
    const auto raw = Keys(*internal::VoxelizeCloud(c, kV, true, true, {}));
    const auto after = Keys(*internal::VoxelizeCloud(c, kV, true, true, keep_all));
    for (const VoxelKey& k : raw) ASSERT_EQ(after.count(k), 1u);
  }
}

TEST(MapInterpretationTest, TheNoiseMarginGrowsTheBoxes) {
  Scene s;
  s.obstacle_cloud = Plane(0.05);  // the plane y = 0.021, voxels [0, 0.1) in y
  s.voxel_size = kV;
  CollisionWorldOptions raw, noisy;
  MapInterpretationOptions o;
  o.noise_sigma = 0.02;
  o.noise_k = 3;
  noisy.interpretation = ResolveMapInterpretation(o, RobotModel::Aqua2());
  EXPECT_NEAR(noisy.interpretation.margin, 0.06, 1e-12);
  const auto a = CollisionWorld::Create(s, raw), b = CollisionWorld::Create(s, noisy);
  ASSERT_TRUE(a.ok() && b.ok());
  Pose p;
  p.position = {2.0, -1.0, 1.5};
  const Eigen::Vector3d body(0.1, 0.1, 0.1);
  EXPECT_NEAR(a->BodyDistance(body, p).min_distance() - b->BodyDistance(body, p).min_distance(),
              0.06, 1e-6);
  EXPECT_NEAR(b->map_report().margin, 0.06, 1e-12);
}

// A vertical plate 3 m wide, 1.5 m high (x from 0, z from 0, y = 0.021), sampled every 4 cm on
// both faces 1 cm apart, less the samples within `r` of `spot` (an untextured spot).
PointCloud PlateSurface(const Eigen::Vector3d& spot, double r) {
  PointCloud c;
  for (double u = 0; u <= 3 + 1e-9; u += 0.04) {
    for (double z = 0; z <= 1.5 + 1e-9; z += 0.04) {
      for (double y : {0.021, 0.031}) {
        const Eigen::Vector3d p(0.013 + u, y, 0.017 + z);
        if ((p - spot).norm() > r) c.push_back(p.cast<float>());
      }
    }
  }
  return c;
}

// Distance from the axis-aligned body (extents `body`) centred at `p` to the true plate.
double TruePlateDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& body) {
  const Eigen::Vector3d lo(0.013, 0.021, 0.017), hi(3.013, 0.031, 1.517);
  Eigen::Vector3d gap;
  for (int a = 0; a < 3; ++a) {
    gap[a] = std::max({lo[a] - (p[a] + 0.5 * body[a]), (p[a] - 0.5 * body[a]) - hi[a], 0.0});
  }
  return gap.norm();
}

// Poses on a grid around the plate's top right corner, as close to the map as the clearance
// allows: how near the worst one comes to the true plate.
double WorstTrueClearance(const CollisionWorld& w, const Eigen::Vector3d& body, double c) {
  double worst = INFINITY;
  for (double x = 2.3; x <= 4.0; x += 0.05) {
    for (double y = -1.0; y <= 1.0; y += 0.1) {
      for (double z = 0.8; z <= 2.5; z += 0.05) {
        Pose p;
        p.position = {x, y, z};
        if (w.BodyDistance(body, p).min_distance() < c) continue;  // the planner would refuse it
        worst = std::min(worst, TruePlateDistance(p.position, body));
      }
    }
  }
  return worst;
}

TEST(MapInterpretationTest, ARimKeepsTheClearanceToWhatASpotHid) {
  const RobotModel robot = RobotModel::Aqua2();
  EXPECT_EQ(RimMargin(0.5), 0.25);
  EXPECT_EQ(RimMargin(0), 0);
  // A 0.5 m spot over the plate's top right corner: no lattice line between the remaining
  // samples passes through the corner. Poses the map allows (clearance >= c) keep c from the true
  // plate with the rims' margin, and come closer without it.
  Scene s;
  s.obstacle_cloud = PlateSurface({3.013, 0.026, 1.517}, 0.25);
  s.voxel_size = kV;
  const double c = robot.clearance;
  const Eigen::Vector3d body(0.13, 0.13, 0.13);
  MapInterpretationOptions with, without;
  without.spot_size = 0;
  CollisionWorldOptions a, b;
  a.interpretation = ResolveMapInterpretation(with, robot);
  b.interpretation = ResolveMapInterpretation(without, robot);
  const auto wa = CollisionWorld::Create(s, a), wb = CollisionWorld::Create(s, b);
  ASSERT_TRUE(wa.ok() && wb.ok());
  EXPECT_GT(wa->map_report().voxels_rims, 0u);
  EXPECT_NEAR(wa->map_report().rim_margin, RimMargin(kSpotSize), 1e-12);
  EXPECT_EQ(wb->map_report().voxels_rims, 0u);
  EXPECT_GE(WorstTrueClearance(*wa, body, c), c - 0.005);
  EXPECT_LT(WorstTrueClearance(*wb, body, c), c - 0.05);
}

TEST(MapInterpretationTest, RimsAndEndsNeverRefuseAnEndTheRawMapAllows) {
  // Bodies at random points and orientations about the plate's corner spot, with noise stated:
  // where the raw map leaves the clearance, the interpreted map keeping that point clear does too.
  const RobotModel robot = RobotModel::Aqua2();
  Scene s;
  s.obstacle_cloud = PlateSurface({3.013, 0.026, 1.517}, 0.25);
  s.voxel_size = kV;
  MapInterpretationOptions o;
  o.noise_sigma = 0.02;
  CollisionWorldOptions raw;
  raw.interpretation = ResolveMapInterpretation(o, robot);
  raw.interpretation.rim_margin = 0;
  raw.interpretation.line_end_margin = 0;
  const auto wr = CollisionWorld::Create(s, raw);
  ASSERT_TRUE(wr.ok());
  Rng rng(5);
  int tried = 0;
  for (int i = 0; i < 200 && tried < 40; ++i) {
    Pose p;
    p.position = {rng.Uniform(2.0, 4.5), rng.Uniform(-1.5, 1.5), rng.Uniform(0.5, 2.8)};
    p.orientation = Eigen::Quaterniond(rng.Uniform(-1, 1), rng.Uniform(-1, 1), rng.Uniform(-1, 1),
                                       rng.Uniform(-1, 1))
                        .normalized();
    if (wr->BodyDistance(robot.body_size, p).min_distance() < robot.clearance) continue;
    ++tried;
    CollisionWorldOptions kept;
    kept.interpretation = ResolveMapInterpretation(o, robot, {p.position});
    const auto wk = CollisionWorld::Create(s, kept);
    ASSERT_TRUE(wk.ok());
    EXPECT_GE(wk->BodyDistance(robot.body_size, p).min_distance(), robot.clearance)
        << p.position.transpose();
  }
  EXPECT_GE(tried, 20);
}

TEST(MapInterpretationTest, ACompleteSurfaceHasRimsOnlyAtItsBorder) {
  // A plane 4 x 3 m with noise up to 5 cm across it: its voxels are one to two thick, but only the
  // border (within 0.3 m of its edge) is a rim.
  Rng rng(11);
  PointCloud c = Plane(0.04);
  for (Eigen::Vector3f& p : c) p.y() += float(rng.Uniform(-0.05, 0.05));
  Scene s;
  s.obstacle_cloud = c;
  s.voxel_size = kV;
  CollisionWorldOptions o;
  o.interpretation = ResolveMapInterpretation({}, RobotModel::Aqua2());
  const auto b = internal::VoxelizeCloud(c, kV, true, true, o.interpretation);
  ASSERT_TRUE(b.ok());
  EXPECT_GT(b->report.voxels_rims, 0u);
  for (const internal::VoxelBox& x : b->rim_boxes) {
    for (std::int64_t i = x.lo[0]; i <= x.hi[0]; ++i) {
      for (std::int64_t k = x.lo[2]; k <= x.hi[2]; ++k) {
        const double u = (double(i) + 0.5) * kV, z = (double(k) + 0.5) * kV;
        EXPECT_TRUE(u < 0.35 || u > 3.7 || z < 0.35 || z > 2.7) << "rim at " << u << ", " << z;
      }
    }
  }
}

TEST(MapInterpretationTest, AThinColumnsHiddenEndContinues) {
  // A column of radius 5 cm (two voxels across) from z = 0 to 2 m whose top 0.6 m is untextured.
  PointCloud c;
  for (double z = 0; z <= 1.4; z += 0.04) {
    for (int a = 0; a < 8; ++a) {
      const double t = 2 * kPi * a / 8;
      c.emplace_back(float(1.1 + 0.045 * std::cos(t)), float(1.1 + 0.045 * std::sin(t)), float(z));
    }
  }
  const auto top = [&](double spot) {
    MapInterpretationOptions o;
    o.spot_size = spot;
    const MapInterpretation m = ResolveMapInterpretation(o, RobotModel::Aqua2());
    const auto b = internal::VoxelizeCloud(c, kV, true, true, m);
    double z = -INFINITY;
    for (const auto* list : {&b->boxes, &b->rim_boxes}) {
      for (const internal::VoxelBox& x : *list) z = std::max(z, double(x.hi[2] + 1) * kV);
    }
    return std::make_pair(z, b->report.voxels_line_ends);
  };
  const auto [raw_top, raw_added] = top(0);
  EXPECT_LT(raw_top, 1.55);
  EXPECT_EQ(raw_added, 0u);
  const auto [grown_top, added] = top(0.75);
  EXPECT_GE(grown_top, 1.4 + 0.75 - 0.1);
  EXPECT_GT(added, 0u);
}

TEST(MapInterpretationTest, AColumnsUnseenFootJoinsTheFloorWithinTheBridge) {
  // A column (radius 5 cm) seen only from `seen_from` to 3 m above a seabed at z = 0 (4 x 4 m);
  // nothing of its lower part was sampled. The lowest voxel within 0.3 m of its axis, above the
  // floor's own voxels.
  const auto lowest = [](double seen_from, bool floor) {
    PointCloud c;
    for (double z = seen_from; z <= 3.0; z += 0.04) {
      for (int a = 0; a < 8; ++a) {
        const double t = 2 * kPi * a / 8;
        c.emplace_back(float(2.05 + 0.045 * std::cos(t)), float(2.05 + 0.045 * std::sin(t)),
                       float(z));
      }
    }
    for (double x = 0.01; floor && x < 4; x += 0.05) {
      for (double y = 0.01; y < 4; y += 0.05) c.emplace_back(float(x), float(y), 0.02f);
    }
    const auto b = internal::VoxelizeCloud(c, kV, true, true, On());
    double z = INFINITY;
    for (const VoxelKey& k : Keys(*b)) {
      const double dx = (double(k[0]) + 0.5) * kV - 2.05, dy = (double(k[1]) + 0.5) * kV - 2.05;
      if (k[2] > 0 && std::hypot(dx, dy) < 0.3) z = std::min(z, double(k[2]) * kV);
    }
    return z;
  };
  // Floor 1.5 m below the seen end (within kLineBridge): the column reaches it.
  EXPECT_LE(lowest(1.5, true), 0.1 + 1e-9);
  // No floor: the end continues by the spot size only.
  const double floating = lowest(1.5, false);
  EXPECT_GE(floating, 1.5 - kSpotSize - 0.15);
  EXPECT_LE(floating, 1.5 - kSpotSize + 0.15);
  // A floor farther than the bridge: the spot size only, as without it.
  EXPECT_GE(lowest(internal::kLineBridge + 0.5, true),
            internal::kLineBridge + 0.5 - kSpotSize - 0.15);
}

TEST(MapInterpretationTest, RangesAreCheckedWithTheFieldName) {
  Scene s;
  s.interpretation.noise_sigma = -0.1;
  Status st = s.Validate("scene.");
  EXPECT_NE(st.ToString().find("scene.interpretation.noise_sigma"), std::string::npos)
      << st.ToString();
  s.interpretation.noise_sigma = 0;
  s.interpretation.hole_span = 7.0;
  st = s.Validate("scene.");
  EXPECT_NE(st.ToString().find("scene.interpretation.hole_span"), std::string::npos);
  s.interpretation.hole_span.reset();
  s.interpretation.isolated_min_points = -1;
  EXPECT_FALSE(s.Validate("scene.").ok());
  s.interpretation.isolated_min_points = 3;
  s.interpretation.edge_margin = NAN;
  EXPECT_FALSE(s.Validate("scene.").ok());
}

// A seabed 1 m below the route and one stray point 0.3 m from the goal: the plan is refused
// without the stage (the error names the point and says it was not tested), planned with it (and
// the response says one point was dropped).
TEST(MapInterpretationTest, AStrayPointByTheGoalNoLongerRefusesThePlan) {
  PlanRequest req;
  req.start.position = {0, 0, 0};
  req.goal = {8, 0, 0};
  for (double x = -2; x <= 10; x += 0.05) {
    for (double y = -3; y <= 3; y += 0.05)
      req.scene.obstacle_cloud.emplace_back(float(x), float(y), -1.0f);
  }
  const std::size_t stray = req.scene.obstacle_cloud.size();
  req.scene.obstacle_cloud.emplace_back(8.0f, 0.3f, 0.05f);
  req.planner.time_budget = 5;
  req.scene.interpretation.enabled = false;
  const PlanResult refused = Planner::Plan(req);
  ASSERT_EQ(refused.outcome, PlanOutcome::kGoalInCollision) << refused.reason;
  EXPECT_NE(refused.reason.find("[" + std::to_string(stray) + "]"), std::string::npos)
      << refused.reason;
  EXPECT_NE(refused.reason.find("not tested for isolation"), std::string::npos) << refused.reason;
  req.scene.interpretation.enabled = true;
  const PlanResult planned = Planner::Plan(req);
  EXPECT_TRUE(IsSafe(planned.outcome)) << planned.reason;
  EXPECT_EQ(planned.map.points_isolated, 1u);
  EXPECT_TRUE(planned.map.interpreted);
  EXPECT_EQ(planned.map.points_in, req.scene.obstacle_cloud.size());
}

}  // namespace
}  // namespace aquavis
