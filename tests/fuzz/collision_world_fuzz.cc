// Fuzz target: CollisionWorld::Create on fuzzed scenes (boxes, spheres, cylinders, meshes with
// bad indices and degenerate triangles, obstacle clouds at fuzzed voxel sizes, both cloud
// representations), then distance queries at fuzzed poses.
//
// Properties: an invalid scene is an error naming a "scene." field, never a crash; on a valid
// one every distance is a number (not NaN), the indexed queries equal the brute-force reference
// (the broadphase loses nothing), and the swept volume is never farther than either end pose.
#include <Eigen/Geometry>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "aquavis/planner/collision_world.h"
#include "fuzz_check.h"
#include "fuzz_input.h"

namespace {

using aquavis::fuzz::FuzzInput;

Eigen::Vector3d Point(FuzzInput& in, double half) {
  const double x = in.Value(-half, half);
  const double y = in.Value(-half, half);
  return {x, y, in.Value(-half, half)};
}

Eigen::Quaterniond Rotation(FuzzInput& in) {
  Eigen::Quaterniond q(in.InRange(-1, 1), in.InRange(-1, 1), in.InRange(-1, 1), in.InRange(-1, 1));
  if (q.norm() < 1e-3) return Eigen::Quaterniond::Identity();
  return q.normalized();
}

Eigen::Isometry3d ShapePose(FuzzInput& in) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = Rotation(in).toRotationMatrix();
  if (in.Byte() == 0xff) pose.linear()(0, 1) += 0.5;  // not a rotation: must be refused
  pose.translation() = Point(in, 4.0);
  return pose;
}

aquavis::Obstacle Shape(FuzzInput& in) {
  const int type = in.IntIn(0, 3);
  const Eigen::Isometry3d pose = ShapePose(in);
  if (type == 0) {
    const double x = in.Value(0, 3);
    const double y = in.Value(0, 3);
    return aquavis::Obstacle::Box(pose, {x, y, in.Value(0, 3)});
  }
  if (type == 1) return aquavis::Obstacle::Sphere(pose.translation(), in.Value(0, 2));
  if (type == 2) {
    const double r = in.Value(0, 2);
    return aquavis::Obstacle::Cylinder(pose, r, in.Value(0, 4));
  }
  std::vector<Eigen::Vector3d> vertices(static_cast<std::size_t>(in.IntIn(0, 10)));
  for (Eigen::Vector3d& v : vertices) v = Point(in, 2.0);
  std::vector<Eigen::Vector3i> triangles(static_cast<std::size_t>(in.IntIn(0, 12)));
  const int n = static_cast<int>(vertices.size());
  for (Eigen::Vector3i& t : triangles) {
    const int a = in.IntIn(-1, n);
    const int b = in.IntIn(-1, n);
    t = {a, b, in.IntIn(-1, n)};
  }
  return aquavis::Obstacle::Mesh(pose, std::move(vertices), std::move(triangles));
}

aquavis::Scene FuzzScene(FuzzInput& in, aquavis::CollisionWorldOptions* options) {
  aquavis::Scene scene;
  const int shapes = in.IntIn(0, 5);
  for (int i = 0; i < shapes; ++i) scene.obstacles.push_back(Shape(in));
  const int points = in.IntIn(0, 400);
  // Points near a few centres, so that voxels touch and merge; a hostile coordinate now and then.
  const Eigen::Vector3d centre = Point(in, 3.0);
  const double spread = in.InRange(0.01, 2.0);
  for (int i = 0; i < points; ++i) {
    const Eigen::Vector3d p = centre + Point(in, spread);
    scene.obstacle_cloud.push_back(p.cast<float>());
  }
  scene.voxel_size = in.Value(0.01, 0.5);
  options->cloud = in.Bool() ? aquavis::CloudRepresentation::kMergedBoxes
                             : aquavis::CloudRepresentation::kVoxelBoxes;
  options->close_single_voxel_gaps = in.Bool();
  return scene;
}

// AQUAVIS_FUZZ_DUMP=1: the scene an input makes, for reading a finding.
void Dump(const aquavis::Scene& scene, const aquavis::CollisionWorldOptions& options) {
  if (std::getenv("AQUAVIS_FUZZ_DUMP") == nullptr) return;
  for (const aquavis::Obstacle& o : scene.obstacles) {
    const Eigen::Vector3d t = o.pose.translation();
    std::fprintf(stderr, "%s at (%g %g %g) size (%g %g %g) radius %g length %g, %zu vertices\n",
                 aquavis::ToString(o.type), t.x(), t.y(), t.z(), o.size.x(), o.size.y(), o.size.z(),
                 o.radius, o.length, o.vertices.size());
    for (const Eigen::Vector3d& v : o.vertices)
      std::fprintf(stderr, "  v %g %g %g\n", v.x(), v.y(), v.z());
    for (const Eigen::Vector3i& f : o.triangles)
      std::fprintf(stderr, "  f %d %d %d\n", f.x(), f.y(), f.z());
  }
  std::fprintf(stderr, "%zu cloud points, voxel %g, %s, close gaps %d\n",
               scene.obstacle_cloud.size(), scene.voxel_size, aquavis::ToString(options.cloud),
               options.close_single_voxel_gaps);
  for (const Eigen::Vector3f& p : scene.obstacle_cloud)
    std::fprintf(stderr, "  p %g %g %g\n", p.x(), p.y(), p.z());
}

