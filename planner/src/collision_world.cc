#include "aquavis/planner/collision_world.h"

#include <fcl/broadphase/broadphase_dynamic_AABB_tree.h>
#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/convex.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/math/bv/OBBRSS.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/collision_object.h>
#include <fcl/narrowphase/distance.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <map>
#include <optional>
#include <tuple>
#include <unordered_set>

#include "aabb_grid.h"
#include "voxel_boxes.h"

namespace aquavis {
namespace {

using fcl::CollisionObjectd;
using GeometryPtr = std::shared_ptr<fcl::CollisionGeometryd>;

fcl::Transform3d ToFcl(const Eigen::Isometry3d& iso) {
  fcl::Transform3d t = fcl::Transform3d::Identity();
  t.linear() = iso.linear();
  t.translation() = iso.translation();
  return t;
}

GeometryPtr MakeGeometry(const Obstacle& o) {
  switch (o.type) {
    case ShapeType::kBox:
    case ShapeType::kVoxel:
      return std::make_shared<fcl::Boxd>(o.size.x(), o.size.y(), o.size.z());
    case ShapeType::kSphere:
      return std::make_shared<fcl::Sphered>(o.radius);
    case ShapeType::kCylinder:
      return std::make_shared<fcl::Cylinderd>(o.radius, o.length);
    case ShapeType::kMesh: {
      auto model = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
      std::vector<fcl::Triangle> tris;
      tris.reserve(o.triangles.size());
      for (const auto& t : o.triangles) tris.emplace_back(t[0], t[1], t[2]);
      model->beginModel();
      model->addSubModel(o.vertices, tris);
      model->endModel();
      model->computeLocalAABB();
      return model;
    }
  }
  return nullptr;
}

// The eight corners of a centred box of full extents `size`.
std::array<Eigen::Vector3d, 8> BoxCorners(const Eigen::Vector3d& size) {
  std::array<Eigen::Vector3d, 8> c;
  const Eigen::Vector3d h = 0.5 * size;
  for (int i = 0; i < 8; ++i) {
    c[i] = Eigen::Vector3d((i & 1) ? h.x() : -h.x(), (i & 2) ? h.y() : -h.y(),
                           (i & 4) ? h.z() : -h.z());
  }
  return c;
}

// Support point (farthest corner along `dir`) of the box at `pose`, world frame.
Eigen::Vector3d BoxSupport(const Eigen::Vector3d& size, const Pose& pose,
                           const Eigen::Vector3d& dir) {
  const Eigen::Vector3d d_body = pose.orientation.conjugate() * dir;
  const Eigen::Vector3d h = 0.5 * size;
  const Eigen::Vector3d corner(d_body.x() >= 0 ? h.x() : -h.x(), d_body.y() >= 0 ? h.y() : -h.y(),
                               d_body.z() >= 0 ? h.z() : -h.z());
  return pose.ToWorld(corner);
}

// A query volume: the FCL object plus what is needed to split witness gradients.
struct QueryVolume {
  std::unique_ptr<CollisionObjectd> object;
  bool swept = false;
  Eigen::Vector3d body_size;
  Pose a, b;
};

// Writes the hull's witness as a convex combination of hull vertices lying on the supporting plane
// (the plane through the witness with the contact normal): alpha is the weight on the first pose's
// corners, witness_a / witness_b the weighted points on each body. With at most three vertices
// the decomposition is unique; faces of two translated boxes (parallel edges) give a unique alpha
// as well. Falls back to the nearest support points when no decomposition fits (numerical noise).
// Not exact, penetration (the witness is not on the hull's surface) or numerical noise: the body
// that reaches deeper along the normal owns the gradient; near a tie (both reach the plane within
// kTie) the share blends into the witness's position between the two support points.
void SplitBySupports(const QueryVolume& q, ObstacleDistance* d) {
  constexpr double kTie = 1e-3;
  const Eigen::Vector3d& n = d->normal;
  const Eigen::Vector3d& w = d->point_on_robot;
  const Eigen::Vector3d sa = BoxSupport(q.body_size, q.a, -n),
                        sb = BoxSupport(q.body_size, q.b, -n);
  const double da = n.dot(sa), db = n.dot(sb);
  const Eigen::Vector3d ab = sa - sb;
  const double between =
      ab.squaredNorm() > 1e-18 ? std::clamp((w - sb).dot(ab) / ab.squaredNorm(), 0.0, 1.0) : 0.5;
  const double t = std::min(1.0, std::abs(da - db) / kTie);
  d->alpha = t * (da < db ? 1.0 : 0.0) + (1 - t) * between;
  d->witness_a = sa;
  d->witness_b = sb;
}

void SplitSweptWitness(const QueryVolume& q, bool exact, ObstacleDistance* d) {
  if (!exact || d->distance <= 0) {
    SplitBySupports(q, d);
    return;
  }
  std::array<Eigen::Vector3d, 16> v;
  const auto corners = BoxCorners(q.body_size);
  for (int i = 0; i < 8; ++i) {
    v[i] = q.a.ToWorld(corners[i]);
    v[8 + i] = q.b.ToWorld(corners[i]);
  }
  const Eigen::Vector3d& w = d->point_on_robot;
  const Eigen::Vector3d& n = d->normal;
  const double h = n.dot(w);
  const double scale = 1.0 + q.body_size.norm();
  std::vector<int> on;
  for (int i = 0; i < 16; ++i) {
    if (n.dot(v[i]) - h < 1e-6 * scale) on.push_back(i);
  }
  // Smallest subset (1, 2 or 3 vertices) whose convex hull contains w.
  auto try_set = [&](const std::vector<int>& idx, Eigen::Vector3d* lambda) -> bool {
    const int k = static_cast<int>(idx.size());
    Eigen::Vector3d lam = Eigen::Vector3d::Zero();
    if (k == 1) {
      if ((v[idx[0]] - w).norm() > 1e-6 * scale) return false;
      lam[0] = 1;
    } else {
      Eigen::Matrix<double, 3, Eigen::Dynamic> e(3, k - 1);
      for (int j = 1; j < k; ++j) e.col(j - 1) = v[idx[j]] - v[idx[0]];
      const Eigen::VectorXd c = e.colPivHouseholderQr().solve(w - v[idx[0]]);
      if ((e * c - (w - v[idx[0]])).norm() > 1e-6 * scale) return false;
      for (int j = 1; j < k; ++j) lam[j] = c[j - 1];
      lam[0] = 1 - c.sum();
      for (int j = 0; j < k; ++j) {
        if (lam[j] < -1e-9) return false;
      }
    }
    *lambda = lam;
    return true;
  };
  const int m = static_cast<int>(on.size());
  std::vector<int> best;
  Eigen::Vector3d lam;
  for (int size = 1; size <= 3 && best.empty(); ++size) {
    for (int i = 0; i < m && best.empty(); ++i) {
      for (int j = (size > 1 ? i + 1 : m); (size > 1 ? j < m : j == m) && best.empty(); ++j) {
        for (int k = (size > 2 ? j + 1 : m); (size > 2 ? k < m : k == m) && best.empty(); ++k) {
          std::vector<int> idx = {on[i]};
          if (size > 1) idx.push_back(on[j]);
          if (size > 2) idx.push_back(on[k]);
          if (try_set(idx, &lam)) best = idx;
        }
      }
    }
  }
  if (best.empty()) {
    SplitBySupports(q, d);
    return;
  }
  double alpha = 0;
  Eigen::Vector3d pa = Eigen::Vector3d::Zero(), pb = Eigen::Vector3d::Zero();
  for (std::size_t j = 0; j < best.size(); ++j) {
    const double l = std::max(0.0, lam[j]);
    if (best[j] < 8) {
      alpha += l;
      pa += l * v[best[j]];
    } else {
      pb += l * v[best[j]];
    }
  }
  alpha = std::clamp(alpha, 0.0, 1.0);
  d->alpha = alpha;
  d->witness_a = alpha > 1e-12 ? Eigen::Vector3d(pa / alpha) : BoxSupport(q.body_size, q.a, -n);
  d->witness_b =
      alpha < 1 - 1e-12 ? Eigen::Vector3d(pb / (1 - alpha)) : BoxSupport(q.body_size, q.b, -n);
}

}  // namespace

// A certificate for a separated pair: the gap between the query volume and the obstacle along
// the unit direction `n` (obstacle towards robot), min over the volume of n.x minus max over the
// obstacle of n.y. Any direction gives a lower bound on the distance; along the true witness
// direction it equals the distance. Meshes come as single-triangle pieces.
double GapAlong(const QueryVolume& q, const Obstacle& o, const Eigen::Vector3d& n) {
  double robot = std::numeric_limits<double>::infinity();
  for (const Eigen::Vector3d& c : BoxCorners(q.body_size)) {
    robot = std::min(robot, n.dot(q.a.ToWorld(c)));
    if (q.swept) robot = std::min(robot, n.dot(q.b.ToWorld(c)));
  }
  const Eigen::Vector3d t = o.pose.translation();
  const Eigen::Matrix3d r = o.pose.linear();
  double obstacle = 0;
  switch (o.type) {
    case ShapeType::kBox:
    case ShapeType::kVoxel:
      obstacle = n.dot(t);
      for (int i = 0; i < 3; ++i) obstacle += 0.5 * o.size[i] * std::abs(n.dot(r.col(i)));
      break;
    case ShapeType::kSphere:
      obstacle = n.dot(t) + o.radius;
      break;
    case ShapeType::kCylinder: {
      const double along = n.dot(r.col(2));
      obstacle = n.dot(t) + 0.5 * o.length * std::abs(along) +
                 o.radius * std::sqrt(std::max(0.0, 1.0 - along * along));
      break;
    }
    case ShapeType::kMesh: {  // a piece: one triangle
      obstacle = -std::numeric_limits<double>::infinity();
      for (const Eigen::Vector3d& v : o.vertices) obstacle = std::max(obstacle, n.dot(o.pose * v));
      break;
    }
  }
  return robot - obstacle;
}

struct CollisionWorld::Impl {
  CollisionWorldOptions options;
  std::vector<Obstacle> obstacles;
  // The collision objects' shapes: every obstacle, except that a mesh is one piece per triangle
  // (so that each triangle's distance is certified like any primitive's; FCL's BVH mesh distance
  // overestimated 0.3% of box-to-wall cases by up to 2.5 cm, found by the randomized safety
  // property). owner[k]: the obstacle piece k belongs to.
  std::vector<Obstacle> pieces;
  std::vector<std::size_t> owner;
  std::vector<std::unique_ptr<CollisionObjectd>> objects;
  fcl::DynamicAABBTreeCollisionManagerd manager;
  internal::AabbGrid grid;  // the candidate queries' broadphase (aabb_grid.h)
  std::size_t num_voxels = 0;
  std::size_t num_cloud_boxes = 0;
  std::size_t num_closed_gaps = 0;
  MapReport map_report;
  Eigen::Vector3d scene_min = Eigen::Vector3d::Zero(), scene_max = Eigen::Vector3d::Zero();
  // The cloud's boxes are obstacles [first_cloud, obstacles.size()): the first cloud_plain grown
  // by the noise margin, the rest (rims) by it and the rim margin (AddCloudBoxes).
  std::size_t first_cloud = 0, cloud_plain = 0;
  double voxel_size = 0;  // 0: no obstacle cloud

