// DBSCAN benchmark: our grid index and PCL's kd-tree against scikit-learn, same points, same run,
// with a check that the clusterings agree (core points identically partitioned, identical noise,
// border points each within eps of a core point of the cluster they were given).
//
//   dbscan_bench [--sizes 7500,100000,1000000] [--sklearn bench/sklearn_dbscan.py] [--no-pcl-above
//   N]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "aquavis/planner/dbscan.h"
#include "aquavis/program/flag_table.h"

namespace {

using aquavis::PointCloud;
constexpr double kPi = 3.14159265358979323846;

// One simulated lidar frame of the paper's sensor: 100 x 75 rays over 120 x 90 degrees, tilted
// down 40 degrees, each hitting a bumpy surrounding surface about 3.5 m away (worst case: every
// ray returns), with 1 cm range noise.
PointCloud LidarFrame() {
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0, 0.01);
  PointCloud c;
  for (int i = 0; i < 100; ++i) {
    for (int j = 0; j < 75; ++j) {
      const double az = (-60.0 + 120.0 * (i + 0.5) / 100.0) * kPi / 180.0;
      const double el = (-45.0 + 90.0 * (j + 0.5) / 75.0 - 40.0) * kPi / 180.0;
      const double r = 3.5 + 0.4 * std::sin(3 * az) * std::sin(4 * el) + noise(rng);
      c.emplace_back(float(r * std::cos(el) * std::cos(az)), float(r * std::cos(el) * std::sin(az)),
                     float(r * std::sin(el)));
    }
  }
  return c;
}

// Feature clusters (Gaussian blobs of 2,000 points, sigma 0.5 m) plus 10% uniform noise.
PointCloud Blobs(std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  const std::size_t blobs = std::max<std::size_t>(1, n * 9 / 10 / 2000);
  const double side = 4.0 * std::cbrt(double(blobs)) + 4.0;
  std::uniform_real_distribution<double> u(0, side);
  std::normal_distribution<double> g(0, 0.5);
  PointCloud c;
  c.reserve(n);
  for (std::size_t b = 0; b < blobs; ++b) {
    const Eigen::Vector3d centre(u(rng), u(rng), u(rng));
    for (int k = 0; k < 2000 && c.size() < n; ++k) {
      c.emplace_back((centre + Eigen::Vector3d(g(rng), g(rng), g(rng))).cast<float>());
    }
  }
  while (c.size() < n) c.emplace_back(float(u(rng)), float(u(rng)), float(u(rng)));
  std::shuffle(c.begin(), c.end(), rng);
  return c;
}

