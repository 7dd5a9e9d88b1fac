// The map-interpretation stage: options, the robot's lossless span, and the voxel steps
// (map_stage.h). Why voxels and not points: the stage must cost little beside the voxelization
// it follows (docs/benchmarks.md), and a million points fall into a few hundred thousand voxels
// at most; every step here is linear in the occupied voxels.
#include "aquavis/planner/map_interpretation.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include <iterator>
#include <sstream>
#include <tuple>
#include <unordered_map>
#include <utility>

#include "aquavis/planner/field_checks.h"
#include "collision/map_stage.h"

namespace aquavis {

Status MapInterpretationOptions::Validate(const std::string& prefix) const {
  AQUAVIS_RETURN_IF_ERROR(
      checks::CheckIntRange(prefix + "isolated_min_points", isolated_min_points, 0, 1000));
  AQUAVIS_RETURN_IF_ERROR(checks::CheckNonNegative(prefix + "isolated_radius", isolated_radius));
  if (isolated_radius > 10) {
    return Status::InvalidArgument(prefix + "isolated_radius",
                                   "must be at most 10 m, got " + checks::Num(isolated_radius));
  }
  if (hole_span) {
    AQUAVIS_RETURN_IF_ERROR(checks::CheckNonNegative(prefix + "hole_span", *hole_span));
    if (*hole_span > 5) {
      return Status::InvalidArgument(prefix + "hole_span",
                                     "must be at most 5 m, got " + checks::Num(*hole_span));
    }
  }
  AQUAVIS_RETURN_IF_ERROR(checks::CheckNonNegative(prefix + "edge_margin", edge_margin));
  if (edge_margin > 1) {
    return Status::InvalidArgument(prefix + "edge_margin",
                                   "must be at most 1 m, got " + checks::Num(edge_margin));
  }
  AQUAVIS_RETURN_IF_ERROR(checks::CheckNonNegative(prefix + "spot_size", spot_size));
  if (spot_size > 2) {
    return Status::InvalidArgument(prefix + "spot_size",
                                   "must be at most 2 m, got " + checks::Num(spot_size));
  }
  AQUAVIS_RETURN_IF_ERROR(checks::CheckNonNegative(prefix + "noise_sigma", noise_sigma));
  if (noise_sigma > 1) {
    return Status::InvalidArgument(prefix + "noise_sigma",
                                   "must be at most 1 m, got " + checks::Num(noise_sigma));
  }
  AQUAVIS_RETURN_IF_ERROR(checks::CheckNonNegative(prefix + "noise_k", noise_k));
  if (noise_k > 10) {
    return Status::InvalidArgument(prefix + "noise_k",
                                   "must be at most 10, got " + checks::Num(noise_k));
  }
  return Status::Ok();
}

double LosslessHoleSpan(const RobotModel& robot) {
  return robot.body_size.minCoeff() + 2 * robot.clearance;
}

double RimMargin(double spot) { return 0.5 * spot; }

MapInterpretation ResolveMapInterpretation(const MapInterpretationOptions& options,
                                           const RobotModel& robot,
                                           std::vector<Eigen::Vector3d> keep_clear) {
  MapInterpretation m;
  m.enabled = options.enabled;
  if (!m.enabled) return m;
  m.keep_clear = std::move(keep_clear);

  m.isolated_min_points = options.isolated_min_points;
  m.isolated_radius = options.isolated_radius;
  m.hole_span = options.hole_span ? *options.hole_span : LosslessHoleSpan(robot);
  m.edge_margin = options.edge_margin;
  m.close_surfaces = options.close_surfaces;
  m.rim_margin = RimMargin(options.spot_size);
  m.line_end_margin = options.spot_size;
  m.margin = options.noise_k * options.noise_sigma;
  // The body anywhere about a keep-clear point, beyond the clearance and every box's margin (a
  // box grown by m on each side reaches sqrt(3) m further at its corners).
  m.keep_clear_radius = robot.clearance + 0.5 * robot.body_size.norm() + std::sqrt(3.0) * m.margin;
  return m;
}

std::string DescribeCloudBox(const PointCloud& cloud, const Obstacle& box,
                             const MapReport& report) {
  const Eigen::Vector3d lo =
      box.pose.translation() - 0.5 * box.size + Eigen::Vector3d::Constant(report.margin);
  const Eigen::Vector3d hi =
      box.pose.translation() + 0.5 * box.size - Eigen::Vector3d::Constant(report.margin);
  std::vector<std::size_t> inside;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector3d p = cloud[i].cast<double>();
    if ((p.array() >= lo.array()).all() && (p.array() < hi.array()).all()) inside.push_back(i);
  }
  std::ostringstream os;
  if (inside.empty()) {
    os << "no point of scene.obstacle_cloud lies in it: the interpretation added it (closing or "
          "edge growth, scene.interpretation)";
    return os.str();
  }
  os << inside.size() << " point" << (inside.size() == 1 ? "" : "s")
     << " of scene.obstacle_cloud in it (";
  for (std::size_t k = 0; k < std::min<std::size_t>(inside.size(), 5); ++k) {
    os << (k ? ", " : "") << "[" << inside[k] << "]";
  }
  os << (inside.size() > 5 ? ", ..." : "") << "), ";
  if (!report.interpreted || report.isolated_min_points <= 1) {
    os << "not tested for isolation (scene.interpretation off or isolated_min_points <= 1)";
  } else {
    os << "not isolated: at least " << report.isolated_min_points << " points within "
       << report.isolated_radius << " m";
  }
  return os.str();
}

