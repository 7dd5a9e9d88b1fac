#include "aquavis/planner/objective_extractor.h"

#include "aquavis/planner/field_checks.h"
#include "objectives/dbscan_core.h"
#include "objectives/extraction.h"

#include <algorithm>
#include <array>
#include <cstdio>
#include <limits>

namespace aquavis {

std::vector<Eigen::Vector3d> ClusterCentroids(const PointCloud& points, const DbscanResult& result,
                                              std::vector<int>* sizes) {
  std::vector<Eigen::Vector3d> sum(result.num_clusters, Eigen::Vector3d::Zero());
  std::vector<int> count(result.num_clusters, 0);
  for (std::size_t i = 0; i < points.size() && i < result.labels.size(); ++i) {
    const int l = result.labels[i];
    if (l < 0) continue;
    sum[l] += points[i].cast<double>();
    ++count[l];
  }
  for (int l = 0; l < result.num_clusters; ++l) {
    if (count[l] > 0) sum[l] /= count[l];
  }
  if (sizes) *sizes = count;
  return sum;
}

std::vector<ObjectivePoints> ClusterObjectives(const PointCloud& points, const DbscanResult& result,
                                               int max_points, double normal_radius) {
  const std::vector<Eigen::Vector3d> centroids = ClusterCentroids(points, result);
  std::vector<std::vector<int>> members(centroids.size());
  for (std::size_t i = 0; i < points.size() && i < result.labels.size(); ++i) {
    if (result.labels[i] >= 0) members[result.labels[i]].push_back(static_cast<int>(i));
  }
  std::vector<ObjectivePoints> out(centroids.size());
  for (std::size_t l = 0; l < centroids.size(); ++l) {
    out[l].centre = centroids[l];
    // From the member farthest from the centroid (ties: the lowest index).
    std::vector<Eigen::Vector3d> pts;
    pts.reserve(members[l].size());
    std::size_t first = 0;
    for (const int i : members[l]) {
      pts.push_back(points[i].cast<double>());
      if ((pts.back() - centroids[l]).squaredNorm() > (pts[first] - centroids[l]).squaredNorm()) {
        first = pts.size() - 1;
      }
    }
    out[l].points =
        FarthestPointSubsample(pts, first, static_cast<std::size_t>(std::max(max_points, 0)));
    out[l].normals = SurfaceNormals(pts, out[l].points, normal_radius);
  }
  return out;
}

Status ExtractionOptions::Validate(const std::string& prefix) const {
  AQUAVIS_RETURN_IF_ERROR(dbscan.Validate(prefix));
  AQUAVIS_RETURN_IF_ERROR(checks::CheckNonNegative(prefix + "prefilter_voxel", prefilter_voxel));
  return checks::CheckIntRange(prefix + "objective_points", objective_points, 1,
                               static_cast<int>(kMaxObjectivePoints));
}

StatusOr<ExtractionResult> ExtractObjectives(const PointCloud& features,
                                             const ExtractionOptions& options,
                                             ObjectiveMemory* memory) {
  AQUAVIS_RETURN_IF_ERROR(options.Validate());
  if (const long bad = FirstNonFinitePoint(features); bad >= 0) {
    return Status::InvalidArgument("feature_cloud[" + std::to_string(bad) + "]",
                                   "coordinates must be finite");
  }
  return internal::ExtractFromCheckedInput(features, options, memory);
}

namespace {

// DBSCAN and the clusters' objectives: everything of the extraction but the memory update.
StatusOr<ExtractionResult> Clusters(const PointCloud& features, const ExtractionOptions& options) {
  if (options.prefilter_voxel > 0 && !features.empty()) {
    // PCL's VoxelGrid gives up past 2^31 - 1 cells and then hands back a copy made inside the
    // library, whose allocation our build frees differently (ASan: heap-buffer-overflow in
    // Eigen's aligned free; found by the request and DBSCAN fuzzers): refuse before PCL sees it.
    Eigen::Vector3f lo = features.front(), hi = lo;
    for (const Eigen::Vector3f& p : features) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    double cells = 1;
    for (int a = 0; a < 3; ++a) {
      cells *= std::floor((double(hi[a]) - double(lo[a])) / options.prefilter_voxel) + 2;
    }
    if (!(cells < 2147483647.0)) {
      return Status::InvalidArgument(
          "prefilter_voxel", "too small for the feature cloud's extent (" + checks::Num(cells) +
                                 " cells, more than the voxel filter's 2^31 - 1)");
    }
  }
  const PointCloud filtered =
      options.prefilter_voxel > 0 ? VoxelFilter(features, options.prefilter_voxel) : PointCloud{};
  const PointCloud& pts = options.prefilter_voxel > 0 ? filtered : features;
  StatusOr<DbscanResult> labels =
      internal::DbscanOnCheckedPoints(pts, options.dbscan, options.index);
  if (!labels.ok()) return labels.status();
  ExtractionResult r;
  r.points_used = pts.size();
  r.centroids = ClusterCentroids(pts, *labels, &r.cluster_sizes);
  r.objectives = ClusterObjectives(pts, *labels, options.objective_points, options.dbscan.eps);
  return r;
}

std::size_t ResultBytes(const StatusOr<ExtractionResult>& r) {
  if (!r.ok()) return 0;
  std::size_t n =
      r->centroids.capacity() * sizeof(Eigen::Vector3d) + r->cluster_sizes.capacity() * sizeof(int);
  for (const ObjectivePoints& o : r->objectives) {
    n += sizeof(o) + (o.points.capacity() + o.normals.capacity()) * sizeof(Eigen::Vector3d);
  }
  return n;
}

// The memo's key: every option the clusters depend on, exactly (hex floats).
std::string ClustersKey(const ExtractionOptions& o) {
  std::array<char, 160> text{};
  std::snprintf(text.data(), text.size(), "clusters eps %a min %d index %d prefilter %a points %d",
                o.dbscan.eps, o.dbscan.min_points, static_cast<int>(o.index), o.prefilter_voxel,
                o.objective_points);
  return text.data();
}

StatusOr<ExtractionResult> Remember(StatusOr<ExtractionResult> r, ObjectiveMemory* memory) {
  if (!r.ok() || memory == nullptr) return r;
  StatusOr<MemoryUpdateReport> rep = memory->Update(r->objectives);
  if (!rep.ok()) return rep.status();
  r->memory_report = *rep;
  return r;
}

}  // namespace

StatusOr<ExtractionResult> internal::ExtractFromCheckedInput(const PointCloud& features,
                                                             const ExtractionOptions& options,
                                                             ObjectiveMemory* memory) {
  return Remember(Clusters(features, options), memory);
}

StatusOr<ExtractionResult> internal::ExtractFromPrepared(const PreparedCloud& features,
                                                         const ExtractionOptions& options,
                                                         ObjectiveMemory* memory) {
  const auto clusters = features.Memo<StatusOr<ExtractionResult>>(
      ClustersKey(options), [&] { return Clusters(features.points(), options); }, ResultBytes);
  return Remember(*clusters, memory);
}

StatusOr<std::vector<Eigen::Vector3d>> CombineObjectives(
    const ObjectiveMemory& memory, const std::vector<Eigen::Vector3d>& user_objectives) {
  std::vector<Eigen::Vector3d> out = memory.Positions();
  for (std::size_t i = 0; i < user_objectives.size(); ++i) {
    if (!user_objectives[i].allFinite()) {
      return Status::InvalidArgument("user_objectives[" + std::to_string(i) + "]",
                                     "coordinates must be finite");
    }
    out.push_back(user_objectives[i]);
  }
  return out;
}

StatusOr<std::vector<ObjectivePoints>> CombineObjectivePoints(
    const ObjectiveMemory& memory, const std::vector<ObjectivePoints>& user_objectives) {
  std::vector<ObjectivePoints> out = memory.Objectives();
  for (std::size_t i = 0; i < user_objectives.size(); ++i) {
    const std::string field = "user_objectives[" + std::to_string(i) + "]";
    const ObjectivePoints& u = user_objectives[i];
    if (!u.centre.allFinite()) {
      return Status::InvalidArgument(field, "coordinates must be finite");
    }
    AQUAVIS_RETURN_IF_ERROR(
        CheckObjectivePoints(field + ".points", u.points, field + ".normals", u.normals));
    out.push_back(u);
  }
  return out;
}

}  // namespace aquavis
