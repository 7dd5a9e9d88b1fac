#include "aquavis/planner/observed_space.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <utility>

#include "aquavis/planner/field_checks.h"
#include "aquavis/planner/motion_clearance.h"

namespace aquavis {
namespace {

struct GridBox {
  Eigen::Vector3d lo, hi;
  bool any = false;
  void Add(const Eigen::Vector3d& p) {
    if (!any) {
      lo = hi = p;
      any = true;
      return;
    }
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
};

// Every position the grid must hold: the origins, the free points and the obstacle cloud (the
// scans' points are part of it). One cell of margin on each side, so that no end sits on the
// grid's outer face.
GridBox BoxOf(const Observations& obs, const PointCloud& cloud) {
  GridBox box;
  for (const SensorScan& s : obs.scans) box.Add(s.origin);
  for (const Eigen::Vector3f& p : obs.free_points) box.Add(p.cast<double>());
  for (const Eigen::Vector3f& p : cloud) box.Add(p.cast<double>());
  const double h = obs.CellSize();
  box.lo.array() -= h;
  box.hi.array() += h;
  return box;
}

Eigen::Vector3d CellCounts(const GridBox& box, double h) {
  return ((box.hi - box.lo) / h).array().floor() + 1.0;
}

Status CheckScan(const std::string& field, const SensorScan& s, std::size_t cloud_size) {
  AQUAVIS_RETURN_IF_ERROR(checks::CheckPosition(field + "origin", s.origin));
  if (s.count == 0) return Status::InvalidArgument(field + "count", "must be at least 1, got 0");
  if (s.first >= cloud_size || s.count > cloud_size - s.first) {
    return Status::InvalidArgument(
        field + "count", "points [" + std::to_string(s.first) + ", " + std::to_string(s.first) +
                             " + " + std::to_string(s.count) + ") run past obstacle_cloud's " +
                             std::to_string(cloud_size) + " points");
  }
  return Status::Ok();
}

// Ranges of one cloud must not overlap: each point was returned once (and the rays cast are
// then at most the cloud's points).
Status CheckDisjoint(const std::string& field, const std::vector<SensorScan>& scans) {
  std::vector<std::pair<std::size_t, std::size_t>> r;  // (first, index)
  for (std::size_t i = 0; i < scans.size(); ++i) r.emplace_back(scans[i].first, i);
  std::sort(r.begin(), r.end());
  for (std::size_t k = 1; k < r.size(); ++k) {
    const SensorScan& prev = scans[r[k - 1].second];
    if (prev.first + prev.count > r[k].first) {
      return Status::InvalidArgument(field + "[" + std::to_string(r[k].second) + "].first",
                                     "point " + std::to_string(r[k].first) + " is also in scans[" +
                                         std::to_string(r[k - 1].second) +
                                         "]; scans' point ranges must not overlap");
    }
  }
  return Status::Ok();
}

// An upper bound on the traversal's steps: each ray steps at most the Manhattan distance of its
// end cells (plus ties).
double RaySteps(const std::vector<SensorScan>& scans, const PointCloud& cloud, double h) {
  double steps = 0;
  for (const SensorScan& s : scans) {
    for (std::size_t i = s.first; i < s.first + s.count; ++i) {
      steps += ((cloud[i].cast<double>() - s.origin) / h).cwiseAbs().sum() + 3;
    }
  }
  return steps;
}

}  // namespace

Status Observations::Validate(const std::string& prefix, const PointCloud& obstacle_cloud) const {
  if (!(std::isfinite(voxel_size) &&
        (voxel_size == 0 || (voxel_size >= 0.02 && voxel_size <= 10)))) {
    return Status::InvalidArgument(
        prefix + "voxel_size",
        "must be 0 (default) or in [0.02, 10] m, got " + checks::Num(voxel_size));
  }
  for (std::size_t i = 0; i < scans.size(); ++i) {
    AQUAVIS_RETURN_IF_ERROR(
        CheckScan(prefix + "scans[" + std::to_string(i) + "].", scans[i], obstacle_cloud.size()));
  }
  AQUAVIS_RETURN_IF_ERROR(CheckDisjoint(prefix + "scans", scans));
  AQUAVIS_RETURN_IF_ERROR(checks::CheckCloud(prefix + "free_points", free_points));
  if (empty()) return Status::Ok();
  const GridBox box = BoxOf(*this, obstacle_cloud);
  const Eigen::Vector3d n = CellCounts(box, CellSize());
  if (n.prod() <= double(kMaxObservationCells)) {
    const double steps = RaySteps(scans, obstacle_cloud, CellSize());
    if (steps > double(kMaxRaySteps)) {
      return Status::InvalidArgument(
          prefix + "voxel_size", "the scans' rays cross up to " + checks::Num(steps) +
                                     " cells of " + checks::Num(CellSize()) +
                                     " m in all, more than 2^28; give a larger voxel_size, got " +
                                     checks::Num(voxel_size));
    }
  } else {
    const Eigen::Vector3d ext = box.hi - box.lo;
    return Status::InvalidArgument(
        prefix + "voxel_size",
        "the observation grid over the origins, free points and obstacle cloud (" +
            checks::Num(ext.x()) + " x " + checks::Num(ext.y()) + " x " + checks::Num(ext.z()) +
            " m) needs " + checks::Num(n.prod()) + " cells of " + checks::Num(CellSize()) +
            " m, more than 2^28; give a larger voxel_size, got " + checks::Num(voxel_size));
  }
  return Status::Ok();
}

ObservedSpace::ObservedSpace(const Observations& obs, const PointCloud& cloud)
    : cell_(obs.CellSize()), inv_cell_(1.0 / cell_) {
  if (obs.empty()) return;
  const GridBox box = BoxOf(obs, cloud);
  lo_ = box.lo;
  dims_ = CellCounts(box, cell_).cast<int>();
  const auto cells = std::uint64_t(dims_.x()) * std::uint64_t(dims_.y()) * std::uint64_t(dims_.z());
  bits_.assign((cells + 63) / 64, 0);
  for (const Eigen::Vector3f& p : obs.free_points) Mark(Index(CellOf(p.cast<double>())));
  // The scans' points are marked as their rays are cast; the others here (the ranges are
  // disjoint: the gaps between them in order).
  std::vector<std::pair<std::size_t, std::size_t>> ranges;
  for (const SensorScan& s : obs.scans) ranges.emplace_back(s.first, s.first + s.count);
  std::sort(ranges.begin(), ranges.end());
  ranges.emplace_back(cloud.size(), cloud.size());
  std::size_t next = 0;
  for (const auto& [first, end] : ranges) {
    for (std::size_t i = next; i < first; ++i) Mark(Index(CellOf(cloud[i].cast<double>())));
    next = end;
  }
  if (obs.scans.empty()) return;
  std::vector<std::uint64_t> ends(bits_.size(), 0);
  for (const SensorScan& s : obs.scans) CastScan(s, cloud, &ends);
}

// One ray per distinct end cell: the points of one surface cell lie within a cell of each other,
// so their rays cross the same cells but near the end; the first point's ray stands for them.
void ObservedSpace::CastScan(const SensorScan& scan, const PointCloud& cloud,
                             std::vector<std::uint64_t>* ends) {
  std::vector<std::int64_t> seen;
  for (std::size_t i = scan.first; i < scan.first + scan.count; ++i) {
    const Eigen::Vector3d p = cloud[i].cast<double>();
    const std::int64_t e = Index(CellOf(p));
    Mark(e);
    std::uint64_t& word = (*ends)[std::size_t(e >> 6)];
    const std::uint64_t bit = std::uint64_t{1} << (e & 63);
    if (word & bit) continue;
    word |= bit;
    seen.push_back(e);
    MarkRay(scan.origin, p);
    ++rays_;
  }
  for (const std::int64_t e : seen) (*ends)[std::size_t(e >> 6)] = 0;
}

// Amanatides and Woo: step into the neighbouring cell across whichever boundary the segment
// meets first. The guard bounds the steps by the Manhattan distance of the end cells (plus ties
// through edges and corners), so rounding cannot make it run on.
void ObservedSpace::MarkRay(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  Eigen::Vector3i c = CellOf(a);
  const Eigen::Vector3i e = CellOf(b);
  const Eigen::Vector3d d = b - a;
  const double inf = std::numeric_limits<double>::infinity();
  Eigen::Vector3i step = Eigen::Vector3i::Zero();
  Eigen::Vector3d t_max = Eigen::Vector3d::Constant(inf);
  Eigen::Vector3d t_delta = Eigen::Vector3d::Constant(inf);
  for (int i = 0; i < 3; ++i) {
    if (d[i] == 0) continue;
    step[i] = d[i] > 0 ? 1 : -1;
    const double boundary = lo_[i] + (c[i] + (d[i] > 0 ? 1 : 0)) * cell_;
    t_max[i] = (boundary - a[i]) / d[i];
    t_delta[i] = cell_ / std::abs(d[i]);
  }
  int guard = (e - c).cwiseAbs().sum() + 3;
  while (c != e && guard-- > 0 && Inside(c)) {
    Mark(Index(c));
    int axis = 0;
    t_max.minCoeff(&axis);
    if (t_max[axis] > 1) break;
    c[axis] += step[axis];
    t_max[axis] += t_delta[axis];
  }
}

bool ObservedSpace::Observed(const Eigen::Vector3d& p) const {
  if (bits_.empty()) return false;
  const Eigen::Vector3i c = RawCell(p);
  if (!Inside(c)) return false;
  const std::int64_t i = Index(c);
  return (bits_[std::size_t(i >> 6)] >> (i & 63)) & 1U;
}

std::int64_t ObservedSpace::Index(const Eigen::Vector3i& c) const {
  return (std::int64_t(c.z()) * dims_.y() + c.y()) * dims_.x() + c.x();
}

// Scalar, with the reciprocal: a million points' cells are most of the build's cost. Within
// the workspace (|p| <= 1e5 m, cells >= 0.02 m) every index fits an int.
Eigen::Vector3i ObservedSpace::RawCell(const Eigen::Vector3d& p) const {
  Eigen::Vector3i c;
  for (int i = 0; i < 3; ++i) c[i] = int(std::floor((p[i] - lo_[i]) * inv_cell_));
  return c;
}

Eigen::Vector3i ObservedSpace::CellOf(const Eigen::Vector3d& p) const {
  return RawCell(p).cwiseMax(0).cwiseMin(dims_ - Eigen::Vector3i::Ones());
}

bool ObservedSpace::Inside(const Eigen::Vector3i& c) const {
  return (c.array() >= 0).all() && (c.array() < dims_.array()).all();
}

void ObservedSpace::Mark(std::int64_t index) {
  std::uint64_t& word = bits_[std::size_t(index >> 6)];
  const std::uint64_t bit = std::uint64_t{1} << (index & 63);
  if (!(word & bit)) ++observed_;
  word |= bit;
}

namespace {

// Body-frame sample points: a grid over the box of full extents `size`, faces included, spacing
// at most `spacing`.
std::vector<Eigen::Vector3d> BodySamples(const Eigen::Vector3d& size, double spacing) {
  Eigen::Vector3i n;
  for (int i = 0; i < 3; ++i) n[i] = std::max(1, int(std::ceil(size[i] / spacing)));
  std::vector<Eigen::Vector3d> out;
  out.reserve(std::size_t(n.x() + 1) * std::size_t(n.y() + 1) * std::size_t(n.z() + 1));
  for (int i = 0; i <= n.x(); ++i) {
    for (int j = 0; j <= n.y(); ++j) {
      for (int k = 0; k <= n.z(); ++k) {
        const Eigen::Vector3d u(double(i) / n.x(), double(j) / n.y(), double(k) / n.z());
        out.push_back(size.cwiseProduct(u - Eigen::Vector3d::Constant(0.5)));
      }
    }
  }
  return out;
}

}  // namespace

UnknownSpaceReport MeasureUnknownSpace(const ObservedSpace& space, const Trajectory& trajectory,
                                       const Eigen::Vector3d& body_size) {
  UnknownSpaceReport r;
  r.measured = true;
  r.cell = space.cell();
  r.observed_cells = space.observed_cells();
  r.rays = space.rays();
  const double spacing = space.cell() / 2;
  const std::vector<Eigen::Vector3d> body = BodySamples(body_size, spacing);
  const double reach = 0.5 * body_size.norm();
  std::uint64_t unknown_all = 0, all = 0;
  for (std::size_t k = 0; k + 1 < trajectory.size(); ++k) {
    const Pose& a = trajectory[k];
    const Pose& b = trajectory[k + 1];
    // A body point moves at most the translation plus the arc of the rotation at its radius.
    const double travel = (b.position - a.position).norm() + RotationAngle(a, b) * reach;
    const int steps = std::max(1, int(std::ceil(travel / spacing)));
    std::uint64_t unknown = 0, n = 0;
    for (int j = 0; j <= steps; ++j) {
      const Pose p = InterpolateMotion(a, b, double(j) / steps);
      for (const Eigen::Vector3d& s : body) unknown += space.Observed(p.ToWorld(s)) ? 0 : 1;
      n += body.size();
    }
    const double f = double(unknown) / double(n);
    r.segment_unknown.push_back(f);
    if (f > r.worst) {
      r.worst = f;
      r.worst_segment = int(k);
    }
    unknown_all += unknown;
    all += n;
  }
  r.overall = all > 0 ? double(unknown_all) / double(all) : 0.0;
  return r;
}

UnknownSpaceReport MeasureUnknownSpace(const Observations& observations,
                                       const PointCloud& obstacle_cloud,
                                       const Trajectory& trajectory,
                                       const Eigen::Vector3d& body_size) {
  if (observations.empty()) return {};
  const auto t0 = std::chrono::steady_clock::now();
  const ObservedSpace space(observations, obstacle_cloud);
  UnknownSpaceReport r = MeasureUnknownSpace(space, trajectory, body_size);
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

}  // namespace aquavis