namespace internal {

bool VoxelBefore(const VoxelKey& a, const VoxelKey& b) {
  return std::tie(a[2], a[1], a[0]) < std::tie(b[2], b[1], b[0]);
}

VoxelOccupancy::VoxelOccupancy(const std::vector<VoxelKey>& sorted, std::int64_t pad)
    : list_(&sorted) {
  if (sorted.empty()) return;
  VoxelKey lo = sorted.front(), hi = sorted.front();
  for (const VoxelKey& k : sorted) {
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], k[a]);
      hi[a] = std::max(hi[a], k[a]);
    }
  }
  double cells = 1;
  for (int a = 0; a < 3; ++a) {
    lo_[a] = lo[a] - pad;
    dims_[a] = hi[a] - lo[a] + 1 + 2 * pad;
    cells *= static_cast<double>(dims_[a]);
  }
  if (cells > static_cast<double>(kMaxBits)) return;
  bits_.assign((static_cast<std::size_t>(cells) + 63) / 64, 0);
  for (const VoxelKey& k : sorted) {
    const auto i = static_cast<std::uint64_t>(
        ((k[2] - lo_[2]) * dims_[1] + (k[1] - lo_[1])) * dims_[0] + (k[0] - lo_[0]));
    bits_[i >> 6] |= std::uint64_t{1} << (i & 63);
  }
}

bool VoxelOccupancy::Index(const VoxelKey& k, std::uint64_t* i) const {
  for (int a = 0; a < 3; ++a) {
    if (k[a] < lo_[a] || k[a] >= lo_[a] + dims_[a]) return false;
  }
  *i = static_cast<std::uint64_t>(((k[2] - lo_[2]) * dims_[1] + (k[1] - lo_[1])) * dims_[0] +
                                  (k[0] - lo_[0]));
  return true;
}

std::int64_t VoxelOccupancy::IndexOf(const VoxelKey& k) const {
  return ((k[2] - lo_[2]) * dims_[1] + (k[1] - lo_[1])) * dims_[0] + (k[0] - lo_[0]);
}

bool VoxelOccupancy::Has(const VoxelKey& k) const {
  if (bits_.empty()) {
    return std::binary_search(list_->begin(), list_->end(), k, VoxelBefore);
  }
  std::uint64_t i = 0;
  return Index(k, &i) && ((bits_[i >> 6] >> (i & 63)) & 1) != 0;
}

bool VoxelOccupancy::Insert(const VoxelKey& k) {
  if (bits_.empty()) return true;
  std::uint64_t i = 0;
  if (!Index(k, &i)) return false;
  const std::uint64_t bit = std::uint64_t{1} << (i & 63);
  if ((bits_[i >> 6] & bit) != 0) return false;
  bits_[i >> 6] |= bit;
  return true;
}

