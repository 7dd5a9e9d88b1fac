// Step 2b of the map interpretation (map_interpretation.h): the closing of the occupancy by the
// 3 x 3 x 3 voxel cube, two implementations with the same answer (tests/planner/
// surface_closing_test.cc checks them against each other and against the definition).
//
// Why the cube is a product of segments: C = S_x (+) S_y (+) S_z (Minkowski sums of the 3-voxel
// segments), so dilating by C is dilating by S_x, then S_y, then S_z, and eroding by C is eroding
// by each in turn. Each of the six passes is linear: on a bit grid one shifted OR (or AND) per
// word; on a sorted list a merge, because shifting every key by the same step keeps the (z, y, x)
// order.
#include <algorithm>
#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "collision/map_stage.h"

namespace aquavis::internal {
namespace {

// ---- the bit grid ---------------------------------------------------------------------------

// A voxel's closing depends on the occupancy within Chebyshev distance 2 of it (dilation by one,
// then erosion by one), and a voxel more than one from every occupied one is never added. So a
// run of empty coordinates along an axis longer than kKeptGap - 1 can shrink to kKeptGap - 1
// empty ones without changing the answer: the two voxels on each side of the run keep their
// neighbourhoods. The grid works in these compressed coordinates, so that clusters far apart
// (a sparse map over kilometres) cost what their occupied extent costs.
constexpr std::int64_t kKeptGap = 5;

// One axis's compression: the occupied coordinates, their compressed values, and the original
// coordinate of every compressed one within the padded range.
struct AxisMap {
  std::vector<std::int64_t> coords;  // distinct occupied coordinates, ascending
  std::vector<std::int64_t> comp;    // their compressed coordinates (the first is kPad)
  std::vector<std::int64_t> back;    // compressed -> original, [0, comp.back() + kPad]
  // Original -> compressed by table over [coords.front(), coords.back()] when that span is
  // small (the usual map), else by binary search in coords.
  std::vector<std::int64_t> table;
};

// The distinct values of one axis: by a presence table over the span when it is small (a
// linear pass instead of a sort of every voxel's coordinate), else sorted.
std::vector<std::int64_t> DistinctCoordinates(const std::vector<VoxelKey>& sorted, int axis,
                                              std::vector<char>* present, std::int64_t* lo) {
  std::int64_t min = sorted.front()[axis], max = min;
  for (const VoxelKey& k : sorted) {
    min = std::min(min, k[axis]);
    max = std::max(max, k[axis]);
  }
  std::vector<std::int64_t> out;
  *lo = min;
  const std::uint64_t span = static_cast<std::uint64_t>(max - min) + 1;
  if (span <= 4 * sorted.size() + 65536) {
    present->assign(span, 0);
    for (const VoxelKey& k : sorted) (*present)[static_cast<std::size_t>(k[axis] - min)] = 1;
    for (std::size_t i = 0; i < span; ++i) {
      if ((*present)[i] != 0) out.push_back(min + static_cast<std::int64_t>(i));
    }
    return out;
  }
  present->clear();
  out.reserve(sorted.size());
  for (const VoxelKey& k : sorted) out.push_back(k[axis]);
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

// The occupancy's bounding box grown by kPad cells on every side: after one dilation the cells on
// the grid's faces are still free, so a shift never carries a bit from the end of one row (or
// slice) into the next, and erosion sees free space beyond the occupancy as it should.
constexpr std::int64_t kPad = 2;

struct BitGrid {
  VoxelKey lo{}, dims{};
  std::vector<std::uint64_t> words;
};

// Bit i moved to i + s (up) or to i - s (down); bits shifted past either end are dropped.
std::uint64_t ShiftedUp(const std::vector<std::uint64_t>& w, std::size_t i, std::uint64_t s) {
  const std::uint64_t q = s >> 6, r = s & 63;
  if (i < q) return 0;
  std::uint64_t v = w[i - q] << r;
  if (r != 0 && i >= q + 1) v |= w[i - q - 1] >> (64 - r);
  return v;
}
std::uint64_t ShiftedDown(const std::vector<std::uint64_t>& w, std::size_t i, std::uint64_t s) {
  const std::uint64_t q = s >> 6, r = s & 63;
  if (i + q >= w.size()) return 0;
  std::uint64_t v = w[i + q] >> r;
  if (r != 0 && i + q + 1 < w.size()) v |= w[i + q + 1] << (64 - r);
  return v;
}

// One pass along the axis whose step is `s` bits: dilation (OR of the two neighbours) or erosion
// (AND of them).
void Pass(std::vector<std::uint64_t>* w, std::vector<std::uint64_t>* tmp, std::uint64_t s,
          bool dilate) {
  tmp->resize(w->size());
  for (std::size_t i = 0; i < w->size(); ++i) {
    const std::uint64_t up = ShiftedUp(*w, i, s), down = ShiftedDown(*w, i, s);
    (*tmp)[i] = dilate ? ((*w)[i] | up | down) : ((*w)[i] & up & down);
  }
  w->swap(*tmp);
}

AxisMap CompressAxis(const std::vector<VoxelKey>& sorted, int axis) {
  AxisMap m;
  std::vector<char> present;
  std::int64_t lo = 0;
  m.coords = DistinctCoordinates(sorted, axis, &present, &lo);
  m.comp.resize(m.coords.size());
  m.comp[0] = kPad;
  for (std::size_t i = 1; i < m.coords.size(); ++i) {
    m.comp[i] = m.comp[i - 1] + std::min(m.coords[i] - m.coords[i - 1], kKeptGap);
  }
  // Each compressed coordinate within kPad of an occupied one maps to that one's neighbour; the
  // positions a run kept lie within kPad of one of its ends, so none is left over.
  m.back.assign(static_cast<std::size_t>(m.comp.back() + kPad + 1), 0);
  for (std::size_t i = 0; i < m.coords.size(); ++i) {
    for (std::int64_t d = -kPad; d <= kPad; ++d) {
      m.back[static_cast<std::size_t>(m.comp[i] + d)] = m.coords[i] + d;
    }
  }
  if (!present.empty()) {
    m.table.assign(present.size(), 0);
    for (std::size_t i = 0; i < m.coords.size(); ++i) {
      m.table[static_cast<std::size_t>(m.coords[i] - lo)] = m.comp[i];
    }
  }
  return m;
}

std::int64_t Compressed(const AxisMap& m, std::int64_t c) {
  if (!m.table.empty()) return m.table[static_cast<std::size_t>(c - m.coords.front())];
  const auto it = std::lower_bound(m.coords.begin(), m.coords.end(), c);
  return m.comp[static_cast<std::size_t>(it - m.coords.begin())];
}

// The grid over the compressed bounding box (every compressed coordinate is >= kPad), false when
// it would have more than kMaxBits cells.
bool MakeGrid(const std::vector<VoxelKey>& sorted, const std::array<AxisMap, 3>& axes, BitGrid* g) {
  double cells = 1;
  for (int a = 0; a < 3; ++a) {
    g->lo[a] = 0;
    g->dims[a] = axes[static_cast<std::size_t>(a)].comp.back() + kPad + 1;
    cells *= static_cast<double>(g->dims[a]);
  }
  if (cells > static_cast<double>(VoxelOccupancy::kMaxBits)) return false;
  g->words.assign((static_cast<std::size_t>(cells) + 63) / 64, 0);
  for (const VoxelKey& k : sorted) {
    const std::int64_t x = Compressed(axes[0], k[0]), y = Compressed(axes[1], k[1]),
                       z = Compressed(axes[2], k[2]);
    const auto i = static_cast<std::uint64_t>((z * g->dims[1] + y) * g->dims[0] + x);
    g->words[i >> 6] |= std::uint64_t{1} << (i & 63);
  }
  return true;
}

// The set bits as voxels in original coordinates; the linear index is (z, y, x) order and the
// compression keeps each axis's order, so the list comes out sorted.
std::vector<VoxelKey> GridVoxels(const BitGrid& g, const std::array<AxisMap, 3>& axes,
                                 std::size_t reserve) {
  std::vector<VoxelKey> out;
  out.reserve(reserve);
  const auto back = [&](int a, std::int64_t c) {
    return axes[static_cast<std::size_t>(a)].back[static_cast<std::size_t>(c)];
  };
  for (std::size_t w = 0; w < g.words.size(); ++w) {
    std::uint64_t bits = g.words[w];
    while (bits != 0) {
      const auto i = static_cast<std::int64_t>(64 * w) + __builtin_ctzll(bits);
      bits &= bits - 1;
      const std::int64_t t = i / g.dims[0];
      out.push_back({back(0, i % g.dims[0]), back(1, t % g.dims[1]), back(2, t / g.dims[1])});
    }
  }
  return out;
}

// ---- sorted lists ---------------------------------------------------------------------------

VoxelKey Shifted(VoxelKey k, int axis, std::int64_t d) {
  k[axis] += d;
  return k;
}

// The union of the list shifted by -1, 0 and +1 along `axis`: a three-way merge.
std::vector<VoxelKey> DilateList(const std::vector<VoxelKey>& occ, int axis) {
  std::vector<VoxelKey> out;
  out.reserve(occ.size() + occ.size() / 2);
  std::size_t at[3] = {0, 0, 0};
  for (;;) {
    bool any = false;
    VoxelKey next{};
    for (int s = 0; s < 3; ++s) {
      if (at[s] == occ.size()) continue;
      const VoxelKey c = Shifted(occ[at[s]], axis, s - 1);
      if (!any || VoxelBefore(c, next)) next = c;
      any = true;
    }
    if (!any) break;
    for (int s = 0; s < 3; ++s) {
      if (at[s] < occ.size() && Shifted(occ[at[s]], axis, s - 1) == next) ++at[s];
    }
    out.push_back(next);
  }
  return out;
}

// The voxels of the list whose two neighbours along `axis` are in it too.
std::vector<VoxelKey> ErodeList(const std::vector<VoxelKey>& occ, int axis) {
  std::vector<VoxelKey> out;
  out.reserve(occ.size());
  std::size_t below = 0, above = 0;
  for (const VoxelKey& k : occ) {
    const VoxelKey a = Shifted(k, axis, -1), b = Shifted(k, axis, 1);
    while (below < occ.size() && VoxelBefore(occ[below], a)) ++below;
    if (below == occ.size() || occ[below] != a) continue;
    while (above < occ.size() && VoxelBefore(occ[above], b)) ++above;
    if (above == occ.size() || occ[above] != b) continue;
    out.push_back(k);
  }
  return out;
}

}  // namespace

std::size_t CloseSurfacesByLists(std::vector<VoxelKey>* sorted) {
  const std::size_t before = sorted->size();
  std::vector<VoxelKey> s = *sorted;
  for (int a = 0; a < 3; ++a) s = DilateList(s, a);
  for (int a = 0; a < 3; ++a) s = ErodeList(s, a);
  sorted->swap(s);
  return sorted->size() - before;
}

std::optional<std::size_t> CloseSurfaces(std::vector<VoxelKey>* sorted) {
  if (sorted->empty()) return 0;
  const std::array<AxisMap, 3> axes = {CompressAxis(*sorted, 0), CompressAxis(*sorted, 1),
                                       CompressAxis(*sorted, 2)};
  BitGrid g;
  if (!MakeGrid(*sorted, axes, &g)) return std::nullopt;
  const std::size_t before = sorted->size();
  const auto dx = static_cast<std::uint64_t>(g.dims[0]);
  const std::uint64_t steps[3] = {1, dx, dx * static_cast<std::uint64_t>(g.dims[1])};
  std::vector<std::uint64_t> tmp;
  for (const std::uint64_t s : steps) Pass(&g.words, &tmp, s, true);
  for (const std::uint64_t s : steps) Pass(&g.words, &tmp, s, false);
  *sorted = GridVoxels(g, axes, before + before / 4);
  return sorted->size() - before;
}

}  // namespace aquavis::internal
