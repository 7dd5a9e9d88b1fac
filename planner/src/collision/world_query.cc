#include <fcl/geometry/shape/box.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <unordered_set>

#include "collision/world_impl.h"

namespace aquavis {

using fcl::CollisionObjectd;
using internal::QueryVolume;

namespace {

// FCL's tree (CandidateIndex::kFclTree): f(i) for every object whose bounding box meets [lo, hi],
// through a probe box.
template <typename F>
void TreeOverlaps(const fcl::DynamicAABBTreeCollisionManagerd& manager, const Eigen::Vector3d& lo,
                  const Eigen::Vector3d& hi, F& f) {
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

// Drops contacts beyond `reach` and keeps each obstacle's nearest, in (distance, obstacle) order;
// then the query's band and count.
void Finish(const DistanceQuery& query, double reach, DistanceResult* r) {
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

}  // namespace

ObstacleDistance CollisionWorld::Impl::GjkDistance(const QueryVolume& q, std::size_t index,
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

void CollisionWorld::Impl::Certify(const QueryVolume& q, std::size_t index,
                                   ObstacleDistance* d) const {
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

ObstacleDistance CollisionWorld::Impl::Narrow(const QueryVolume& q, std::size_t index,
                                              bool exact_split) const {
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

std::vector<CollisionWorld::Impl::Candidate> CollisionWorld::Impl::Candidates(const QueryVolume& q,
                                                                              double reach) const {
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
    TreeOverlaps(manager, lo, hi, consider);
  }
  std::sort(out.begin(), out.end(), [](const Candidate& x, const Candidate& y) {
    return x.gap != y.gap ? x.gap < y.gap : x.index < y.index;
  });
  return out;
}

// Farthest any obstacle AABB can be from the query's AABB: beyond this reach all are candidates.
double CollisionWorld::Impl::MaxUsefulReach(const QueryVolume& q) const {
  const fcl::AABBd& box = q.object->getAABB();
  const Eigen::Vector3d far = (scene_max - box.min_).cwiseMax(box.max_ - scene_min);
  return far.cwiseMax(Eigen::Vector3d::Zero()).norm() + 1.0;
}

DistanceResult CollisionWorld::Impl::Query(const QueryVolume& q, const DistanceQuery& query) const {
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
      auto same = k == 0 ? r.contacts.end()
                         : std::find_if(
                               r.contacts.begin(), r.contacts.end(),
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

DistanceResult CollisionWorld::Impl::BruteForce(const QueryVolume& q,
                                                const DistanceQuery& query) const {
  DistanceResult r;
  for (std::size_t i = 0; i < objects.size(); ++i)
    r.contacts.push_back(Narrow(q, i, query.exact_split));
  r.narrowphase_tests = objects.size();
  Finish(query, query.reach, &r);
  return r;
}

DistanceResult CollisionWorld::BodyDistance(const Eigen::Vector3d& body_size, const Pose& pose,
                                            const DistanceQuery& query) const {
  return impl_->Query(internal::BodyVolume(body_size, pose), query);
}

DistanceResult CollisionWorld::SweptDistance(const Eigen::Vector3d& body_size, const Pose& a,
                                             const Pose& b, const DistanceQuery& query) const {
  return impl_->Query(internal::SweptVolume(body_size, a, b), query);
}

DistanceResult CollisionWorld::BodyDistanceBruteForce(const Eigen::Vector3d& body_size,
                                                      const Pose& pose,
                                                      const DistanceQuery& query) const {
  return impl_->BruteForce(internal::BodyVolume(body_size, pose), query);
}

DistanceResult CollisionWorld::SweptDistanceBruteForce(const Eigen::Vector3d& body_size,
                                                       const Pose& a, const Pose& b,
                                                       const DistanceQuery& query) const {
  return impl_->BruteForce(internal::SweptVolume(body_size, a, b), query);
}

}  // namespace aquavis
