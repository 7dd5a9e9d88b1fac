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
#include <cstdint>
#include <vector>

#include "map_stage.h"

namespace aquavis::internal {
namespace {

// ---- the bit grid ---------------------------------------------------------------------------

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

bool MakeGrid(const std::vector<VoxelKey>& sorted, BitGrid* g) {
  VoxelKey lo = sorted.front(), hi = sorted.front();
  for (const VoxelKey& k : sorted) {
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], k[a]);
      hi[a] = std::max(hi[a], k[a]);
    }
  }
  double cells = 1;
  for (int a = 0; a < 3; ++a) {
    g->lo[a] = lo[a] - kPad;
    g->dims[a] = hi[a] - lo[a] + 1 + 2 * kPad;
    cells *= static_cast<double>(g->dims[a]);
  }
  if (cells > static_cast<double>(VoxelOccupancy::kMaxBits)) return false;
  g->words.assign((static_cast<std::size_t>(cells) + 63) / 64, 0);
  for (const VoxelKey& k : sorted) {
    const auto i = static_cast<std::uint64_t>(
        ((k[2] - g->lo[2]) * g->dims[1] + (k[1] - g->lo[1])) * g->dims[0] + (k[0] - g->lo[0]));
    g->words[i >> 6] |= std::uint64_t{1} << (i & 63);
  }
  return true;
}

// The set bits as voxels; the linear index is (z, y, x) order, so the list comes out sorted.
std::vector<VoxelKey> GridVoxels(const BitGrid& g, std::size_t reserve) {
  std::vector<VoxelKey> out;
  out.reserve(reserve);
  for (std::size_t w = 0; w < g.words.size(); ++w) {
    std::uint64_t bits = g.words[w];
    while (bits != 0) {
      const auto i = static_cast<std::int64_t>(64 * w) + __builtin_ctzll(bits);
      bits &= bits - 1;
      const std::int64_t t = i / g.dims[0];
      out.push_back({g.lo[0] + i % g.dims[0], g.lo[1] + t % g.dims[1], g.lo[2] + t / g.dims[1]});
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

std::size_t CloseSurfaces(std::vector<VoxelKey>* sorted) {
  if (sorted->empty()) return 0;
  BitGrid g;
  if (!MakeGrid(*sorted, &g)) return CloseSurfacesByLists(sorted);
  const std::size_t before = sorted->size();
  const auto dx = static_cast<std::uint64_t>(g.dims[0]);
  const std::uint64_t steps[3] = {1, dx, dx * static_cast<std::uint64_t>(g.dims[1])};
  std::vector<std::uint64_t> tmp;
  for (const std::uint64_t s : steps) Pass(&g.words, &tmp, s, true);
  for (const std::uint64_t s : steps) Pass(&g.words, &tmp, s, false);
  *sorted = GridVoxels(g, before + before / 4);
  return sorted->size() - before;
}

}  // namespace aquavis::internal