  // True when the segment from a to b (world frame) meets piece i: exact for every shape, cloud
  // boxes as their voxels (without Growth) (SightLineFree).
  bool PieceMeetsSegment(std::size_t i, const Eigen::Vector3d& a, const Eigen::Vector3d& b) const;

  // How much AddCloudBoxes grew obstacle `i` beyond its voxels (0 for every other shape).
  double Growth(std::size_t i) const {
    if (i < first_cloud) return 0;
    return i - first_cloud < cloud_plain ? map_report.margin
                                         : map_report.margin + map_report.rim_margin;
  }

  // The steps of Create, in order: the cloud's boxes appended to the obstacles, the pieces (a
  // mesh split into its triangles), the FCL objects and their broadphase.
  Status AddCloudBoxes(const Scene& scene, const StopCondition& stop);
  void SplitIntoPieces();
  Status BuildObjects(const StopCondition& stop);

  QueryVolume BodyVolume(const Eigen::Vector3d& size, const Pose& pose) const {
    QueryVolume q;
    q.body_size = size;
    q.a = q.b = pose;
    q.object = std::make_unique<CollisionObjectd>(
        std::make_shared<fcl::Boxd>(size.x(), size.y(), size.z()), ToFcl(pose.ToIsometry()));
    return q;
  }

