#include "collision/voxel_boxes.h"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <optional>
#include <string>
#include <tuple>

namespace aquavis::internal {
namespace {

using Key = VoxelKey;  // x, y, z voxel indices

int BitsFor(std::uint64_t span) {
  int b = 0;
  while (b < 64 && (span >> b) != 0) ++b;
  return b;
}

// LSD radix sort of 64-bit keys whose significant bits are `bits`, 11-bit digits (2048 counters,
// cache resident). Why not std::sort: at 400k points it is ~10x slower, and the build must cost
// about what reading the cloud costs.
void RadixSort(std::vector<std::uint64_t>* keys, int bits) {
  constexpr int kDigit = 11;
  constexpr std::size_t kBuckets = std::size_t{1} << kDigit;
  std::vector<std::uint64_t> tmp(keys->size());
  for (int shift = 0; shift < bits; shift += kDigit) {
    std::vector<std::size_t> count(kBuckets + 1, 0);
    for (std::uint64_t k : *keys) ++count[((k >> shift) & (kBuckets - 1)) + 1];
    for (std::size_t i = 1; i <= kBuckets; ++i) count[i] += count[i - 1];
    for (std::uint64_t k : *keys) tmp[count[(k >> shift) & (kBuckets - 1)]++] = k;
    keys->swap(tmp);
  }
}

// Duplicates of a sorted list removed; with `counts`, how many each distinct key had.
template <typename T>
void UniqueCounted(std::vector<T>* keys, std::vector<std::uint32_t>* counts) {
  if (counts == nullptr) {
    keys->erase(std::unique(keys->begin(), keys->end()), keys->end());
    return;
  }
  counts->clear();
  std::size_t out = 0;
  for (std::size_t i = 0; i < keys->size();) {
    std::size_t j = i + 1;
    while (j < keys->size() && (*keys)[j] == (*keys)[i]) ++j;
    (*keys)[out++] = (*keys)[i];
    counts->push_back(static_cast<std::uint32_t>(std::min<std::size_t>(j - i, UINT32_MAX)));
    i = j;
  }
  keys->resize(out);
}

constexpr int kClosePasses = 2;

// Voxels v + d (d the unit step along `axis`) that are free while v and v + 2d are occupied, in
// (z, y, x) order. Shifting every key by the same step keeps the order, so two pointers walking
// the occupied list find both neighbours in one linear pass.
std::vector<Key> SingleGaps(const std::vector<Key>& occ, int axis) {
  std::vector<Key> fills;
  std::size_t j1 = 0, j2 = 0;
  for (const Key& v : occ) {
    Key mid = v, far = v;
    mid[axis] += 1;
    far[axis] += 2;
    while (j2 < occ.size() && VoxelBefore(occ[j2], far)) ++j2;
    if (j2 == occ.size() || occ[j2] != far) continue;
    while (j1 < occ.size() && VoxelBefore(occ[j1], mid)) ++j1;
    if (j1 < occ.size() && occ[j1] == mid) continue;
    fills.push_back(mid);
  }
  return fills;
}

// The occupied voxels plus every single-voxel gap along x, y or z, repeated (up to kClosePasses)
// while gaps remain: a voxel skipped along x in a row that is itself skipped along y has no
// occupied pair of neighbours until the first pass fills its neighbours (two passes suffice for
// that aliasing; a third was measured to add nothing on the hard scenes' clouds). A gap two voxels
// wide along every axis is never filled. Sorted and distinct.
std::vector<Key> CloseSingleGaps(std::vector<Key> occ, std::size_t* filled) {
  const std::size_t before = occ.size();
  for (int pass = 0; pass < kClosePasses; ++pass) {
    std::vector<Key> all = occ;
    for (int axis = 0; axis < 3; ++axis) {
      const std::vector<Key> fills = SingleGaps(occ, axis);
      std::vector<Key> merged;
      merged.reserve(all.size() + fills.size());
      std::merge(all.begin(), all.end(), fills.begin(), fills.end(), std::back_inserter(merged),
                 VoxelBefore);
      merged.erase(std::unique(merged.begin(), merged.end()), merged.end());
      all.swap(merged);
    }
    const bool changed = all.size() != occ.size();
    occ.swap(all);
    if (!changed) break;
  }
  *filled = occ.size() - before;
  return occ;
}

// Packed keys (see SortedVoxels): the step along x, y, z is 1, 2^bx, 2^(bx+by). Fills between k
// and k + 2 step along an axis whose coordinate has room (c + 2 <= span), as SingleGaps does.
std::vector<std::uint64_t> PackedGaps(const std::vector<std::uint64_t>& occ, int shift,
                                      std::uint64_t mask, std::uint64_t span) {
  const std::uint64_t step = std::uint64_t{1} << shift;
  std::vector<std::uint64_t> fills;
  std::size_t j1 = 0, j2 = 0;
  for (const std::uint64_t k : occ) {
    if (((k >> shift) & mask) + 2 > span) continue;
    const std::uint64_t mid = k + step, far = k + 2 * step;
    while (j2 < occ.size() && occ[j2] < far) ++j2;
    if (j2 == occ.size() || occ[j2] != far) continue;
    while (j1 < occ.size() && occ[j1] < mid) ++j1;
    if (j1 < occ.size() && occ[j1] == mid) continue;
    fills.push_back(mid);
  }
  return fills;
}

// CloseSingleGaps on packed keys: the same passes with integer keys, ~10x faster than on triples.
void ClosePackedGaps(std::vector<std::uint64_t>* occ, const std::array<int, 3>& bits,
                     const std::array<std::uint64_t, 3>& span, std::size_t* filled) {
  const std::size_t before = occ->size();
  const std::array<int, 3> shift = {0, bits[0], bits[0] + bits[1]};
  std::vector<std::uint64_t> all, merged;
  for (int pass = 0; pass < kClosePasses; ++pass) {
    all = *occ;
    for (int a = 0; a < 3; ++a) {
      const std::uint64_t mask =
          bits[a] >= 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << bits[a]) - 1;
      const std::vector<std::uint64_t> fills = PackedGaps(*occ, shift[a], mask, span[a]);
      if (fills.empty()) continue;
      merged.clear();
      merged.reserve(all.size() + fills.size());
      std::merge(all.begin(), all.end(), fills.begin(), fills.end(), std::back_inserter(merged));
      merged.erase(std::unique(merged.begin(), merged.end()), merged.end());
      all.swap(merged);
    }
    const bool changed = all.size() != occ->size();
    occ->swap(all);
    if (!changed) break;
  }
  *filled = occ->size() - before;
}

// Every point's voxel, and the bounding box of them (lo, hi inclusive).
StatusOr<std::vector<Key>> PointVoxels(const PointCloud& cloud, double v, Key* lo, Key* hi) {
  std::vector<Key> raw(cloud.size());
  *lo = {0, 0, 0};
  *hi = {0, 0, 0};
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector3d p = cloud[i].cast<double>() / v;
    if (p.cwiseAbs().maxCoeff() > 4e18) {
      return Status::InvalidArgument("scene.voxel_size",
                                     "too small for the extent of obstacle_cloud (point " +
                                         std::to_string(i) + " overflows the voxel grid)");
    }
    for (int a = 0; a < 3; ++a) {
      // floor without the libm call: truncate, then step down for negative non-integers.
      const auto t = static_cast<std::int64_t>(p[a]);
      raw[i][a] = t - (static_cast<double>(t) > p[a] ? 1 : 0);
      (*lo)[a] = i == 0 ? raw[i][a] : std::min((*lo)[a], raw[i][a]);
      (*hi)[a] = i == 0 ? raw[i][a] : std::max((*hi)[a], raw[i][a]);
    }
  }
  return raw;
}