namespace {

constexpr int kSpacingShells = 4;

// Distance in voxels from `k` to the nearest other occupied voxel within kSpacingShells shells
// (Chebyshev), kSpacingShells + 1 when none.
double NearestVoxel(const VoxelOccupancy& occ, const VoxelKey& k) {
  double best = kSpacingShells + 1;
  for (int s = 1; s <= kSpacingShells && best > s; ++s) {
    for (int dz = -s; dz <= s; ++dz) {
      for (int dy = -s; dy <= s; ++dy) {
        for (int dx = -s; dx <= s; ++dx) {
          if (std::max({std::abs(dx), std::abs(dy), std::abs(dz)}) != s) continue;
          if (occ.Has({k[0] + dx, k[1] + dy, k[2] + dz})) {
            best = std::min(best, std::sqrt(double(dx * dx + dy * dy + dz * dz)));
          }
        }
      }
    }
  }
  return best;
}

}  // namespace

double MeasureSpacing(const std::vector<VoxelKey>& sorted, const std::vector<std::uint32_t>& counts,
                      double voxel) {
  if (sorted.empty()) return 0;
  const VoxelOccupancy occ(sorted, kSpacingShells);
  const std::size_t stride = std::max<std::size_t>(1, sorted.size() / kSpacingSample);
  std::vector<double> nearest;
  double points = 0;
  for (std::size_t i = 0; i < sorted.size(); i += stride) {
    nearest.push_back(NearestVoxel(occ, sorted[i]));
    points += counts[i];
  }
  const auto mid = nearest.begin() + static_cast<std::ptrdiff_t>(nearest.size() / 2);
  std::nth_element(nearest.begin(), mid, nearest.end());
  if (*mid > std::sqrt(3.0) + 1e-9) return *mid * voxel;  // sparser than the voxels
  return voxel / std::sqrt(std::max(1.0, points / static_cast<double>(nearest.size())));
}

namespace {

struct CellHash {
  std::size_t operator()(const VoxelKey& k) const {
    std::uint64_t h = 1469598103934665603ull;
    for (std::int64_t c : k) h = (h ^ static_cast<std::uint64_t>(c)) * 1099511628211ull;
    return static_cast<std::size_t>(h ^ (h >> 29));
  }
};

VoxelKey CellOf(const VoxelKey& k, double voxel, double radius) {
  VoxelKey c{};
  for (int a = 0; a < 3; ++a) {
    c[a] = static_cast<std::int64_t>(std::floor((double(k[a]) + 0.5) * voxel / radius));
  }
  return c;
}

}  // namespace

IsolatedRemoval RemoveIsolated(std::vector<VoxelKey>* sorted, std::vector<std::uint32_t>* counts,
                               double voxel, double radius, int min_points) {
  IsolatedRemoval out;
  if (min_points <= 1 || sorted->empty() || !(radius > 0)) return out;
  std::unordered_map<VoxelKey, std::uint64_t, CellHash> cells;
  cells.reserve(sorted->size());
  for (std::size_t i = 0; i < sorted->size(); ++i) {
    cells[CellOf((*sorted)[i], voxel, radius)] += (*counts)[i];
  }
  const auto need = static_cast<std::uint64_t>(min_points);
  std::size_t kept = 0;
  for (std::size_t i = 0; i < sorted->size(); ++i) {
    std::uint64_t n = (*counts)[i];
    if (n < need) {
      n = 0;
      const VoxelKey c = CellOf((*sorted)[i], voxel, radius);
      for (int dz = -1; dz <= 1 && n < need; ++dz) {
        for (int dy = -1; dy <= 1 && n < need; ++dy) {
          for (int dx = -1; dx <= 1 && n < need; ++dx) {
            const auto it = cells.find({c[0] + dx, c[1] + dy, c[2] + dz});
            if (it != cells.end()) n += it->second;
          }
        }
      }
    }
    if (n < need) {
      ++out.voxels;
      out.points += (*counts)[i];
      continue;
    }
    (*sorted)[kept] = (*sorted)[i];
    (*counts)[kept] = (*counts)[i];
    ++kept;
  }
  sorted->resize(kept);
  counts->resize(kept);
  return out;
}