  QueryVolume SweptVolume(const Eigen::Vector3d& size, const Pose& a, const Pose& b) const {
    QueryVolume q;
    q.swept = true;
    q.body_size = size;
    q.a = a;
    q.b = b;
    // The hull of the 16 corners; FCL's GJK needs only the support mapping (a linear scan over
    // the vertices below its edge-walking threshold of 32), so no face list is built.
    auto verts = std::make_shared<std::vector<Eigen::Vector3d>>();
    verts->reserve(16);
    for (const auto& c : BoxCorners(size)) {
      verts->push_back(a.ToWorld(c));
      verts->push_back(b.ToWorld(c));
    }
    auto faces = std::make_shared<std::vector<int>>();
    q.object = std::make_unique<CollisionObjectd>(
        std::make_shared<fcl::Convexd>(verts, 0, faces, false), fcl::Transform3d::Identity());
    return q;
  }

  ObstacleDistance GjkDistance(const QueryVolume& q, std::size_t index,
                               fcl::GJKSolverType solver) const {
    fcl::DistanceRequestd request;
    request.enable_nearest_points = true;
    request.enable_signed_distance = false;
    request.gjk_solver_type = solver;
    // The witness points converge more slowly than the distance, and gradients need them: ask
    // for far more than the default 1e-6.
    request.distance_tolerance = 1e-12;
    fcl::DistanceResultd result;
    fcl::distance(q.object.get(), objects[index].get(), request, result);
    ObstacleDistance d;
    d.obstacle = index;
    d.distance = result.min_distance;
    d.point_on_robot = result.nearest_points[0];
    d.point_on_obstacle = result.nearest_points[1];
    return d;
  }

  // GJK's distance is an estimate from above and either of FCL's solvers can stop short of the
  // true distance on some configurations. A separated result counts only when the gap along its
  // own witness direction confirms it within kCertifyTolerance; otherwise the other solver is
  // tried, and the better certified gap (a lower bound, hence conservative) is the distance.
  void Certify(const QueryVolume& q, std::size_t index, ObstacleDistance* d) const {
    constexpr double kCertifyTolerance = 1e-7;  // metres
    const auto gap = [&](const ObstacleDistance& e) {
      const Eigen::Vector3d n = e.point_on_robot - e.point_on_obstacle;
      if (!(e.distance > options.contact_tolerance) || !(n.norm() > 1e-12)) {
        return -std::numeric_limits<double>::infinity();
      }
      return GapAlong(q, pieces[index], n.normalized());
    };
    if (!(d->distance > options.contact_tolerance)) return;  // overlapping: the collide path
    double best = gap(*d);
    if (best >= d->distance - kCertifyTolerance) return;
    ObstacleDistance other = GjkDistance(q, index, fcl::GST_LIBCCD);
    const double other_gap = gap(other);
    if (other_gap >= other.distance - kCertifyTolerance && other.distance < d->distance) {
      *d = other;
      return;
    }
    if (other_gap > best) {
      *d = other;
      best = other_gap;
    }
    // Neither confirmed: the certified gap, shrinking the witness segment to it.
    if (best > options.contact_tolerance) {
      const Eigen::Vector3d n = (d->point_on_robot - d->point_on_obstacle).normalized();
      d->point_on_robot = d->point_on_obstacle + best * n;
      d->distance = best;
    } else {
      d->distance = 0;  // not certifiably separated: treated as touching (the collide path)
    }
  }