// Steps 1 and 2 of the map interpretation (map_interpretation.h) on sorted, distinct voxels.
void InterpretPoints(std::vector<Key>* voxels, std::vector<std::uint32_t>* counts, double v,
                     const MapInterpretation& map, MapReport* report) {
  report->interpreted = true;
  report->voxels_in = voxels->size();
  report->spacing = MeasureSpacing(*voxels, *counts, v);
  report->isolated_min_points = map.isolated_min_points;
  report->isolated_radius =
      map.isolated_radius > 0 ? map.isolated_radius : std::max(2 * v, 3 * report->spacing);
  const IsolatedRemoval removed =
      RemoveIsolated(voxels, counts, v, report->isolated_radius, map.isolated_min_points);
  report->voxels_isolated = removed.voxels;
  report->points_isolated = removed.points;
}

// The packing of a voxel range into 64-bit keys whose order is (z, y, x) order; `ok` false when
// the range needs more than 63 bits (an absurdly sparse cloud: the general path then sorts keys).
struct Packing {
  std::array<int, 3> bits{};
  Key lo{};
  bool ok = false;
  explicit Packing(const Key& lo_in, const Key& hi) : lo(lo_in) {
    for (int a = 0; a < 3; ++a) {
      // hi - lo < 2^63 since |index| <= 4e18.
      bits[a] = BitsFor(static_cast<std::uint64_t>(hi[a] - lo[a]));
    }
    ok = bits[0] + bits[1] + bits[2] <= 63;
  }
  std::uint64_t Pack(const Key& k) const {
    const auto u = [&](int a) { return static_cast<std::uint64_t>(k[a] - lo[a]); };
    return (((u(2) << bits[1]) | u(1)) << bits[0]) | u(0);
  }
  Key Unpack(std::uint64_t k) const {
    const std::uint64_t mx = (std::uint64_t{1} << bits[0]) - 1,
                        my = (std::uint64_t{1} << bits[1]) - 1;
    return Key{lo[0] + static_cast<std::int64_t>(k & mx),
               lo[1] + static_cast<std::int64_t>((k >> bits[0]) & my),
               lo[2] + static_cast<std::int64_t>(k >> (bits[0] + bits[1]))};
  }
};