bool Same(double a, double b) {
  if (std::isinf(a) || std::isinf(b)) return a == b;
  return std::abs(a - b) <= 1e-9 * (1 + std::abs(a));
}

void Query(const aquavis::CollisionWorld& world, FuzzInput& in) {
  const Eigen::Vector3d body(in.InRange(0.05, 1.5), in.InRange(0.05, 1.5), in.InRange(0.05, 1.0));
  const aquavis::Pose a(Point(in, 5.0), Rotation(in));
  const aquavis::Pose b(Point(in, 5.0), Rotation(in));
  // Queries are defined inside the workspace (collision_world.h); the planner validates poses.
  const auto inside = [](const Eigen::Vector3d& p) {
    return p.allFinite() && p.cwiseAbs().maxCoeff() <= aquavis::kMaxCoordinate;
  };
  if (!inside(a.position) || !inside(b.position)) return;
  aquavis::DistanceQuery q;
  if (in.Bool()) q.reach = in.InRange(0, 3);
  q.all_within_reach = in.Bool();
  q.max_contacts = static_cast<std::size_t>(in.IntIn(0, 4));
  if (std::getenv("AQUAVIS_FUZZ_DUMP") != nullptr) {
    const Eigen::Vector4d qa = a.orientation.coeffs(), qb = b.orientation.coeffs();
    std::fprintf(
        stderr,
        "query body (%.17g %.17g %.17g) a (%g %g %g | %g %g %g %g) b (%g %g %g | %g %g %g %g) "
        "reach %g all %d max %zu\n",
        body.x(), body.y(), body.z(), a.position.x(), a.position.y(), a.position.z(), qa[0], qa[1],
        qa[2], qa[3], b.position.x(), b.position.y(), b.position.z(), qb[0], qb[1], qb[2], qb[3],
        q.reach, q.all_within_reach, q.max_contacts);
  }
  const double da = world.BodyDistance(body, a, q).min_distance();
  const double ref = world.BodyDistanceBruteForce(body, a, q).min_distance();
  AQUAVIS_FUZZ_CHECK(!std::isnan(da), "a NaN distance");
  AQUAVIS_FUZZ_CHECK(Same(da, ref), "indexed %.17g, brute force %.17g", da, ref);
  const double db = world.BodyDistance(body, b, q).min_distance();
  if (std::getenv("AQUAVIS_FUZZ_DUMP") != nullptr) {
    aquavis::DistanceQuery all = q;
    all.all_within_reach = true;
    all.max_contacts = 0;
    for (const auto& c : world.BodyDistance(body, b, all).contacts) {
      const aquavis::Obstacle& o = world.obstacles()[c.obstacle];
      std::fprintf(
          stderr, "  body contact obstacle %zu (%s at %.9g %.9g %.9g size %.9g %.9g %.9g) %.9g\n",
          c.obstacle, aquavis::ToString(o.type), o.pose.translation().x(), o.pose.translation().y(),
          o.pose.translation().z(), o.size.x(), o.size.y(), o.size.z(), c.distance);
    }
    for (const auto& c : world.SweptDistance(body, a, b, all).contacts) {
      std::fprintf(stderr, "  swept contact obstacle %zu (%s) %.9g\n", c.obstacle,
                   aquavis::ToString(world.obstacles()[c.obstacle].type), c.distance);
    }
  }
  const double ds = world.SweptDistance(body, a, b, q).min_distance();
  const double sref = world.SweptDistanceBruteForce(body, a, b, q).min_distance();
  AQUAVIS_FUZZ_CHECK(!std::isnan(ds), "a NaN swept distance");
  AQUAVIS_FUZZ_CHECK(Same(ds, sref), "swept indexed %.17g, brute force %.17g", ds, sref);
  // The hull contains both bodies. (Penetration depths of overlapping volumes are not ordered.)
  if (ds > 1e-6) {
    AQUAVIS_FUZZ_CHECK(ds <= std::min(da, db) + 1e-6, "swept %.17g > ends %.17g, %.17g", ds, da,
                       db);
  }
  world.SegmentFree(a.position, b.position);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  FuzzInput in(data, size);
  aquavis::CollisionWorldOptions options;
  const aquavis::Scene scene = FuzzScene(in, &options);
  Dump(scene, options);
  auto world = aquavis::CollisionWorld::Create(scene, options);
  if (!world.ok()) {
    const std::string& m = world.status().message();
    AQUAVIS_FUZZ_CHECK(m.rfind("scene.", 0) == 0, "an error not naming a scene field: '%s'",
                       m.c_str());
    return 0;
  }
  for (int i = 0; i < 3 && !in.empty(); ++i) Query(*world, in);
  return 0;
}