  ObstacleDistance Narrow(const QueryVolume& q, std::size_t index, bool exact_split) const {
    // Separated: FCL's own GJK (GST_INDEP). Not libccd's: on aligned configurations (parallel
    // faces: a level vehicle beside axis-aligned voxel boxes) FCL 0.7's libccd distance
    // overestimates, by up to 0.7 m in 2% of grid-snapped box, cylinder and sphere cases, and by
    // 0.31 m for the swept hull in a case the collision-world fuzzer found (FCL issue #508; the
    // regression inputs are in tests/fuzz/corpus and collision_world_test). An overestimated
    // distance is an unsafe one. FCL's EPA, which its signed-distance mode uses for penetration,
    // asserts and can loop forever on near-degenerate polytopes (FCL issues #322, #578), so it is
    // never called: overlapping pairs go through FCL's collision query instead, whose penetration
    // depth is exact for box-box and sphere-box and from MPR otherwise.
    ObstacleDistance d = GjkDistance(q, index, fcl::GST_INDEP);
    Certify(q, index, &d);
    bool have_normal = false;
    if (!(d.distance > options.contact_tolerance)) {
      fcl::CollisionRequestd creq;
      creq.enable_contact = true;
      creq.num_max_contacts = 64;
      creq.gjk_solver_type = fcl::GST_LIBCCD;
      fcl::CollisionResultd cres;
      fcl::collide(q.object.get(), objects[index].get(), creq, cres);
      if (cres.isCollision()) {
        const fcl::Contactd* deepest = nullptr;
        for (std::size_t k = 0; k < cres.numContacts(); ++k) {
          const fcl::Contactd& c = cres.getContact(k);
          if (!deepest || c.penetration_depth > deepest->penetration_depth) deepest = &c;
        }
        double depth = deepest ? std::max(0.0, deepest->penetration_depth) : 0.0;
        d.distance = -depth;
        if (deepest && deepest->normal.allFinite() && deepest->normal.norm() > 1e-12) {
          // FCL's contact normal points from the first object (robot) into the second.
          d.normal = -deepest->normal.normalized();
          d.point_on_robot = deepest->pos - 0.5 * depth * d.normal;
          d.point_on_obstacle = deepest->pos + 0.5 * depth * d.normal;
          have_normal = true;
        }
      } else {
        d.distance = std::max(0.0, d.distance);
      }
    }
    if (!have_normal) {
      const Eigen::Vector3d n = d.point_on_robot - d.point_on_obstacle;
      if (d.distance > options.contact_tolerance && n.norm() > 1e-12) {
        d.normal = n.normalized();
      } else {
        // Touching with no usable witness direction: centre-to-centre, the right side for convex
        // shapes in contact.
        const Eigen::Vector3d c_robot = 0.5 * (q.a.position + q.b.position);
        const Eigen::Vector3d cc = c_robot - objects[index]->getTranslation();
        d.normal = cc.norm() > 1e-12 ? cc.normalized() : Eigen::Vector3d::UnitZ();
      }
    }
    d.witness_a = d.witness_b = d.point_on_robot;
    if (q.swept) SplitSweptWitness(q, exact_split, &d);
    d.obstacle = owner[index];
    return d;
  }

  struct Candidate {
    double gap;  // distance between the bounding boxes: a lower bound on the true distance
    std::size_t index;
  };

  // Obstacles whose bounding box comes within `reach` of the query's, by increasing gap.
  // FCL's tree: every object whose bounding box meets [lo, hi], through a probe box.
  template <typename F>
  void TreeOverlaps(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, F& f) const {
    const Eigen::Vector3d ext = hi - lo;
    fcl::Transform3d t = fcl::Transform3d::Identity();
    t.translation() = 0.5 * (lo + hi);
    CollisionObjectd probe(std::make_shared<fcl::Boxd>(ext.x(), ext.y(), ext.z()), t);
    struct Data {
      F* f;
      CollisionObjectd* probe;
    };
    auto cb = [](CollisionObjectd* o1, CollisionObjectd* o2, void* p) {
      auto* d = static_cast<Data*>(p);
      CollisionObjectd* other = o1 == d->probe ? o2 : o1;
      (*d->f)(static_cast<std::size_t>(reinterpret_cast<std::uintptr_t>(other->getUserData())));
      return false;
    };
    Data data{&f, &probe};
    manager.collide(&probe, &data, cb);
  }

  std::vector<Candidate> Candidates(const QueryVolume& q, double reach) const {
    const fcl::AABBd& box = q.object->getAABB();
    const Eigen::Vector3d lo = box.min_ - Eigen::Vector3d::Constant(reach);
    const Eigen::Vector3d hi = box.max_ + Eigen::Vector3d::Constant(reach);
    // The grid reports the boxes that meet the reach-inflated box; the Euclidean gap between the
    // two bounding boxes then drops the corners of that box.
    std::vector<Candidate> out;
    auto consider = [&](std::size_t i) {
      const fcl::AABBd& b = objects[i]->getAABB();
      const double gap = (b.min_ - box.max_).cwiseMax(box.min_ - b.max_).cwiseMax(0.0).norm();
      if (gap <= reach) out.push_back({gap, i});
    };
    if (options.candidates == CandidateIndex::kGrid) {
      grid.ForEachOverlap(lo, hi, consider);
    } else {
      TreeOverlaps(lo, hi, consider);
    }
    std::sort(out.begin(), out.end(), [](const Candidate& x, const Candidate& y) {
      return x.gap != y.gap ? x.gap < y.gap : x.index < y.index;
    });
    return out;
  }

  // Farthest any obstacle AABB can be from the query's AABB: beyond this reach all are candidates.
  double MaxUsefulReach(const QueryVolume& q) const {
    const fcl::AABBd& box = q.object->getAABB();
    const Eigen::Vector3d far = (scene_max - box.min_).cwiseMax(box.max_ - scene_min);
    return far.cwiseMax(Eigen::Vector3d::Zero()).norm() + 1.0;
  }

  static void Finish(const DistanceQuery& query, double reach, DistanceResult* r) {
    auto& c = r->contacts;
    c.erase(std::remove_if(c.begin(), c.end(),
                           [reach](const ObstacleDistance& d) { return !(d.distance <= reach); }),
            c.end());
    std::sort(c.begin(), c.end(), [](const ObstacleDistance& x, const ObstacleDistance& y) {
      return x.distance != y.distance ? x.distance < y.distance : x.obstacle < y.obstacle;
    });
    // One contact per obstacle (a mesh's triangles are pieces of one): its nearest.
    std::unordered_set<std::size_t> seen;
    c.erase(std::remove_if(
                c.begin(), c.end(),
                [&seen](const ObstacleDistance& d) { return !seen.insert(d.obstacle).second; }),
            c.end());
    if (!query.all_within_reach && c.size() > 1) c.resize(1);
    if (query.all_within_reach && !c.empty() && std::isfinite(query.band)) {
      const double cut = c.front().distance + query.band;
      c.erase(std::find_if(c.begin(), c.end(),
                           [cut](const ObstacleDistance& d) { return d.distance > cut; }),
              c.end());
    }
    if (query.all_within_reach && query.max_contacts > 0 && c.size() > query.max_contacts) {
      c.resize(query.max_contacts);
    }
  }