namespace {

// Merges `fills` (any order, repeats allowed) into the sorted, distinct list; the voxels added.
std::size_t AddVoxels(std::vector<VoxelKey>* sorted, std::vector<VoxelKey> fills) {
  if (fills.empty()) return 0;
  std::sort(fills.begin(), fills.end(), VoxelBefore);
  fills.erase(std::unique(fills.begin(), fills.end()), fills.end());
  std::vector<VoxelKey> merged;
  merged.reserve(sorted->size() + fills.size());
  std::merge(sorted->begin(), sorted->end(), fills.begin(), fills.end(), std::back_inserter(merged),
             VoxelBefore);
  merged.erase(std::unique(merged.begin(), merged.end()), merged.end());
  const std::size_t added = merged.size() - sorted->size();
  sorted->swap(merged);
  return added;
}

// The 13 lattice directions with a positive leading non-zero component: each pair of voxels on a
// lattice line is found once, from its lower end.
std::vector<VoxelKey> Directions() {
  std::vector<VoxelKey> d;
  for (int z = -1; z <= 1; ++z) {
    for (int y = -1; y <= 1; ++y) {
      for (int x = -1; x <= 1; ++x) {
        const bool positive = z > 0 || (z == 0 && (y > 0 || (y == 0 && x > 0)));
        if (positive) d.push_back({x, y, z});
      }
    }
  }
  return d;
}

VoxelKey Step(const VoxelKey& k, const VoxelKey& d, std::int64_t t) {
  return {k[0] + t * d[0], k[1] + t * d[1], k[2] + t * d[2]};
}

bool AnyOccupied(const VoxelOccupancy& occ, const VoxelKey& k, const VoxelKey& d, int sign,
                 int slack) {
  for (int j = 1; j <= slack; ++j) {
    if (occ.Has(Step(k, d, std::int64_t{sign} * j))) return true;
  }
  return false;
}

// Fills along direction d from every occupied voxel u (see map_interpretation.h, step 3).
// `once` (the occupancy too, on the same grid) keeps each fill once: a noisy slab's interior is
// reached from every voxel of both faces, and sorting the repeats cost 10x the walks.
void FillsAlong(const std::vector<VoxelKey>& sorted, const VoxelOccupancy& occ, const VoxelKey& d,
                std::int64_t max_t, int slack, VoxelOccupancy* once, std::vector<VoxelKey>* fills) {
  for (const VoxelKey& u : sorted) {
    if (occ.Has(Step(u, d, 1)) || !AnyOccupied(occ, u, d, -1, slack)) continue;
    for (std::int64_t t = 2; t <= max_t; ++t) {
      const VoxelKey w = Step(u, d, t);
      if (!occ.Has(w)) continue;
      if (AnyOccupied(occ, w, d, +1, slack)) {
        for (std::int64_t j = 1; j < t; ++j) {
          if (once->Insert(Step(u, d, j))) fills->push_back(Step(u, d, j));
        }
      }
      break;
    }
  }
}

// The same on the bit grid's linear indices (every step stays inside the padded grid): a third
// of the time, the index arithmetic done once per voxel.
void DenseFillsAlong(const std::vector<VoxelKey>& sorted, const std::vector<std::int64_t>& index,
                     const VoxelOccupancy& occ, const VoxelKey& d, std::int64_t max_t, int slack,
                     VoxelOccupancy* once, std::vector<VoxelKey>* fills) {
  const std::int64_t s = occ.Stride(d);
  const auto any = [&](std::int64_t i, std::int64_t step) {
    for (int j = 1; j <= slack; ++j) {
      if (occ.Test(i + j * step)) return true;
    }
    return false;
  };
  for (std::size_t n = 0; n < sorted.size(); ++n) {
    const std::int64_t i = index[n];
    if (occ.Test(i + s) || !any(i, -s)) continue;
    const VoxelKey& u = sorted[n];
    for (std::int64_t t = 2; t <= max_t; ++t) {
      if (!occ.Test(i + t * s)) continue;
      if (any(i + t * s, s)) {
        for (std::int64_t j = 1; j < t; ++j) {
          if (once->InsertIndex(i + j * s)) fills->push_back(Step(u, d, j));
        }
      }
      break;
    }
  }
}

}  // namespace