// The occupied voxels interpreted by `map` (steps 1 and 2; step 3 follows in VoxelizeCloud);
// with `close`, single-voxel gaps closed (*filled). Distinct, in (z, y, x) order.
std::vector<Key> SortedVoxels(const Occupancy& occupancy, double v, bool close,
                              const MapInterpretation& map, MapReport* report,
                              std::size_t* filled) {
  std::vector<Key> keys = occupancy.keys;
  std::vector<std::uint32_t> counts;
  if (map.enabled) {
    counts = occupancy.counts;
    InterpretPoints(&keys, &counts, v, map, report);
  }
  if (!close) return keys;
  const Packing packing(occupancy.lo, occupancy.hi);
  if (!packing.ok) return CloseSingleGaps(std::move(keys), filled);
  std::vector<std::uint64_t> packed(keys.size());
  for (std::size_t i = 0; i < keys.size(); ++i) packed[i] = packing.Pack(keys[i]);
  const Key& lo = occupancy.lo;
  const Key& hi = occupancy.hi;
  const std::array<std::uint64_t, 3> span = {static_cast<std::uint64_t>(hi[0] - lo[0]),
                                             static_cast<std::uint64_t>(hi[1] - lo[1]),
                                             static_cast<std::uint64_t>(hi[2] - lo[2])};
  ClosePackedGaps(&packed, packing.bits, span, filled);
  keys.resize(packed.size());
  for (std::size_t i = 0; i < packed.size(); ++i) keys[i] = packing.Unpack(packed[i]);
  return keys;
}

struct Rect {
  std::int64_t x0, x1, y0, y1;
};

// Rectangles of one z layer from its runs (given in (y, x0) order): a run extends the rectangle
// of the previous row with the same x extent, else starts one. Two-pointer sweep, O(runs).
std::vector<Rect> LayerRectangles(const std::vector<Rect>& runs) {
  std::vector<Rect> closed, open, next;
  std::size_t i = 0;
  while (i < runs.size()) {
    const std::int64_t y = runs[i].y0;
    std::size_t end = i;
    while (end < runs.size() && runs[end].y0 == y) ++end;
    if (!open.empty() && open.front().y1 != y - 1) {
      closed.insert(closed.end(), open.begin(), open.end());
      open.clear();
    }
    next.clear();
    std::size_t j = 0;
    for (std::size_t r = i; r < end; ++r) {
      while (j < open.size() && open[j].x0 < runs[r].x0) closed.push_back(open[j++]);
      if (j < open.size() && open[j].x0 == runs[r].x0 && open[j].x1 == runs[r].x1) {
        Rect e = open[j++];
        e.y1 = y;
        next.push_back(e);
      } else {
        next.push_back(runs[r]);
      }
    }
    closed.insert(closed.end(), open.begin() + static_cast<std::ptrdiff_t>(j), open.end());
    open.swap(next);
    i = end;
  }
  closed.insert(closed.end(), open.begin(), open.end());
  std::sort(closed.begin(), closed.end(), [](const Rect& a, const Rect& b) {
    return std::tie(a.x0, a.y0, a.x1, a.y1) < std::tie(b.x0, b.y0, b.x1, b.y1);
  });
  return closed;
}