  DistanceResult Query(const QueryVolume& q, const DistanceQuery& query) const {
    DistanceResult r;
    if (objects.empty()) return r;
    const double limit = MaxUsefulReach(q);
    if (query.all_within_reach) {
      const double reach = std::isfinite(query.reach) ? std::max(0.0, query.reach) : limit;
      const std::size_t k = query.max_contacts;
      // (distance, index) order; with a limit, a max-heap of the k best so far whose worst bounds
      // the remaining candidates (sorted by box gap, a lower bound of the distance).
      auto before = [](const ObstacleDistance& x, const ObstacleDistance& y) {
        return x.distance != y.distance ? x.distance < y.distance : x.obstacle < y.obstacle;
      };
      double nearest = std::numeric_limits<double>::infinity();
      for (const Candidate& c : Candidates(q, reach)) {
        if (k > 0 && r.contacts.size() == k && c.gap > std::max(0.0, r.contacts.front().distance)) {
          break;
        }
        // A candidate whose boxes are apart is at least its gap away; every later one is beyond
        // the band of the nearest so far (which can only come closer). Boxes that overlap (gap
        // 0) bound nothing: any of them may be the deepest.
        if (c.gap > std::max(0.0, nearest + query.band)) break;
        ObstacleDistance d = Narrow(q, c.index, query.exact_split);
        ++r.narrowphase_tests;
        nearest = std::min(nearest, d.distance);
        // A mesh's pieces are one obstacle: keep only its nearest among the k.
        auto same =
            k == 0
                ? r.contacts.end()
                : std::find_if(r.contacts.begin(), r.contacts.end(),
                               [&](const ObstacleDistance& e) { return e.obstacle == d.obstacle; });
        if (same != r.contacts.end()) {
          if (before(d, *same)) {
            *same = d;
            std::make_heap(r.contacts.begin(), r.contacts.end(), before);
          }
          continue;
        }
        if (k == 0) {
          r.contacts.push_back(d);
        } else if (r.contacts.size() < k) {
          r.contacts.push_back(d);
          std::push_heap(r.contacts.begin(), r.contacts.end(), before);
        } else if (before(d, r.contacts.front())) {
          std::pop_heap(r.contacts.begin(), r.contacts.end(), before);
          r.contacts.back() = d;
          std::push_heap(r.contacts.begin(), r.contacts.end(), before);
        }
      }
      Finish(query, query.reach, &r);
      return r;
    }
    // Nearest: branch and bound over candidates by increasing box gap, which bounds the true
    // distance from below. Unbounded queries grow the reach until something lies within it:
    // every obstacle within distance `reach` is a candidate, so the best one then is the nearest.
    std::optional<ObstacleDistance> best;
    std::unordered_set<std::size_t> tested;
    const bool bounded = std::isfinite(query.reach);
    double reach = bounded ? std::max(0.0, query.reach) : std::max(1e-3, query.initial_reach);
    while (true) {
      const bool last = bounded || reach >= limit;
      for (const Candidate& c : Candidates(q, bounded ? reach : std::min(reach, limit))) {
        // Penetrating obstacles all have gap 0, and any of them may be the deepest.
        if (best && c.gap > std::max(0.0, best->distance)) break;
        if (!tested.insert(c.index).second) continue;
        ObstacleDistance d = Narrow(q, c.index, query.exact_split);
        if (!best || d.distance < best->distance ||
            (d.distance == best->distance && d.obstacle < best->obstacle)) {
          best = d;
        }
      }
      if (last || (best && best->distance <= reach)) break;
      reach *= 2.0;
    }
    r.narrowphase_tests = tested.size();
    if (best && (!bounded || best->distance <= query.reach)) r.contacts.push_back(*best);
    return r;
  }