std::size_t CloseHoles(std::vector<VoxelKey>* sorted, double voxel, double span, double margin,
                       int slack) {
  if (sorted->empty() || !(span > 0)) return 0;
  // The largest t with voxel (t |d| + sqrt 3) + 2 margin < span, per direction length.
  const auto max_steps = [&](double len) {
    const double t = ((span - 2 * margin) / voxel - std::sqrt(3.0)) / len;
    return t <= 0 ? std::int64_t{0} : static_cast<std::int64_t>(std::ceil(t) - 1);
  };
  const std::int64_t reach = std::max<std::int64_t>(max_steps(1.0), 0) + slack + 1;
  const VoxelOccupancy occ(*sorted, reach);
  VoxelOccupancy once = occ;
  std::vector<VoxelKey> fills;
  std::vector<std::int64_t> index;  // the voxels' bit-grid indices, computed once
  if (occ.dense()) {
    index.reserve(sorted->size());
    for (const VoxelKey& u : *sorted) index.push_back(occ.IndexOf(u));
  }
  for (const VoxelKey& d : Directions()) {
    const double len = std::sqrt(double(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]));
    const std::int64_t max_t = max_steps(len);
    if (max_t < 2) continue;
    if (occ.dense()) {
      DenseFillsAlong(*sorted, index, occ, d, max_t, slack, &once, &fills);
    } else {
      FillsAlong(*sorted, occ, d, max_t, slack, &once, &fills);
    }
  }
  return AddVoxels(sorted, std::move(fills));
}

namespace {

// The occupancy of k's block (half-width kEdgeBlock) as 5 x 5 rows along x: rows[dy][dz] bit
// dx + kEdgeBlock. From the bit grid's rows where it has one (the grid is padded by kEdgeBlock),
// else voxel by voxel.
using BlockRows = std::array<std::array<std::uint64_t, 2 * kEdgeBlock + 1>, 2 * kEdgeBlock + 1>;
BlockRows RowsAt(const VoxelKey& k, const VoxelOccupancy& occ) {
  BlockRows rows{};
  constexpr int w = 2 * kEdgeBlock + 1;
  if (occ.dense()) {  // one index, then the strides of y and z
    const std::int64_t base =
        occ.IndexOf({k[0] - kEdgeBlock, k[1] - kEdgeBlock, k[2] - kEdgeBlock});
    const std::int64_t sy = occ.Stride({0, 1, 0}), sz = occ.Stride({0, 0, 1});
    for (int z = 0; z < w; ++z) {
      for (int y = 0; y < w; ++y) rows[y][z] = occ.Bits(base + y * sy + z * sz, w);
    }
    return rows;
  }
  for (int dz = -kEdgeBlock; dz <= kEdgeBlock; ++dz) {
    for (int dy = -kEdgeBlock; dy <= kEdgeBlock; ++dy) {
      std::uint64_t& r = rows[dy + kEdgeBlock][dz + kEdgeBlock];
      for (int dx = -kEdgeBlock; dx <= kEdgeBlock; ++dx) {
        if (occ.Has({k[0] + dx, k[1] + dy, k[2] + dz})) r |= std::uint64_t{1} << (dx + kEdgeBlock);
      }
    }
  }
  return rows;
}

// Set bits of a block row (2 kEdgeBlock + 1 = 5 bits), by table: the portable popcount is a call.
int RowCount(std::uint64_t r) {
  static constexpr std::array<std::uint8_t, 32> kBits = {0, 1, 1, 2, 1, 2, 2, 3, 1, 2, 2,
                                                         3, 2, 3, 3, 4, 1, 2, 2, 3, 2, 3,
                                                         3, 4, 2, 3, 3, 4, 3, 4, 4, 5};
  static_assert(2 * kEdgeBlock + 1 == 5, "the table is for 5-bit rows");
  return kBits[r & 31];
}

// The largest of the block's three axis projections, in cells of its 5 x 5 footprint: a surface's
// interior covers the footprint along the axis nearest its normal however thick noise makes it,
// an edge about 0.6 of it.
int Footprint(const BlockRows& rows) {
  constexpr int w = 2 * kEdgeBlock + 1;
  int along_x = 0, along_y = 0, along_z = 0;
  for (int a = 0; a < w; ++a) {
    std::uint64_t y_or = 0, z_or = 0;
    for (int b = 0; b < w; ++b) {
      z_or |= rows[a][b];  // a = dy: over dz
      y_or |= rows[b][a];  // a = dz: over dy
      along_x += rows[a][b] != 0;
    }
    along_z += RowCount(z_or);
    along_y += RowCount(y_or);
  }
  return std::max({along_x, along_y, along_z});
}

// Occupied voxels in the block of half-width kEdgeBlock around each voxel (itself included).
std::vector<int> BlockCounts(const std::vector<VoxelKey>& sorted, const VoxelOccupancy& occ) {
  std::vector<int> counts(sorted.size(), 0);
  for (std::size_t i = 0; i < sorted.size(); ++i) {
    for (const auto& plane : RowsAt(sorted[i], occ)) {
      for (std::uint64_t r : plane) counts[i] += RowCount(r);
    }
  }
  return counts;
}

// The occupied offsets of k's block: their mean and principal axes (eigenvalues ascending,
// voxels squared).
struct BlockShape {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  Eigen::Vector3d values = Eigen::Vector3d::Zero();
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();
};

BlockShape ShapeAt(const VoxelKey& k, const VoxelOccupancy& occ) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  Eigen::Matrix3d outer = Eigen::Matrix3d::Zero();
  double n = 0;
  const BlockRows rows = RowsAt(k, occ);
  for (int dz = -kEdgeBlock; dz <= kEdgeBlock; ++dz) {
    for (int dy = -kEdgeBlock; dy <= kEdgeBlock; ++dy) {
      for (std::uint64_t r = rows[dy + kEdgeBlock][dz + kEdgeBlock]; r != 0; r &= r - 1) {
        const Eigen::Vector3d o(__builtin_ctzll(r) - kEdgeBlock, dy, dz);
        sum += o;
        outer += o * o.transpose();
        n += 1;
      }
    }
  }
  BlockShape b;
  b.mean = sum / n;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
  eig.computeDirect(outer / n - b.mean * b.mean.transpose());
  b.values = eig.eigenvalues();
  b.axes = eig.eigenvectors();
  return b;
}