std::vector<VoxelBox> MergeVoxels(const std::vector<Key>& voxels) {
  std::vector<VoxelBox> done, open, next;
  auto key = [](const VoxelBox& b) { return std::tie(b.lo[0], b.lo[1], b.hi[0], b.hi[1]); };
  std::size_t i = 0;
  while (i < voxels.size()) {
    const std::int64_t z = voxels[i][2];
    // Runs along x of this layer, in (y, x0) order.
    std::vector<Rect> runs;
    while (i < voxels.size() && voxels[i][2] == z) {
      Rect r{voxels[i][0], voxels[i][0], voxels[i][1], voxels[i][1]};
      ++i;
      while (i < voxels.size() && voxels[i][2] == z && voxels[i][1] == r.y0 &&
             voxels[i][0] == r.x1 + 1) {
        r.x1 = voxels[i++][0];
      }
      runs.push_back(r);
    }
    const std::vector<Rect> rects = LayerRectangles(runs);
    if (!open.empty() && open.front().hi[2] != z - 1) {
      done.insert(done.end(), open.begin(), open.end());
      open.clear();
    }
    // Stack onto the previous layer's boxes with the same x-y extent (both lists in key order).
    next.clear();
    std::size_t j = 0;
    for (const Rect& r : rects) {
      const VoxelBox b{{r.x0, r.y0, z}, {r.x1, r.y1, z}};
      while (j < open.size() && key(open[j]) < key(b)) done.push_back(open[j++]);
      if (j < open.size() && key(open[j]) == key(b)) {
        VoxelBox e = open[j++];
        e.hi[2] = z;
        next.push_back(e);
      } else {
        next.push_back(b);
      }
    }
    done.insert(done.end(), open.begin() + static_cast<std::ptrdiff_t>(j), open.end());
    open.swap(next);
  }
  done.insert(done.end(), open.begin(), open.end());
  std::sort(done.begin(), done.end(), [](const VoxelBox& a, const VoxelBox& b) {
    return std::tie(a.lo[2], a.lo[1], a.lo[0]) < std::tie(b.lo[2], b.lo[1], b.lo[0]);
  });
  return done;
}

}  // namespace

StatusOr<Occupancy> CountVoxels(const PointCloud& cloud, double voxel_size) {
  Occupancy out;
  out.points = cloud.size();
  StatusOr<std::vector<Key>> points = PointVoxels(cloud, voxel_size, &out.lo, &out.hi);
  if (!points.ok()) return points.status();
  std::vector<Key> raw = std::move(points).value();
  const Packing packing(out.lo, out.hi);
  if (!packing.ok) {
    std::sort(raw.begin(), raw.end(), VoxelBefore);
    UniqueCounted(&raw, &out.counts);
    out.keys = std::move(raw);
    return out;
  }
  std::vector<std::uint64_t> packed(raw.size());
  for (std::size_t i = 0; i < raw.size(); ++i) packed[i] = packing.Pack(raw[i]);
  raw = {};
  RadixSort(&packed, packing.bits[0] + packing.bits[1] + packing.bits[2]);
  UniqueCounted(&packed, &out.counts);
  out.keys.resize(packed.size());
  for (std::size_t i = 0; i < packed.size(); ++i) out.keys[i] = packing.Unpack(packed[i]);
  return out;
}

std::size_t Occupancy::bytes() const {
  return keys.capacity() * sizeof(Key) + counts.capacity() * sizeof(std::uint32_t);
}

StatusOr<VoxelBoxes> VoxelizeCloud(const PointCloud& cloud, double voxel_size, bool merge,
                                   bool close_gaps, const MapInterpretation& map) {
  StatusOr<Occupancy> occupancy = CountVoxels(cloud, voxel_size);
  if (!occupancy.ok()) return occupancy.status();
  return VoxelizeOccupancy(*occupancy, voxel_size, merge, close_gaps, map);
}

