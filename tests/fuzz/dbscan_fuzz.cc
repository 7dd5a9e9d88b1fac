// Fuzz target: DBSCAN, the objective extraction and the bounded objective memory on fuzzed
// clouds, parameters and stored memories.
//
// Properties: invalid input is an error naming its field; on valid input the grid, PCL's k-d tree
// and the brute force give identical core flags and cluster counts (border points may go to either
// of two clusters, dbscan.h); the memory never exceeds its capacity, keeps unique stamps, and
// survives its own round trip (FromStored of what it stored).
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <set>
#include <string>

#include "aquavis/planner/dbscan.h"
#include "aquavis/planner/objective_extractor.h"
#include "aquavis/planner/objective_memory.h"
#include "fuzz_check.h"
#include "fuzz_input.h"

namespace {

using aquavis::fuzz::FuzzInput;

aquavis::PointCloud Cloud(FuzzInput& in) {
  aquavis::PointCloud cloud;
  const int clusters = in.IntIn(0, 4);
  for (int c = 0; c < clusters; ++c) {
    const Eigen::Vector3f centre(static_cast<float>(in.InRange(-3, 3)),
                                 static_cast<float>(in.InRange(-3, 3)),
                                 static_cast<float>(in.InRange(-3, 3)));
    const double spread = in.InRange(0.0, 0.6);
    const int points = in.IntIn(0, 120);
    for (int i = 0; i < points; ++i) {
      const float x = static_cast<float>(in.Value(-spread, spread));
      const float y = static_cast<float>(in.Value(-spread, spread));
      const float z = static_cast<float>(in.Value(-spread, spread));
      cloud.push_back(centre + Eigen::Vector3f(x, y, z));
    }
  }
  return cloud;
}

void CheckNamed(const aquavis::Status& s, const char* what) {
  if (s.ok()) return;
  AQUAVIS_FUZZ_CHECK(s.message().find(": ") != std::string::npos, "%s error without a field: '%s'",
                     what, s.message().c_str());
}

void CompareIndices(const aquavis::PointCloud& cloud, const aquavis::DbscanOptions& params) {
  if (std::getenv("AQUAVIS_FUZZ_DUMP") != nullptr) {  // for reading a finding
    std::fprintf(stderr, "eps %.17g min_points %d, %zu points\n", params.eps, params.min_points,
                 cloud.size());
    for (const Eigen::Vector3f& p : cloud) {
      std::fprintf(stderr, "  p %.9g %.9g %.9g\n", p.x(), p.y(), p.z());
    }
  }
  const auto grid = aquavis::Dbscan(cloud, params, aquavis::NeighborIndex::kGrid);
  CheckNamed(grid.status(), "Dbscan");
  if (!grid.ok() || cloud.size() > 300) return;
  const auto brute = aquavis::Dbscan(cloud, params, aquavis::NeighborIndex::kBruteForce);
  AQUAVIS_FUZZ_CHECK(brute.ok(), "the brute force refused what the grid took: %s",
                     brute.status().message().c_str());
  AQUAVIS_FUZZ_CHECK(grid->core == brute->core, "core flags differ");
  AQUAVIS_FUZZ_CHECK(grid->num_clusters == brute->num_clusters, "grid %d clusters, brute %d",
                     grid->num_clusters, brute->num_clusters);
  const auto kd = aquavis::Dbscan(cloud, params, aquavis::NeighborIndex::kPclKdTree);
  if (kd.ok()) {
    AQUAVIS_FUZZ_CHECK(kd->core == brute->core, "k-d tree core flags differ");
    AQUAVIS_FUZZ_CHECK(kd->num_clusters == brute->num_clusters, "k-d tree %d clusters, brute %d",
                       kd->num_clusters, brute->num_clusters);
  }
}

std::vector<aquavis::StoredObjective> Stored(FuzzInput& in) {
  std::vector<aquavis::StoredObjective> stored(static_cast<std::size_t>(in.IntIn(0, 8)));
  for (aquavis::StoredObjective& s : stored) {
    const double x = in.Value(-5, 5);
    const double y = in.Value(-5, 5);
    s.position = {x, y, in.Value(-5, 5)};
    s.stamp = in.Byte() == 0xff ? ~std::uint64_t{0} : in.IntIn(0, 20);
  }
  return stored;
}

void CheckMemory(const aquavis::ObjectiveMemory& memory) {
  AQUAVIS_FUZZ_CHECK(memory.size() <= memory.options().capacity, "%zu stored over capacity %zu",
                     memory.size(), memory.options().capacity);
  std::set<std::uint64_t> stamps;
  for (const auto& s : memory.stored()) {
    AQUAVIS_FUZZ_CHECK(s.position.allFinite(), "a stored position is not finite");
    AQUAVIS_FUZZ_CHECK(stamps.insert(s.stamp).second, "stamp %llu twice",
                       static_cast<unsigned long long>(s.stamp));
  }
  const auto again = aquavis::ObjectiveMemory::FromStored(memory.stored(), memory.options());
  AQUAVIS_FUZZ_CHECK(again.ok(), "the memory does not restore: %s",
                     again.status().message().c_str());
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  FuzzInput in(data, size);
  const aquavis::PointCloud cloud = Cloud(in);
  aquavis::ExtractionOptions extraction;
  extraction.dbscan.eps = in.Value(0.005, 1.0);
  extraction.dbscan.min_points = in.IntIn(-1, 12);
  extraction.prefilter_voxel = in.Bool() ? in.Value(0.0, 0.3) : 0.0;
  CompareIndices(cloud, extraction.dbscan);

  aquavis::ObjectiveMemoryOptions memory_options;
  memory_options.capacity = static_cast<std::size_t>(in.IntIn(0, 10));
  memory_options.merge_radius = in.Value(0, 2);
  auto memory = aquavis::ObjectiveMemory::FromStored(Stored(in), memory_options);
  CheckNamed(memory.status(), "FromStored");
  if (!memory.ok()) return 0;
  CheckMemory(*memory);
  const auto result = aquavis::ExtractObjectives(cloud, extraction, &*memory);
  CheckNamed(result.status(), "ExtractObjectives");
  if (result.ok()) {
    for (const Eigen::Vector3d& c : result->centroids) {
      AQUAVIS_FUZZ_CHECK(c.allFinite(), "a centroid is not finite");
    }
  }
  CheckMemory(*memory);
  return 0;
}