// The local surface at an edge voxel from its block: the normal (least-variance direction of the
// occupied offsets) and the outward direction (away from the block's centroid, in the plane).
struct EdgeFrame {
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ(), outward = Eigen::Vector3d::Zero();
};

EdgeFrame FrameAt(const VoxelKey& k, const VoxelOccupancy& occ) {
  const BlockShape b = ShapeAt(k, occ);
  EdgeFrame f;
  f.normal = b.axes.col(0).normalized();
  const Eigen::Vector3d in_plane = b.mean - b.mean.dot(f.normal) * f.normal;
  if (in_plane.norm() > 1e-9) f.outward = -in_plane.normalized();
  return f;
}

// True when the cube of voxel k comes within r of one of `points`.
bool NearAny(const VoxelKey& k, double voxel, const std::vector<Eigen::Vector3d>& points,
             double r) {
  const Eigen::Vector3d lo = Eigen::Vector3d{double(k[0]), double(k[1]), double(k[2])} * voxel;
  for (const Eigen::Vector3d& p : points) {
    const Eigen::Vector3d q = p.cwiseMax(lo).cwiseMin(lo + Eigen::Vector3d::Constant(voxel));
    if ((p - q).norm() < r) return true;
  }
  return false;
}

// The offsets within `reach` voxels (Euclidean) of the origin.
std::vector<Eigen::Vector3d> Ball(double reach) {
  const auto r = static_cast<std::int64_t>(std::ceil(reach));
  std::vector<Eigen::Vector3d> out;
  for (std::int64_t z = -r; z <= r; ++z) {
    for (std::int64_t y = -r; y <= r; ++y) {
      for (std::int64_t x = -r; x <= r; ++x) {
        const Eigen::Vector3d o{double(x), double(y), double(z)};
        if (o.norm() <= reach) out.push_back(o);
      }
    }
  }
  return out;
}

}  // namespace