InterpretedVoxels InterpretOccupancy(const Occupancy& occupancy, double voxel_size, bool close_gaps,
                                     const MapInterpretation& map) {
  InterpretedVoxels out;
  out.report.points_in = occupancy.points;
  // Closing the surfaces (step 2b) fills every single-voxel gap too, so that pass is skipped.
  const bool single_gaps = close_gaps && !(map.enabled && map.close_surfaces);
  out.voxels = SortedVoxels(occupancy, voxel_size, single_gaps, map, &out.report, &out.filled);
  out.report.voxels_single_gaps = out.filled;
  if (!map.enabled) return out;
  const int slack =
      std::max(1, static_cast<int>(std::ceil(out.report.spacing / voxel_size - 1e-9)));
  // The walks and the growth ball are bounded in voxels, so that a fine voxel size cannot make
  // the stage's cost explode; the report gives the values applied.
  out.report.hole_span = std::min(map.hole_span, kMaxHoleVoxels * voxel_size);
  out.report.edge_margin = std::min(map.edge_margin, kMaxEdgeVoxels * voxel_size);
  out.report.margin = map.margin;
  if (map.close_surfaces) {
    if (const std::optional<std::size_t> closed = CloseSurfaces(&out.voxels)) {
      out.report.voxels_surface_closed = *closed;
    } else if (close_gaps) {  // too scattered for the bounded grid: the single gaps instead
      out.voxels = CloseSingleGaps(std::move(out.voxels), &out.filled);
      out.report.voxels_single_gaps = out.filled;
    }
  }
  if (out.report.edge_margin > 0) out.surface = out.voxels;
  out.report.voxels_closed =
      CloseHoles(&out.voxels, voxel_size, out.report.hole_span, map.margin, slack);
  // The rims' classification holds for these voxels unless edges grow them first.
  if ((map.rim_margin > 0 || map.line_end_margin > 0) && out.report.edge_margin == 0) {
    out.rims = ClassifyRims(out.voxels);
  }
  return out;
}

std::size_t InterpretedVoxels::bytes() const {
  return (voxels.capacity() + surface.capacity()) * sizeof(Key) + sizeof(*this) +
         (rims ? rims->bytes() : 0);
}

StatusOr<VoxelBoxes> VoxelizeOccupancy(const Occupancy& occupancy, double voxel_size, bool merge,
                                       bool close_gaps, const MapInterpretation& map) {
  return FinishVoxels(InterpretOccupancy(occupancy, voxel_size, close_gaps, map), voxel_size, merge,
                      map);
}

StatusOr<VoxelBoxes> FinishVoxels(InterpretedVoxels in, double voxel_size, bool merge,
                                  const MapInterpretation& map) {
  VoxelBoxes out;
  out.report = in.report;
  out.filled = in.filled;
  std::vector<Key> voxels = std::move(in.voxels);
  if (map.enabled) {
    const std::vector<Key>& surface = in.surface;
    out.report.voxels_edges = DilateEdges(&voxels, surface, voxel_size, out.report.edge_margin,
                                          map.keep_clear, map.keep_clear_radius);
  }
  out.num_voxels = voxels.size();
  out.report.voxels_out = voxels.size();
  std::vector<Key> rims;
  if (map.enabled && (map.rim_margin > 0 || map.line_end_margin > 0)) {
    out.report.rim_margin = map.rim_margin;
    out.report.line_end_margin = std::min(map.line_end_margin, kMaxHoleVoxels * voxel_size);
    RimSplit split =
        SplitRims(&voxels, voxel_size, map.rim_margin, out.report.line_end_margin, map.keep_clear,
                  map.keep_clear_radius, in.rims ? &*in.rims : nullptr);
    out.report.voxels_line_ends = split.line_end_voxels;
    out.report.voxels_rims = split.rims.size();
    if (map.rim_margin > 0) {
      rims = std::move(split.rims);
    } else {
      voxels.insert(voxels.end(), split.rims.begin(), split.rims.end());
      std::sort(voxels.begin(), voxels.end(), VoxelBefore);
    }
    out.num_voxels = voxels.size() + rims.size();
    out.report.voxels_out = out.num_voxels;
  }
  const auto boxes = [merge](const std::vector<Key>& keys) {
    if (merge) return MergeVoxels(keys);
    std::vector<VoxelBox> each;
    each.reserve(keys.size());
    for (const Key& k : keys) each.push_back({k, k});
    return each;
  };
  out.boxes = boxes(voxels);
  out.rim_boxes = boxes(rims);
  return out;
}

}  // namespace aquavis::internal
