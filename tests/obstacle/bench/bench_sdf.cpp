// Benchmark of MeshSdf (not a test): build time of closed spheres of 20k-80k triangles at 5 mm voxels with 1 and
// 2 TBB threads, and the time per query. Run through scripts/bench_part.sh sdf.
#include <tbb/blocked_range.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "sphere_meshes.hpp"
#include "weft/obstacle/mesh_sdf.hpp"

namespace {

using weft::Vec3;
using weft::obstacle::MeshSdf;
using weft::obstacle::SdfSample;
using weft::obstacle::test::Mesh;

constexpr double kRadius = 0.3, kVoxel = 0.005, kHalfWidth = 3.0;
constexpr int kRepeats = 5;

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

std::vector<Vec3> shell(double lo, double hi, int count) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> gauss;
  std::uniform_real_distribution<double> s(lo, hi);
  std::vector<Vec3> out;
  for (int i = 0; i < count; ++i)
    out.push_back((kRadius + s(rng)) * Vec3(gauss(rng), gauss(rng), gauss(rng)).normalized());
  return out;
}

/// Nanoseconds per point of `f` over `points` with `threads` TBB threads (median of kRepeats passes).
template <class F>
double ns_per_point(const std::vector<Vec3>& points, int threads, F f) {
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
  std::vector<double> sink(points.size());
  std::vector<double> times;
  for (int r = 0; r < kRepeats; ++r) {
    const auto start = std::chrono::steady_clock::now();
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, points.size(), 256),
                      [&](const tbb::blocked_range<std::size_t>& range) {
                        for (std::size_t i = range.begin(); i != range.end(); ++i) sink[i] = f(points[i]);
                      });
    times.push_back(seconds_since(start));
  }
  volatile double keep = sink[points.size() / 2];
  (void)keep;
  return median(times) / static_cast<double>(points.size()) * 1e9;
}

}  // namespace

int main() {
  struct Case {
    std::string name;
    Mesh mesh;
  };
  std::vector<Case> cases;
  cases.push_back({"icosphere, 5 levels", weft::obstacle::test::icosphere(kRadius, 5)});
  cases.push_back({"lat/long 126 x 200", weft::obstacle::test::lat_long_sphere(kRadius, 126, 200)});
  cases.push_back({"icosphere, 6 levels", weft::obstacle::test::icosphere(kRadius, 6)});

  std::printf("MeshSdf build: sphere r = %.2f m, voxel %.0f mm, half width %.0f voxels, median of %d builds\n\n",
              kRadius, kVoxel * 1e3, kHalfWidth, kRepeats);
  std::printf("%-22s %9s %8s %12s %12s %12s %10s\n", "mesh", "triangles", "threads", "build s", "min s", "voxels",
              "MB");
  for (const Case& c : cases) {
    for (int threads : {1, 2}) {
      tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
      std::vector<double> times;
      long long voxels = 0, bytes = 0;
      for (int r = 0; r < kRepeats; ++r) {
        const MeshSdf sdf(c.mesh.vertices, c.mesh.triangles, kVoxel, kHalfWidth);
        times.push_back(sdf.build_seconds());
        voxels = sdf.active_voxels();
        bytes = sdf.memory_bytes();
      }
      std::printf("%-22s %9zu %8d %12.3f %12.3f %12lld %10.1f\n", c.name.c_str(), c.mesh.triangles.size(), threads,
                  median(times), *std::min_element(times.begin(), times.end()), voxels, bytes / 1048576.0);
    }
  }

  const Mesh& mesh = cases[1].mesh;
  const MeshSdf sdf(mesh.vertices, mesh.triangles, kVoxel, kHalfWidth);
  const int n = 200000;
  const std::vector<Vec3> near = shell(-0.5 * kHalfWidth * kVoxel, 0.5 * kHalfWidth * kVoxel, n);
  const std::vector<Vec3> far = shell(0.1, 1.0, n);
  std::printf("\nQueries on the %s field, %d points, ns per point (median of %d passes)\n\n", cases[1].name.c_str(), n,
              kRepeats);
  std::printf("%-40s %10s %10s\n", "query", "1 thread", "2 threads");
  const auto row = [&](const char* name, const std::vector<Vec3>& pts, auto f) {
    std::printf("%-40s %10.1f %10.1f\n", name, ns_per_point(pts, 1, f), ns_per_point(pts, 2, f));
  };
  row("phi, in band", near, [&](const Vec3& x) { return sdf.phi(x); });
  row("is_in_band, in band", near, [&](const Vec3& x) { return sdf.is_in_band(x) ? 1.0 : 0.0; });
  row("gradient, in band", near, [&](const Vec3& x) { return sdf.gradient(x).x(); });
  row("sample (phi + gradient + band), in band", near, [&](const Vec3& x) { return sdf.sample(x).phi; });
  row("sample, 0.1-1 m outside (far path)", far, [&](const Vec3& x) { return sdf.sample(x).phi; });
  return 0;
}