template <typename F>
double MedianSeconds(int reps, F&& f) {
  std::vector<double> t;
  for (int r = 0; r < reps; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    t.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

template <typename T>
std::vector<T> ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::vector<T> v(bytes.size() / sizeof(T));
  std::copy(bytes.begin(), bytes.begin() + v.size() * sizeof(T), reinterpret_cast<char*>(v.data()));
  return v;
}

// Returns the number of disagreements; prints what they are.
std::size_t Compare(const PointCloud& p, double eps, const aquavis::DbscanResult& ours,
                    const std::vector<int>& their_labels,
                    const std::vector<std::uint8_t>& their_core, std::size_t* border_differences) {
  std::size_t bad = 0;
  std::map<int, int> map_to, map_from;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (ours.core[i] != their_core[i] || (ours.labels[i] < 0) != (their_labels[i] < 0)) {
      ++bad;
      continue;
    }
    if (!ours.core[i]) continue;
    auto a = map_to.emplace(ours.labels[i], their_labels[i]);
    auto b = map_from.emplace(their_labels[i], ours.labels[i]);
    if (a.first->second != their_labels[i] || b.first->second != ours.labels[i]) ++bad;
  }
  // Border points labelled differently must have a core point of the other cluster within eps
  // (legitimate ambiguity); checked by brute force over that cluster's core points.
  std::map<int, std::vector<std::size_t>> core_of_their;
  *border_differences = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (ours.core[i] || ours.labels[i] < 0) continue;
    auto it = map_to.find(ours.labels[i]);
    if (it != map_to.end() && it->second == their_labels[i]) continue;
    ++*border_differences;
    if (core_of_their.empty()) {
      for (std::size_t j = 0; j < p.size(); ++j) {
        if (their_core[j]) core_of_their[their_labels[j]].push_back(j);
      }
    }
    bool ok = false;
    for (std::size_t j : core_of_their[their_labels[i]]) {
      ok = ok || (p[i].cast<double>() - p[j].cast<double>()).norm() <= eps * (1 + 1e-9);
      if (ok) break;
    }
    if (!ok) ++bad;
  }
  return bad;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> size_list = {"7500", "100000", "1000000"};
  std::string sklearn = "bench/sklearn_dbscan.py";
  long pcl_limit = 1000000;
  aquavis::program::FlagTable t("dbscan_bench",
                                "DBSCAN at lidar-frame and map sizes: the planner's grid DBSCAN "
                                "beside PCL's k-d tree and scikit-learn, with agreement checks.");
  t.List("--sizes", &size_list, {}, "N,N,...", "cloud sizes (7500 is a lidar frame)");
  t.String("--sklearn", &sklearn, "FILE", "the scikit-learn script (run with /usr/bin/python3)");
  t.Int("--no-pcl-above", &pcl_limit, 0, std::numeric_limits<long>::max(), "N",
        "skip PCL's k-d tree above this many points");
  t.ExitCode(0, "every size agreed with the references");
  t.ExitCode(1, "a clustering disagreed");
  t.ParseOrExit(argc, argv);
  std::vector<std::size_t> sizes;
  for (const std::string& s : size_list) {
    char* end = nullptr;
    const long n = std::strtol(s.c_str(), &end, 10);
    if (*end != '\0' || n < 10 || n > 100000000) {
      t.Fail("--sizes: '" + s + "' is not an integer in [10, 100000000]");
    }
    sizes.push_back(static_cast<std::size_t>(n));
  }
  const aquavis::DbscanOptions params{0.2, 5};
  std::printf("DBSCAN eps %.2f m, min_points %d; median wall time of repeated runs\n", params.eps,
              params.min_points);
  std::printf("%-10s %9s %9s %12s %12s %12s %10s %8s %s\n", "cloud", "points", "clusters",
              "grid_ms", "pcl_kd_ms", "sklearn_ms", "sk/grid", "agree", "border_diffs");
  int failures = 0;
  for (std::size_t n : sizes) {
    const PointCloud p = n == 7500 ? LidarFrame() : Blobs(n, unsigned(n));
    const int reps = n <= 10000 ? 50 : (n <= 100000 ? 7 : 3);
    aquavis::DbscanResult ours;
    const double grid = MedianSeconds(reps, [&] { ours = *aquavis::Dbscan(p, params); });
    double pcl = NAN;
    if (static_cast<long>(n) <= pcl_limit) {
      pcl = MedianSeconds(std::max(1, reps / 2), [&] {
        auto r = aquavis::Dbscan(p, params, aquavis::NeighborIndex::kPclKdTree);
        if (r->labels != ours.labels) ++failures;
      });
    }
    const std::string tmp = "/tmp/aquavis_dbscan_bench_" + std::to_string(n);
    {
      std::ofstream out(tmp + ".bin", std::ios::binary);
      out.write(reinterpret_cast<const char*>(p.data()), std::streamsize(p.size() * 12));
    }
    std::ostringstream cmd;
    cmd << "/usr/bin/python3 " << sklearn << ' ' << tmp << ".bin " << params.eps << ' '
        << params.min_points << ' ' << (n <= 10000 ? 15 : (n <= 100000 ? 3 : 1)) << ' ' << tmp;
    FILE* pipe = popen(cmd.str().c_str(), "r");
    double sk = NAN;
    if (!pipe || std::fscanf(pipe, "%lf", &sk) != 1) sk = NAN;
    if (pipe) pclose(pipe);
    std::string agree = "n/a";
    std::size_t border = 0;
    if (std::isfinite(sk)) {
      const auto labels = ReadFile<int>(tmp + ".labels");
      const auto core = ReadFile<std::uint8_t>(tmp + ".core");
      const std::size_t bad = labels.size() == n && core.size() == n
                                  ? Compare(p, params.eps, ours, labels, core, &border)
                                  : n;
      agree = bad == 0 ? "yes" : "NO(" + std::to_string(bad);
      if (bad != 0) agree += ")";
      failures += bad != 0;
    } else {
      ++failures;
    }
    std::printf("%-10s %9zu %9d %12.3f %12.3f %12.3f %9.1fx %8s %zu\n",
                n == 7500 ? "lidar" : "blobs", n, ours.num_clusters, grid * 1e3, pcl * 1e3,
                sk * 1e3, sk / grid, agree.c_str(), border);
    std::fflush(stdout);
  }
  return failures == 0 ? 0 : 1;
}