  DistanceResult BruteForce(const QueryVolume& q, const DistanceQuery& query) const {
    DistanceResult r;
    for (std::size_t i = 0; i < objects.size(); ++i)
      r.contacts.push_back(Narrow(q, i, query.exact_split));
    r.narrowphase_tests = objects.size();
    Finish(query, query.reach, &r);
    return r;
  }
};

const char* ToString(CandidateIndex i) {
  switch (i) {
    case CandidateIndex::kGrid:
      return "grid";
    case CandidateIndex::kFclTree:
      return "fcl_tree";
  }
  return "UNKNOWN";
}

const char* ToString(CloudRepresentation r) {
  switch (r) {
    case CloudRepresentation::kMergedBoxes:
      return "merged_boxes";
    case CloudRepresentation::kVoxelBoxes:
      return "voxel_boxes";
  }
  return "UNKNOWN";
}

CollisionWorld::CollisionWorld(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
CollisionWorld::CollisionWorld(CollisionWorld&&) noexcept = default;
CollisionWorld& CollisionWorld::operator=(CollisionWorld&&) noexcept = default;
CollisionWorld::~CollisionWorld() = default;

StatusOr<CollisionWorld> CollisionWorld::Create(const Scene& scene,
                                                const CollisionWorldOptions& options) {
  return Create(scene, options, StopCondition::Never());
}

namespace {
Status Stopped(StopReason reason, const char* stage) {
  return Status::Cancelled(std::string("stopped (") + ToString(reason) + ") " + stage);
}
}  // namespace

Status CollisionWorld::Impl::AddCloudBoxes(const Scene& scene, const StopCondition& stop) {
  if (scene.obstacle_cloud.empty()) return Status::Ok();
  const double v = scene.voxel_size;
  StatusOr<internal::VoxelBoxes> cells = internal::VoxelizeCloud(
      scene.obstacle_cloud, v, options.cloud == CloudRepresentation::kMergedBoxes,
      options.close_single_voxel_gaps, options.interpretation);
  if (!cells.ok()) return cells.status();
  if (const StopReason r = stop.Check(); r != StopReason::kNone) {
    return Stopped(r, "after voxelizing the obstacle cloud");
  }
  num_voxels = cells->num_voxels;
  num_closed_gaps = cells->filled;
  num_cloud_boxes = cells->boxes.size() + cells->rim_boxes.size();
  map_report = cells->report;
  // The noise margin grows every box on each side: the body then clears the samples' surface
  // by the clearance plus the margin (a box grown by m contains the box's m-neighbourhood); the
  // rims' boxes grow by the rim margin besides.
  const double m = map_report.margin;  // 0 unless the stage ran
  obstacles.reserve(obstacles.size() + num_cloud_boxes);
  first_cloud = obstacles.size();
  cloud_plain = cells->boxes.size();
  voxel_size = v;
  const auto add = [&](const internal::VoxelBox& b, double grow) {
    Obstacle o;
    o.type = ShapeType::kVoxel;
    Eigen::Vector3d lo, hi;
    for (int a = 0; a < 3; ++a) {
      lo[a] = double(b.lo[a]) * v - grow;
      hi[a] = double(b.hi[a] + 1) * v + grow;
    }
    o.size = hi - lo;
    o.pose.translation() = 0.5 * (lo + hi);
    obstacles.push_back(o);
  };
  for (const internal::VoxelBox& b : cells->boxes) add(b, m);
  for (const internal::VoxelBox& b : cells->rim_boxes) add(b, m + map_report.rim_margin);
  return Status::Ok();
}

void CollisionWorld::Impl::SplitIntoPieces() {
  for (std::size_t i = 0; i < obstacles.size(); ++i) {
    const Obstacle& o = obstacles[i];
    if (o.type != ShapeType::kMesh) {
      pieces.push_back(o);
      owner.push_back(i);
      continue;
    }
    for (const Eigen::Vector3i& t : o.triangles) {
      Obstacle piece;
      piece.type = ShapeType::kMesh;
      piece.pose = o.pose;
      piece.vertices = {o.vertices[t[0]], o.vertices[t[1]], o.vertices[t[2]]};
      piece.triangles = {Eigen::Vector3i(0, 1, 2)};
      pieces.push_back(std::move(piece));
      owner.push_back(i);
    }
  }
}

Status CollisionWorld::Impl::BuildObjects(const StopCondition& stop) {
  std::vector<CollisionObjectd*> raw;
  raw.reserve(pieces.size());
  // Boxes of equal extents share one geometry (thousands of single voxels; saves an allocation
  // each).
  std::map<std::tuple<double, double, double>, GeometryPtr> box_geometry;
  for (std::size_t i = 0; i < pieces.size(); ++i) {
    if (i % kStopCheckEvery == kStopCheckEvery - 1) {
      if (const StopReason r = stop.Check(); r != StopReason::kNone) {
        return Stopped(r, "while building the collision objects");
      }
    }
    const Obstacle& o = pieces[i];
    GeometryPtr geometry;
    if (o.type == ShapeType::kMesh) {
      // A triangle as a three-vertex convex (FCL's TriangleP has no distance to boxes or convex
      // hulls); GJK needs only its support mapping, as for the swept hull.
      auto verts = std::make_shared<std::vector<Eigen::Vector3d>>(o.vertices);
      geometry =
          std::make_shared<fcl::Convexd>(verts, 0, std::make_shared<std::vector<int>>(), false);
    } else if (o.type == ShapeType::kVoxel) {
      GeometryPtr& shared = box_geometry[{o.size.x(), o.size.y(), o.size.z()}];
      if (!shared) shared = MakeGeometry(o);
      geometry = shared;
    } else {
      geometry = MakeGeometry(o);
    }
    auto obj = std::make_unique<CollisionObjectd>(geometry, ToFcl(o.pose));
    obj->setUserData(reinterpret_cast<void*>(static_cast<std::uintptr_t>(i)));
    obj->computeAABB();
    const fcl::AABBd& box = obj->getAABB();
    scene_min = i == 0 ? box.min_ : scene_min.cwiseMin(box.min_);
    scene_max = i == 0 ? box.max_ : scene_max.cwiseMax(box.max_);
    raw.push_back(obj.get());
    objects.push_back(std::move(obj));
  }
  manager.registerObjects(raw);
  manager.setup();
  if (options.candidates != CandidateIndex::kGrid) return Status::Ok();
  std::vector<Eigen::Vector3d> lo, hi;
  lo.reserve(objects.size());
  hi.reserve(objects.size());
  for (const auto& o : objects) {
    lo.push_back(o->getAABB().min_);
    hi.push_back(o->getAABB().max_);
  }
  grid = internal::AabbGrid(lo, hi);
  return Status::Ok();
}

StatusOr<CollisionWorld> CollisionWorld::Create(const Scene& scene,
                                                const CollisionWorldOptions& options,
                                                const StopCondition& stop) {
  StatusOr<ValidatedScene> valid = ValidatedScene::Check(scene, "scene.");
  if (!valid.ok()) return valid.status();
  return Create(*valid, options, stop);
}

StatusOr<CollisionWorld> CollisionWorld::Create(const ValidatedScene& valid,
                                                const CollisionWorldOptions& options,
                                                const StopCondition& stop) {
  const Scene& scene = valid.get();
  auto impl = std::make_unique<Impl>();
  impl->options = options;
  impl->obstacles = scene.obstacles;
  AQUAVIS_RETURN_IF_ERROR(impl->AddCloudBoxes(scene, stop));
  impl->SplitIntoPieces();
  AQUAVIS_RETURN_IF_ERROR(impl->BuildObjects(stop));
  return CollisionWorld(std::move(impl));
}

const std::vector<Obstacle>& CollisionWorld::obstacles() const { return impl_->obstacles; }
std::size_t CollisionWorld::num_voxels() const { return impl_->num_voxels; }
const MapReport& CollisionWorld::map_report() const { return impl_->map_report; }
Eigen::AlignedBox3d CollisionWorld::bounds() const {
  if (impl_->objects.empty()) return {};
  return {impl_->scene_min, impl_->scene_max};
}
std::size_t CollisionWorld::num_cloud_boxes() const { return impl_->num_cloud_boxes; }
std::size_t CollisionWorld::num_closed_gaps() const { return impl_->num_closed_gaps; }

DistanceResult CollisionWorld::BodyDistance(const Eigen::Vector3d& body_size, const Pose& pose,
                                            const DistanceQuery& query) const {
  return impl_->Query(impl_->BodyVolume(body_size, pose), query);
}

DistanceResult CollisionWorld::SweptDistance(const Eigen::Vector3d& body_size, const Pose& a,
                                             const Pose& b, const DistanceQuery& query) const {
  return impl_->Query(impl_->SweptVolume(body_size, a, b), query);
}

DistanceResult CollisionWorld::BodyDistanceBruteForce(const Eigen::Vector3d& body_size,
                                                      const Pose& pose,
                                                      const DistanceQuery& query) const {
  return impl_->BruteForce(impl_->BodyVolume(body_size, pose), query);
}

DistanceResult CollisionWorld::SweptDistanceBruteForce(const Eigen::Vector3d& body_size,
                                                       const Pose& a, const Pose& b,
                                                       const DistanceQuery& query) const {
  return impl_->BruteForce(impl_->SweptVolume(body_size, a, b), query);
}

bool CollisionWorld::SegmentFree(const Eigen::Vector3d& from, const Eigen::Vector3d& to) const {
  const Eigen::Vector3d axis = to - from;
  const double len = axis.norm();
  if (len < 1e-9 || impl_->objects.empty()) return true;
  fcl::Transform3d t = fcl::Transform3d::Identity();
  t.linear() =
      Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), axis / len).toRotationMatrix();
  t.translation() = 0.5 * (from + to);
  // A capsule of negligible radius stands in for the segment.
  CollisionObjectd seg(std::make_shared<fcl::Capsuled>(1e-4, len), t);
  struct Data {
    const Impl* impl;
    CollisionObjectd* seg;
    bool hit = false;
  } data{impl_.get(), &seg};
  auto cb = [](CollisionObjectd* o1, CollisionObjectd* o2, void* p) {
    auto* d = static_cast<Data*>(p);
    CollisionObjectd* other = o1 == d->seg ? o2 : o1;
    fcl::CollisionRequestd req;
    req.gjk_solver_type = fcl::GST_LIBCCD;
    fcl::CollisionResultd res;
    fcl::collide(d->seg, other, req, res);
    d->hit = res.isCollision();
    return d->hit;  // stop at the first hit
  };
  impl_->manager.collide(&seg, &data, cb);
  return !data.hit;
}

