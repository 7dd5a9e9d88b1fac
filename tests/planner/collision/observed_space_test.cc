// Unknown space (planner/include/aquavis/planner/observed_space.h): the grid traversal against a
// dense sampling of each segment, the measure against scenes whose observed part is known by
// construction, the checks, and the planner's report (which never changes the plan).
#include "aquavis/planner/observed_space.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <tuple>

#include "aquavis/planner/motion_clearance.h"
#include "aquavis/planner/planner.h"
#include "aquavis/planner/rng.h"

namespace aquavis {
namespace {

using Cell = std::tuple<int, int, int>;

// The field an error names: its message up to the first ": ".
std::string FieldOf(const Status& s) { return s.message().substr(0, s.message().find(": ")); }

Cell CellAt(const Eigen::Vector3d& p, const Eigen::Vector3d& lo, double h) {
  const Eigen::Vector3d f = ((p - lo) / h).array().floor();
  return {int(f.x()), int(f.y()), int(f.z())};
}

// A wall in the plane x = x0, y in [-w, w], z in [-h, h], sampled every 5 cm.
PointCloud WallAt(double x0, double w, double h) {
  PointCloud c;
  for (double y = -w; y <= w + 1e-9; y += 0.05) {
    for (double z = -h; z <= h + 1e-9; z += 0.05) c.emplace_back(float(x0), float(y), float(z));
  }
  return c;
}

Trajectory Line(const Eigen::Vector3d& a, const Eigen::Vector3d& b, int states) {
  Trajectory t;
  for (int i = 0; i < states; ++i) {
    t.emplace_back(a + (b - a) * double(i) / (states - 1), Eigen::Quaterniond::Identity());
  }
  return t;
}

// The grid's corner is the box of the free points less one cell: (-5, -5, -5) - h.
TEST(ObservedSpaceTest, ARayMarksExactlyTheCellsItCrossesButItsEnd) {
  constexpr double kH = 0.2;
  const Eigen::Vector3d lo = Eigen::Vector3d::Constant(-5 - kH);
  Rng rng(7);
  for (int trial = 0; trial < 40; ++trial) {
    Observations obs;
    obs.voxel_size = kH;
    obs.free_points = {Eigen::Vector3f(-5, -5, -5), Eigen::Vector3f(5, 5, 5)};
    ObservedSpace space(obs, {});
    const Eigen::Vector3d a(rng.Uniform(-4, 4), rng.Uniform(-4, 4), rng.Uniform(-4, 4));
    const Eigen::Vector3d b(rng.Uniform(-4, 4), rng.Uniform(-4, 4), rng.Uniform(-4, 4));
    space.MarkRay(a, b);
    // Independent: the cells of 20,000 points along [a, b), the end's cell left out.
    std::set<Cell> sampled;
    const Cell end = CellAt(b, lo, kH);
    for (int i = 0; i < 20000; ++i) {
      const Cell c = CellAt(a + (b - a) * (i / 20000.0), lo, kH);
      if (c != end) sampled.insert(c);
    }
    std::set<Cell> marked;
    for (int i = 0; i < 55; ++i) {
      for (int j = 0; j < 55; ++j) {
        for (int k = 0; k < 55; ++k) {
          const Eigen::Vector3d centre = lo + kH * Eigen::Vector3d(i + 0.5, j + 0.5, k + 0.5);
          if (space.Observed(centre)) marked.insert({i, j, k});
        }
      }
    }
    marked.erase(CellAt(Eigen::Vector3d::Constant(-5), lo, kH));
    marked.erase(CellAt(Eigen::Vector3d::Constant(5), lo, kH));
    for (const Cell& c : sampled) EXPECT_TRUE(marked.count(c)) << "trial " << trial;
    // Marked beyond the sampling only where the segment passes within the sampling step of a
    // cell's face: never more than a few cells.
    EXPECT_LE(marked.size(), sampled.size() + 3) << "trial " << trial;
    EXPECT_FALSE(marked.count(end)) << "trial " << trial;
  }
}

TEST(ObservedSpaceTest, AWallScannedFromOneSideLeavesItsBackUnknown) {
  Observations obs;
  const PointCloud wall = WallAt(0, 3, 2);
  obs.scans.push_back({Eigen::Vector3d(-3, 0, 0), 0, wall.size()});
  ASSERT_TRUE(obs.Validate("observations.", wall).ok());
  const ObservedSpace space(obs, wall);
  EXPECT_GT(space.rays(), 0U);
  EXPECT_LT(space.rays(), wall.size());  // one per distinct end cell
  const Eigen::Vector3d body(0.65, 0.45, 0.13);
  // In front: the rays from (-3, 0, 0) to the wall sweep the pyramid between; at x = -1.5 it is
  // 3 m wide and 2 m high, and the body moving from y = -0.8 to 0.8 stays inside.
  const UnknownSpaceReport front =
      MeasureUnknownSpace(space, Line({-1.5, -0.8, 0}, {-1.5, 0.8, 0}, 5), body);
  ASSERT_EQ(front.segment_unknown.size(), 4U);
  EXPECT_EQ(front.overall, 0.0);
  EXPECT_EQ(front.worst_segment, -1);
  // Behind the wall: nobody looked.
  const UnknownSpaceReport back =
      MeasureUnknownSpace(space, Line({1.5, -0.8, 0}, {1.5, 0.8, 0}, 5), body);
  EXPECT_EQ(back.overall, 1.0);
  // Through it, front to back: the front half seen, the back half not, and the worst segment last.
  const UnknownSpaceReport through =
      MeasureUnknownSpace(space, Line({-1.5, 0, 0}, {1.5, 0, 0}, 7), body);
  EXPECT_EQ(through.segment_unknown.front(), 0.0);
  EXPECT_EQ(through.segment_unknown.back(), 1.0);
  EXPECT_EQ(through.worst_segment, 5);
  EXPECT_NEAR(through.overall, 0.5, 0.1);
}

// Against the exact geometry: a 5 cm plate at x = 4 (y in [-1, 3], z in [-1.5, 1.5]) seen from
// the origin. The truly observed water is the pyramid from the origin to the plate's rectangle,
// in front of the plate; an independent sampling of each segment's swept body (finer than the
// measure's) gives the true share. A line from the origin through the plate to x = 6, turning
// half round on the way: the report is never above the truth (+ sampling), and it is within a
// few samples of it except near the apex, where the pyramid is thinner than a cell and the
// grazed cells make it optimistic, and at the plate, whose cells are seen surface.
TEST(ObservedSpaceTest, AgreesWithTheExactPyramidBehindAThinPlate) {
  PointCloud plate;
  for (double y = -1; y <= 3 + 1e-9; y += 0.05) {
    for (double z = -1.5; z <= 1.5 + 1e-9; z += 0.05) {
      plate.emplace_back(4.f, float(y), float(z));
      plate.emplace_back(4.05f, float(y), float(z));
    }
  }
  Observations obs;
  obs.scans.push_back({Eigen::Vector3d::Zero(), 0, plate.size()});
  ASSERT_TRUE(obs.Validate("", plate).ok());
  const ObservedSpace space(obs, plate);
  auto truly_seen = [](const Eigen::Vector3d& q) {
    if (q.x() <= 0 || q.x() >= 4.0) return false;
    const Eigen::Vector3d hit = q * (4.0 / q.x());
    return hit.y() >= -1 && hit.y() <= 3 && hit.z() >= -1.5 && hit.z() <= 1.5;
  };
  Trajectory t;
  for (int i = 0; i <= 24; ++i) {
    const Eigen::Quaterniond yaw(Eigen::AngleAxisd(3.14159 * i / 24, Eigen::Vector3d::UnitZ()));
    t.emplace_back(Eigen::Vector3d(0.25 * i, 0, 0), yaw);
  }
  const Eigen::Vector3d body(0.65, 0.45, 0.13);
  const UnknownSpaceReport r = MeasureUnknownSpace(space, t, body);
  ASSERT_EQ(r.segment_unknown.size(), 24U);
  for (std::size_t k = 0; k < 24; ++k) {
    int unknown = 0, all = 0;
    for (int j = 0; j <= 40; ++j) {
      const Pose p = InterpolateMotion(t[k], t[k + 1], j / 40.0);
      for (int a = 0; a <= 12; ++a) {
        for (int b = 0; b <= 8; ++b) {
          for (int c = 0; c <= 2; ++c) {
            const Eigen::Vector3d s = body.cwiseProduct(
                Eigen::Vector3d(a / 12.0, b / 8.0, c / 2.0) - Eigen::Vector3d::Constant(0.5));
            unknown += truly_seen(p.ToWorld(s)) ? 0 : 1;
            ++all;
          }
        }
      }
    }
    const double truth = double(unknown) / all;
    EXPECT_LE(r.segment_unknown[k], truth + 0.03) << "segment " << k;  // never pessimistic
    // Within 0.6 m of the plate (half the body's diagonal and a cell) the body overlaps the
    // plate's own cells, observed by definition (a seen surface), so there the report is lower
    // than the water-only truth; near the apex the grazed cells are.
    const double x0 = t[k].position.x(), x1 = t[k + 1].position.x();
    if (x1 > 3.4 && x0 < 4.6) continue;
    const double slack = x0 < 1.5 ? 0.3 : 0.03;
    EXPECT_GE(r.segment_unknown[k], truth - slack) << "segment " << k;
  }
  EXPECT_EQ(r.segment_unknown.back(), 1.0);  // behind the plate
}

TEST(ObservedSpaceTest, FreePointsMarkTheirCellsAndHalfAVolumeIsHalfUnknown) {
  Observations obs;
  obs.voxel_size = 0.1;
  // Observed: the slab x in [-2, 0), y and z in [-1, 1], one free point per cell.
  for (double x = -1.95; x < 0; x += 0.1) {
    for (double y = -0.95; y < 1; y += 0.1) {
      for (double z = -0.95; z < 1; z += 0.1)
        obs.free_points.emplace_back(float(x), float(y), float(z));
    }
  }
  obs.free_points.emplace_back(3.f, 0.f, 0.f);  // widens the grid past the slab
  const ObservedSpace space(obs, {});
  const Eigen::Vector3d body(0.6, 0.4, 0.1);
  // A body straddling x = 0, not moving: its samples on x < 0 are observed, x >= 0 not.
  const Trajectory still{Pose(Eigen::Vector3d(0.0, 0, 0), Eigen::Quaterniond::Identity()),
                         Pose(Eigen::Vector3d(0.0, 0, 0), Eigen::Quaterniond::Identity())};
  const UnknownSpaceReport r = MeasureUnknownSpace(space, still, body);
  EXPECT_NEAR(r.overall, 0.5, 0.1);
  // Turned by 90 degrees about z over the segment: the arc is sampled too, and stays in the slab
  // only where x < 0; a turn in place at x = -1 is all observed.
  const Trajectory turn{Pose(Eigen::Vector3d(-1, 0, 0), Eigen::Quaterniond::Identity()),
                        Pose(Eigen::Vector3d(-1, 0, 0), Eigen::Quaterniond(Eigen::AngleAxisd(
                                                            1.5707963, Eigen::Vector3d::UnitZ())))};
  EXPECT_EQ(MeasureUnknownSpace(space, turn, body).overall, 0.0);
}

TEST(ObservedSpaceTest, ChecksNameTheField) {
  const PointCloud wall = WallAt(0, 1, 1);
  Observations obs;
  obs.scans.push_back({Eigen::Vector3d(-3, 0, 0), 0, 0});
  Status s = obs.Validate("scene.observations.", wall);
  EXPECT_EQ(FieldOf(s), "scene.observations.scans[0].count") << s.ToString();
  obs.scans[0] = {Eigen::Vector3d(-3, 0, 0), wall.size() - 2, 3};
  s = obs.Validate("scene.observations.", wall);
  EXPECT_EQ(FieldOf(s), "scene.observations.scans[0].count");
  EXPECT_NE(s.message().find("run past"), std::string::npos) << s.ToString();
  obs.scans[0] = {Eigen::Vector3d(std::nan(""), 0, 0), 0, 3};
  EXPECT_EQ(FieldOf(obs.Validate("scene.observations.", wall)),
            "scene.observations.scans[0].origin");
  obs.scans[0] = {Eigen::Vector3d(-3, 0, 0), 0, 3};
  obs.voxel_size = 0.01;
  EXPECT_EQ(FieldOf(obs.Validate("scene.observations.", wall)), "scene.observations.voxel_size");
  // Origins 20 km apart at 2 cm: far more than 2^28 cells, refused rather than coarsened.
  obs.voxel_size = 0.02;
  obs.scans.push_back({Eigen::Vector3d(20000, 20000, 0), 3, 3});
  s = obs.Validate("scene.observations.", wall);
  EXPECT_EQ(FieldOf(s), "scene.observations.voxel_size");
  EXPECT_NE(s.message().find("2^28"), std::string::npos) << s.ToString();
  obs.voxel_size = 0;
  obs.scans.pop_back();
  EXPECT_TRUE(obs.Validate("scene.observations.", wall).ok());
  // Two scans claiming the same points.
  obs.scans.push_back({Eigen::Vector3d(3, 0, 0), 2, 5});
  s = obs.Validate("scene.observations.", wall);
  EXPECT_EQ(FieldOf(s), "scene.observations.scans[1].first");
  EXPECT_NE(s.message().find("overlap"), std::string::npos) << s.ToString();
}

TEST(ObservedSpaceTest, TooMuchRayWorkIsRefusedBeforeAnyIsDone) {
  // 100,000 points on a 100 m line seen from 100 m behind its start, 2 cm cells: a small grid
  // (10,000 x 3 x 3) but up to ~7.5e8 steps of traversal.
  PointCloud line;
  for (int i = 0; i < 100000; ++i) line.emplace_back(float(i * 1e-3), 0.f, 0.f);
  Observations obs;
  obs.voxel_size = 0.02;
  obs.scans.push_back({Eigen::Vector3d(-100, 0, 0), 0, line.size()});
  const Status s = obs.Validate("observations.", line);
  EXPECT_EQ(FieldOf(s), "observations.voxel_size");
  EXPECT_NE(s.message().find("rays"), std::string::npos) << s.ToString();
  obs.voxel_size = 1;  // 200 steps a ray
  EXPECT_TRUE(obs.Validate("observations.", line).ok());
}

PlanRequest WallBeside() {
  PlanRequest r;
  r.start = Pose::FromXyzRpy(-4, -2, 0, 0, 0, 0);
  r.goal = Eigen::Vector3d(4, -2, 0);
  r.scene.obstacle_cloud = WallAt(0, 1.5, 1);
  // Turned into the plane y = 0 (x in [-1.5, 1.5]): the path passes beside it at y = -2.
  for (Eigen::Vector3f& p : r.scene.obstacle_cloud) p = Eigen::Vector3f(p.y(), p.x(), p.z());
  r.optimizer.states = 12;
  r.aquanav_mode = true;
  return r;
}

TEST(ObservedSpaceTest, ThePlannerReportsUnknownSpaceAndPlansTheSame) {
  PlanRequest plain = WallBeside();
  PlanRequest observed = plain;
  // Scanned from the start: the rays reach the wall's near face.
  observed.scene.observations.scans.push_back(
      {Eigen::Vector3d(-4, -2, 0), 0, observed.scene.obstacle_cloud.size()});
  const PlanResult a = Planner::Plan(plain);
  const PlanResult b = Planner::Plan(observed);
  ASSERT_TRUE(IsSafe(a.outcome)) << a.reason;
  ASSERT_TRUE(IsSafe(b.outcome)) << b.reason;
  EXPECT_FALSE(a.unknown.measured);
  ASSERT_TRUE(b.unknown.measured);
  ASSERT_EQ(a.trajectory.size(), b.trajectory.size());
  for (std::size_t i = 0; i < a.trajectory.size(); ++i) {
    EXPECT_EQ(a.trajectory[i].position, b.trajectory[i].position) << i;
  }
  ASSERT_EQ(b.unknown.segment_unknown.size(), b.trajectory.size() - 1);
  // The rays fan out from (-4, -2) to the wall at y = 0 (x in [-1.5, 1.5]): the path along
  // y = -2 is crossed by them only near the start, and nothing looked beyond.
  EXPECT_GT(b.unknown.worst, 0.5);
  EXPECT_LT(b.unknown.segment_unknown.front(), b.unknown.worst);
  EXPECT_GT(b.unknown.observed_cells, 0U);
}

TEST(ObservedSpaceTest, ThePlannerRefusesBadObservationsByField) {
  PlanRequest r = WallBeside();
  r.scene.observations.scans.push_back({Eigen::Vector3d(0, 0, 0), 5, 1U << 30});
  const PlanResult res = Planner::Plan(r);
  EXPECT_EQ(res.outcome, PlanOutcome::kInvalidInput);
  EXPECT_EQ(FieldOf(res.status), "scene.observations.scans[0].count") << res.reason;
}

}  // namespace
}  // namespace aquavis