std::size_t DilateEdges(std::vector<VoxelKey>* sorted, const std::vector<VoxelKey>& surface,
                        double voxel, double radius, const std::vector<Eigen::Vector3d>& keep_clear,
                        double keep_radius) {
  if (surface.empty() || !(radius > 0)) return 0;
  const VoxelOccupancy seen(surface, kEdgeBlock);
  const VoxelOccupancy occ(*sorted, 2);
  const std::vector<int> counts = BlockCounts(surface, seen);
  std::vector<int> order = counts;
  const auto mid = order.begin() + static_cast<std::ptrdiff_t>(order.size() / 2);
  std::nth_element(order.begin(), mid, order.end());
  const double threshold = kEdgeShare * *mid;
  const std::vector<Eigen::Vector3d> ball = Ball(radius / voxel);
  const auto at = [](const VoxelKey& k, const Eigen::Vector3d& o) {
    return VoxelKey{k[0] + static_cast<std::int64_t>(std::lround(o.x())),
                    k[1] + static_cast<std::int64_t>(std::lround(o.y())),
                    k[2] + static_cast<std::int64_t>(std::lround(o.z()))};
  };
  std::vector<VoxelKey> fills;
  for (std::size_t i = 0; i < surface.size(); ++i) {
    if (counts[i] >= threshold) continue;
    const VoxelKey& k = surface[i];
    const EdgeFrame f = FrameAt(k, seen);
    // An edge whose hole closing filled beyond it is no edge any more.
    if (f.outward.isZero() || occ.Has(at(k, f.outward)) || occ.Has(at(k, 2 * f.outward))) continue;
    for (const Eigen::Vector3d& o : ball) {
      // The surface continued: within kEdgeThickness voxels of its plane, outward from the edge.
      if (std::abs(o.dot(f.normal)) > kEdgeThickness || o.dot(f.outward) < 0) continue;
      const VoxelKey g = at(k, o);
      if (!occ.Has(g) && !NearAny(g, voxel, keep_clear, keep_radius)) fills.push_back(g);
    }
  }
  return AddVoxels(sorted, std::move(fills));
}

}  // namespace internal
}  // namespace aquavis