namespace {

// The slab test: true when the segment a + t (b - a), t in [0, 1], meets the box [lo, hi].
bool SegmentMeetsBox(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& lo,
                     const Eigen::Vector3d& hi) {
  double t0 = 0, t1 = 1;
  const Eigen::Vector3d d = b - a;
  for (int k = 0; k < 3; ++k) {
    if (std::abs(d[k]) < 1e-15) {
      if (a[k] < lo[k] || a[k] > hi[k]) return false;
      continue;
    }
    double u = (lo[k] - a[k]) / d[k], w = (hi[k] - a[k]) / d[k];
    if (u > w) std::swap(u, w);
    t0 = std::max(t0, u);
    t1 = std::min(t1, w);
    if (t0 > t1) return false;
  }
  return true;
}

// The segment (shape frame) meets the sphere of radius r about the origin: its closest point is
// within r.
bool SegmentMeetsSphere(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double r) {
  const Eigen::Vector3d d = b - a;
  const double dd = d.squaredNorm();
  const double t = dd > 0 ? std::clamp(-a.dot(d) / dd, 0.0, 1.0) : 0.0;
  return (a + t * d).squaredNorm() <= r * r;
}

// The segment (shape frame) meets the cylinder of radius r about the z axis, |z| <= half: the
// parameter interval inside the slab and the one inside the infinite cylinder overlap.
bool SegmentMeetsCylinder(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double r,
                          double half) {
  const Eigen::Vector3d d = b - a;
  double t0 = 0, t1 = 1;
  if (std::abs(d.z()) < 1e-15) {
    if (std::abs(a.z()) > half) return false;
  } else {
    double u = (-half - a.z()) / d.z(), w = (half - a.z()) / d.z();
    if (u > w) std::swap(u, w);
    t0 = std::max(t0, u);
    t1 = std::min(t1, w);
  }
  const double qa = d.head<2>().squaredNorm(), qb = a.head<2>().dot(d.head<2>());
  const double qc = a.head<2>().squaredNorm() - r * r;
  if (qa < 1e-30) return qc <= 0 && t0 <= t1;
  const double disc = qb * qb - qa * qc;  // the roots of qa t^2 + 2 qb t + qc
  if (disc < 0) return false;
  const double s = std::sqrt(disc);
  t0 = std::max(t0, (-qb - s) / qa);
  t1 = std::min(t1, (-qb + s) / qa);
  return t0 <= t1;
}

// The segment meets the triangle (Moller and Trumbore's test, both faces).
bool SegmentMeetsTriangle(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                          const std::vector<Eigen::Vector3d>& v) {
  const Eigen::Vector3d d = b - a, e1 = v[1] - v[0], e2 = v[2] - v[0];
  const Eigen::Vector3d p = d.cross(e2);
  const double det = e1.dot(p);
  if (std::abs(det) < 1e-15) return false;  // parallel: a sight line along a plane sees past it
  const Eigen::Vector3d s = a - v[0];
  const double u = s.dot(p) / det;
  if (u < 0 || u > 1) return false;
  const Eigen::Vector3d q = s.cross(e1);
  const double w = d.dot(q) / det;
  if (w < 0 || u + w > 1) return false;
  const double t = e2.dot(q) / det;
  return t >= 0 && t <= 1;
}

}  // namespace

