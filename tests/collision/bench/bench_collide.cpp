// Benchmark of the cloth-cloth broad and narrow phase: a 128 x 128 sheet (32,258 triangles) folded into four
// layers 5 mm apart, moved by one step. Prints build, refit and traversal time per
// triangle, the CCD time per query, and the whole step detection, at 1 thread and at all of them. Not a test.
#include <tbb/global_control.h>
#include <tbb/info.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>

#include "weft/collision/ccd.hpp"
#include "weft/collision/step_collisions.hpp"
#include "weft/proximity/mesh_bvh.hpp"

namespace {

using namespace weft;
using Clock = std::chrono::steady_clock;

double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

template <class F>
double best_of(int runs, F&& f) {
  double best = 1e30;
  for (int r = 0; r < runs; ++r) {
    const auto t = Clock::now();
    f();
    best = std::min(best, since(t));
  }
  return best;
}

struct Sheet {
  Vec3s rest, x0, x1;
  Tris t;
};

// A 1 m sheet folded like an accordion: four flat layers 5 mm apart joined by half circles, every layer facing the
// next (the cloth pile's geometry). The step: a 4 mm fall, each layer 1 mm closer to the one below, 0.1 mm noise.
Sheet make_sheet(int n) {
  Sheet s;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double gap = 5e-3, r = 0.5 * gap, h = 1.0 / (n - 1);
  const double panel = (1.0 - 3.0 * M_PI * r) / 4.0;
  const auto fold = [&](double arc, int& layer) {  // position along the folded path, and the layer it is on
    for (layer = 0; layer < 4; ++layer) {
      const double dir = layer % 2 ? -1.0 : 1.0, start = layer % 2 ? panel : 0.0;
      if (arc <= panel || layer == 3) return Vec3(start + dir * std::min(arc, panel), layer * gap, 0.0);
      arc -= panel;
      if (arc <= M_PI * r) {  // the half circle to the next layer
        const double phi = arc / r;
        const double cx = layer % 2 ? 0.0 : panel;
        return Vec3(cx + dir * r * std::sin(phi), layer * gap + r - r * std::cos(phi), 0.0);
      }
      arc -= M_PI * r;
    }
    return Vec3(Vec3::Zero());
  };
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      s.rest.push_back(Vec3(i * h, 0, j * h));
      int layer = 0;
      s.x0.push_back(fold(i * h, layer) + Vec3(0, 0, j * h));
      s.x1.push_back(s.x0.back() + Vec3(1e-4 * u(rng), -4e-3 - 1e-3 * layer + 1e-4 * u(rng), 1e-4 * u(rng)));
    }
  for (int i = 0; i + 1 < n; ++i)
    for (int j = 0; j + 1 < n; ++j) {
      const int a = n * i + j;
      s.t.push_back({a, a + n, a + 1});
      s.t.push_back({a + 1, a + n, a + n + 1});
    }
  return s;
}

void run(const Sheet& s, int threads) {
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
  const double tris = double(s.t.size());
  const int runs = 5;
  proximity::MeshBvh bvh(s.t, s.rest);
  const double build = best_of(runs, [&] { proximity::MeshBvh b(s.t, s.rest); });
  const double refit = best_of(runs, [&] { bvh.refit(s.x0, s.x1, 0.0); });
  const proximity::PairTest none = [](int, int) { return false; };
  proximity::FeaturePairs counts;
  const double query = best_of(runs, [&] { counts = bvh.pairs(none, none); });
  const auto& e = bvh.edges();
  const auto& x0 = s.x0;
  const auto& x1 = s.x1;
  const double vf_ccd = best_of(runs, [&] {
    bvh.pairs(
        [&](int p, int f) {
          const Tri& t = s.t[f];
          return collision::vertex_face_ccd({x0[p], x0[t[0]], x0[t[1]], x0[t[2]]},
                                            {x1[p], x1[t[0]], x1[t[1]], x1[t[2]]}, 0.0, nullptr);
        },
        none);
  });
  const double ee_ccd = best_of(runs, [&] {
    bvh.pairs(none, [&](int i, int j) {
      return collision::edge_edge_ccd({x0[e[i][0]], x0[e[i][1]], x0[e[j][0]], x0[e[j][1]]},
                                      {x1[e[i][0]], x1[e[i][1]], x1[e[j][0]], x1[e[j][1]]}, 0.0, nullptr);
    });
  });
  collision::StepCollisions found;
  const double step = best_of(runs, [&] { found = collision::step_collisions(bvh, x0, x1, 0.0); });
  std::printf("%7d %9.0f %12.1f %12.1f %12.1f %10lld %10lld %12.0f %12.0f %10.2f %8zu %8zu\n", threads, tris,
              1e9 * build / tris, 1e9 * refit / tris, 1e9 * query / tris, counts.vertex_face_candidates,
              counts.edge_edge_candidates, 1e9 * (vf_ccd - query) / double(counts.vertex_face_candidates),
              1e9 * (ee_ccd - query) / double(counts.edge_edge_candidates), 1e3 * step, found.vertex_face.size(),
              found.edge_edge.size());
}

}  // namespace

int main() {
  const Sheet s = make_sheet(128);
  std::printf("cloth-cloth detection: 128 x 128 sheet folded into 4 layers 5 mm apart, one step (best of 5)\n");
  std::printf("%7s %9s %12s %12s %12s %10s %10s %12s %12s %10s %8s %8s\n", "threads", "triangles", "build_ns/tri",
              "refit_ns/tri", "query_ns/tri", "vf_cand", "ee_cand", "vf_ccd_ns/q", "ee_ccd_ns/q", "step_ms", "vf_hits",
              "ee_hits");
  const int all = tbb::info::default_concurrency();
  run(s, 1);
  if (all > 1) run(s, all);
  return 0;
}