namespace aquavis::internal {
namespace {

// The median block count (BlockCounts) over a deterministic sample of at most kRimSample voxels.
double MedianBlockCount(const std::vector<VoxelKey>& sorted, const VoxelOccupancy& occ) {
  const std::size_t step = std::max<std::size_t>(1, sorted.size() / kRimSample);
  std::vector<VoxelKey> sample;
  for (std::size_t i = 0; i < sorted.size(); i += step) sample.push_back(sorted[i]);
  std::vector<int> counts = BlockCounts(sample, occ);
  const auto mid = counts.begin() + static_cast<std::ptrdiff_t>(counts.size() / 2);
  std::nth_element(counts.begin(), mid, counts.end());
  return *mid;
}

// True when k's block holds fewer than `threshold` occupied voxels; most blocks are a surface's
// interior, so the count stops as soon as it reaches the threshold.
bool SparseBlock(const VoxelKey& k, const VoxelOccupancy& occ, double threshold) {
  constexpr int w = 2 * kEdgeBlock + 1;
  int n = 0;
  if (occ.dense()) {
    const std::int64_t base =
        occ.IndexOf({k[0] - kEdgeBlock, k[1] - kEdgeBlock, k[2] - kEdgeBlock});
    const std::int64_t sy = occ.Stride({0, 1, 0}), sz = occ.Stride({0, 0, 1});
    for (int z = 0; z < w; ++z) {
      for (int y = 0; y < w; ++y) {
        n += RowCount(occ.Bits(base + y * sy + z * sz, w));
        if (n >= threshold) return false;
      }
    }
    return true;
  }
  for (const auto& plane : RowsAt(k, occ)) {
    for (std::uint64_t r : plane) n += RowCount(r);
  }
  return n < threshold;
}

// A thin structure (a column, a cable, a rail): at most about two voxels across (or round), at
// least three along, 2.5 times longer than wide. Noise widens a column evenly, while a plane's
// edge stays flat.
bool IsLine(const BlockShape& b) {
  const bool thin = b.values[1] < kLineWidth + 2 * b.values[0];
  return thin && b.values[2] >= kLineLength && b.values[2] >= kLineAspect * b.values[1];
}

// A line's outward axis at its end (the block's mass on one side), else zero.
Eigen::Vector3d LineEnd(const BlockShape& b) {
  const Eigen::Vector3d axis = b.axes.col(2).normalized();
  const double along = b.mean.dot(axis);
  if (std::abs(along) < kLineEndShift) return Eigen::Vector3d::Zero();
  return along > 0 ? Eigen::Vector3d(-axis) : axis;
}

}  // namespace

RimClasses ClassifyRims(const std::vector<VoxelKey>& sorted) {
  RimClasses out;
  if (sorted.empty()) return out;
  const VoxelOccupancy occ(sorted, kEdgeBlock);
  const double threshold = kEdgeShare * MedianBlockCount(sorted, occ);
  for (std::size_t i = 0; i < sorted.size(); ++i) {
    const VoxelKey& k = sorted[i];
    if (!SparseBlock(k, occ, threshold) || Footprint(RowsAt(k, occ)) >= kRimFootprint) continue;
    const BlockShape shape = ShapeAt(k, occ);
    out.low.push_back(static_cast<std::uint32_t>(i));
    out.line.push_back(IsLine(shape));
    out.end.push_back(IsLine(shape) ? LineEnd(shape) : Eigen::Vector3d::Zero());
  }
  return out;
}

std::size_t RimClasses::bytes() const {
  return low.capacity() * sizeof(std::uint32_t) + line.capacity() / 8 +
         end.capacity() * sizeof(Eigen::Vector3d);
}

namespace {

// The voxels a thin structure's end at `k` continues to along `end` (SplitRims).
void ContinueLineEnd(const VoxelKey& k, const Eigen::Vector3d& end, const VoxelOccupancy& occ,
                     std::int64_t reach, std::int64_t bridge, double voxel,
                     const std::vector<Eigen::Vector3d>& keep_clear, double keep_radius,
                     std::vector<VoxelKey>* fills) {
  const auto at = [&](std::int64_t j) {
    const Eigen::Vector3d c = double(j) * end;
    return VoxelKey{k[0] + std::lround(c.x()), k[1] + std::lround(c.y()),
                    k[2] + std::lround(c.z())};
  };
  // Past the structure's own voxels (the end may be a voxel or two short of its last), then
  // `reach` voxels on, stopping at anything occupied.
  std::int64_t t = 1, added = 0;
  while (t <= kEdgeBlock && occ.Has(at(t))) ++t;
  // A thin structure stands on something: where occupancy lies within kLineBridge along the
  // axis (a column's foot on the seabed below a stretch no sample saw), the end continues to
  // it; else by `reach`.
  std::int64_t run = reach;
  if (reach > 0) {
    for (std::int64_t j = 0; j < bridge; ++j) {
      if (occ.Has(at(t + j))) {
        run = std::max(reach, j);
        break;
      }
    }
  }
  for (; added < run; ++t, ++added) {
    const VoxelKey g = at(t);
    if (occ.Has(g) || NearAny(g, voxel, keep_clear, keep_radius)) break;
    fills->push_back(g);
  }
}

}  // namespace

RimSplit SplitRims(std::vector<VoxelKey>* sorted, double voxel, double rim_margin,
                   double line_end_margin, const std::vector<Eigen::Vector3d>& keep_clear,
                   double keep_radius, const RimClasses* classes) {
  RimSplit out;
  if (sorted->empty()) return out;
  RimClasses computed;
  if (classes == nullptr) {
    computed = ClassifyRims(*sorted);
    classes = &computed;
  }
  const auto reach = static_cast<std::int64_t>(std::floor(line_end_margin / voxel + 1e-9));
  const auto bridge = static_cast<std::int64_t>(std::floor(kLineBridge / voxel + 1e-9));
  const double keep_rim = keep_radius + std::sqrt(3.0) * rim_margin;  // a grown box's corner
  // Which low voxels are rims and which ends continue: those not near the start or the goal.
  std::vector<bool> rim(classes->low.size(), false);
  std::vector<std::size_t> ends;
  for (std::size_t li = 0; li < classes->low.size(); ++li) {
    const VoxelKey& k = (*sorted)[classes->low[li]];
    if (NearAny(k, voxel, keep_clear, keep_rim)) continue;
    if (!classes->line[li]) {
      rim[li] = true;
    } else if (!classes->end[li].isZero()) {
      ends.push_back(li);
    }
  }
  std::vector<VoxelKey> fills;
  if (!ends.empty()) {  // the walks read the occupancy before the rims leave the list
    const VoxelOccupancy occ(*sorted, kEdgeBlock);
    for (const std::size_t li : ends) {
      ContinueLineEnd((*sorted)[classes->low[li]], classes->end[li], occ, reach, bridge, voxel,
                      keep_clear, keep_radius, &fills);
    }
  }
  std::size_t kept = 0, li = 0;
  for (std::size_t i = 0; i < sorted->size(); ++i) {
    const VoxelKey k = (*sorted)[i];
    const bool low = li < classes->low.size() && classes->low[li] == i;
    if (low && rim[li++]) {
      out.rims.push_back(k);  // a surface's rim: grown by the rim margin
      continue;
    }
    (*sorted)[kept++] = k;
  }
  sorted->resize(kept);
  out.line_end_voxels = AddVoxels(sorted, std::move(fills));
  return out;
}

}  // namespace aquavis::internal