bool CollisionWorld::SightLineFree(const Eigen::Vector3d& eye, const Eigen::Vector3d& target,
                                   double end_tolerance) const {
  const Eigen::Vector3d ray = target - eye;
  const double len = ray.norm();
  // Cloud boxes leave end_tolerance of the line untested, the other shapes at most 1 mm.
  const double cloud_tol = end_tolerance;
  const double shape_tol = std::min(end_tolerance, kPrimitiveSightTolerance);
  if (len <= shape_tol || impl_->objects.empty()) return true;
  const auto cut = [&](double tol) { return eye + ray * (std::max(0.0, len - tol) / len); };
  const Eigen::Vector3d shape_end = cut(shape_tol), cloud_end = cut(cloud_tol);
  const auto meets = [&](std::size_t i) {
    const bool voxel = impl_->pieces[i].type == ShapeType::kVoxel;
    return impl_->PieceMeetsSegment(i, eye, voxel ? cloud_end : shape_end);
  };
  if (impl_->options.candidates == CandidateIndex::kGrid) {
    // The grid, queried with the boxes of pieces of the line about two cells long (a long
    // diagonal line's own box would hold most of the map), in order from the eye, stopping at
    // the first piece met.
    const double span = len - shape_tol;
    const double cell = std::max(impl_->grid.cell(), internal::AabbGrid::kMinCell);
    const int chunks = std::max(1, static_cast<int>(std::ceil(span / (2 * cell))));
    bool hit = false;
    for (int c = 0; c < chunks && !hit; ++c) {
      const Eigen::Vector3d p0 = eye + (shape_end - eye) * (double(c) / chunks);
      const Eigen::Vector3d p1 = eye + (shape_end - eye) * (double(c + 1) / chunks);
      const Eigen::Vector3d lo = p0.cwiseMin(p1).array() - 1e-9,
                            hi = p0.cwiseMax(p1).array() + 1e-9;
      impl_->grid.ForEachOverlap(lo, hi, [&](std::size_t i) { hit = hit || meets(i); });
    }
    return !hit;
  }
  fcl::Transform3d t = fcl::Transform3d::Identity();
  t.linear() =
      Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), ray / len).toRotationMatrix();
  t.translation() = 0.5 * (eye + shape_end);
  // The broadphase with a capsule of negligible radius; each candidate tested exactly.
  CollisionObjectd seg(std::make_shared<fcl::Capsuled>(1e-4, len - shape_tol), t);
  struct Data {
    const Impl* impl;
    const CollisionObjectd* seg;
    Eigen::Vector3d a, shape_end, cloud_end;
    bool hit = false;
  } data{impl_.get(), &seg, eye, shape_end, cloud_end};
  auto cb = [](CollisionObjectd* o1, CollisionObjectd* o2, void* p) {
    auto* d = static_cast<Data*>(p);
    CollisionObjectd* other = o1 == d->seg ? o2 : o1;
    const auto i = static_cast<std::size_t>(reinterpret_cast<std::uintptr_t>(other->getUserData()));
    const bool voxel = d->impl->pieces[i].type == ShapeType::kVoxel;
    d->hit = d->impl->PieceMeetsSegment(i, d->a, voxel ? d->cloud_end : d->shape_end);
    return d->hit;  // stop at the first hit
  };
  impl_->manager.collide(&seg, &data, cb);
  return !data.hit;
}

bool CollisionWorld::Impl::PieceMeetsSegment(std::size_t i, const Eigen::Vector3d& a,
                                             const Eigen::Vector3d& b) const {
  const Obstacle& o = pieces[i];
  const Eigen::Isometry3d inv = o.pose.inverse();
  const Eigen::Vector3d la = inv * a, lb = inv * b;
  switch (o.type) {
    case ShapeType::kVoxel: {
      const Eigen::Vector3d h = 0.5 * o.size - Eigen::Vector3d::Constant(Growth(owner[i]));
      return SegmentMeetsBox(la, lb, -h, h);
    }
    case ShapeType::kBox:
      return SegmentMeetsBox(la, lb, -0.5 * o.size, 0.5 * o.size);
    case ShapeType::kSphere:
      return SegmentMeetsSphere(la, lb, o.radius);
    case ShapeType::kCylinder:
      return SegmentMeetsCylinder(la, lb, o.radius, 0.5 * o.length);
    case ShapeType::kMesh:  // a piece is one triangle (SplitIntoPieces)
      return SegmentMeetsTriangle(la, lb, o.vertices);
  }
  return true;
}

double CollisionWorld::sight_tolerance() const {
  return impl_->voxel_size > 0 ? std::sqrt(3.0) * impl_->voxel_size : kPrimitiveSightTolerance;
}

}  // namespace aquavis
