// MeshSdf: an icosphere's field against the sphere distance and the mesh's own deviation from it, normals, band,
// background, open-mesh detection, input errors, and concurrent readers.
#include "weft/obstacle/mesh_sdf.hpp"

#include <gtest/gtest.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <iostream>
#include <limits>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "near.hpp"
#include "sphere_meshes.hpp"
#include "weft/core/error.hpp"

namespace weft::obstacle {
namespace {

using test::is_near;
using test::Mesh;
using test::Tol;

constexpr double kPi = 3.14159265358979323846;
constexpr double kRadius = 0.3;                // m
constexpr double kVoxel = 0.005;               // m
constexpr double kHalfWidth = 3.0;             // voxels
constexpr double kBand = kHalfWidth * kVoxel;  // m, the band's half width and the background value
constexpr int kLevels = 4;                     // 20 * 4^4 = 5120 triangles
constexpr int kPoints = 20000;
constexpr std::uint64_t kSeed = 20240607;

// The field is stored in float: values |phi| <= 1.5e-2 m carry ulp ~1e-9 m, and OpenVDB computes distances from
// float index-space coordinates (~60 voxels, ulp 4e-6 voxel = 2e-8 m). abs 1e-7 m leaves a 5x margin over the
// latter; rel 1e-6 covers the float rounding of the stored value (6e-8 relative) with a 16x margin.
constexpr Tol kFloat{1e-7, 1e-6};

// The icosphere's own deviation from the sphere: every vertex is on it, the faces cut inside it. Edge midpoints are
// r (1 - cos(theta / 2)) inside (theta the edge's angle: at most 4.73 degrees at 4 levels, 0.26 mm), face centres a
// little deeper. delta = r - (smallest distance from the centre to a face's plane) bounds both; the mesh lies in
// the shell r - delta <= |p| <= r, so its signed distance lies in [|x| - r, |x| - r + delta] (a star-shaped body:
// every radial segment crosses the mesh once, inside the shell).
struct Deviation {
  double delta = 0.0;        ///< m, r - min over faces of the plane's distance to the centre
  double chord = 0.0;        ///< m, r (1 - cos(theta_max / 2)) for the longest edge
  double facet_angle = 0.0;  ///< rad, largest angle between a face normal and a radial direction at its vertices
};

Deviation deviation(const Mesh& m, double r) {
  Deviation d;
  double min_plane = r, max_edge = 0.0;
  for (const Tri& t : m.triangles) {
    const Vec3 &a = m.vertices[t[0]], &b = m.vertices[t[1]], &c = m.vertices[t[2]];
    const Vec3 n = (b - a).cross(c - a).normalized();
    min_plane = std::min(min_plane, std::abs(n.dot(a)));
    for (int k = 0; k < 3; ++k) {
      const Vec3 p = m.vertices[t[k]].normalized(), q = m.vertices[t[(k + 1) % 3]].normalized();
      max_edge = std::max(max_edge, std::acos(std::min(1.0, p.dot(q))));
      d.facet_angle = std::max(d.facet_angle, std::acos(std::min(1.0, std::abs(n.dot(p)))));
    }
  }
  d.delta = r - min_plane;
  d.chord = r * (1.0 - std::cos(0.5 * max_edge));
  return d;
}

const Mesh& sphere_mesh() {
  static const Mesh m = test::icosphere(kRadius, kLevels);
  return m;
}

const MeshSdf& sphere_sdf() {
  static const MeshSdf sdf(sphere_mesh().vertices, sphere_mesh().triangles, kVoxel, kHalfWidth);
  return sdf;
}

/// Seeded points at signed distance s (sphere distance |x| - r) uniform in [lo, hi], uniform in direction.
struct ShellPoint {
  Vec3 x;
  double s;  ///< |x| - r, m
};
std::vector<ShellPoint> shell_points(double lo, double hi, int count, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> gauss;
  std::uniform_real_distribution<double> uniform(lo, hi);
  std::vector<ShellPoint> out;
  out.reserve(count);
  for (int i = 0; i < count; ++i) {
    const Vec3 d = Vec3(gauss(rng), gauss(rng), gauss(rng)).normalized();
    const double s = uniform(rng);
    out.push_back({(kRadius + s) * d, s});
  }
  return out;
}

double angle(const Vec3& a, const Vec3& b) { return std::atan2(a.cross(b).norm(), a.dot(b)); }

TEST(MeshSdf, IcosphereDeviationIsAsStated) {
  // Guards the comment above: the numbers the tolerances below are built from.
  const Deviation d = deviation(sphere_mesh(), kRadius);
  EXPECT_EQ(sphere_mesh().triangles.size(), 5120u);
  EXPECT_TRUE(is_near(d.chord, 2.56e-4, Tol{1e-6, 0.0}));
  EXPECT_LT(d.chord, d.delta);  // face centres sit deeper than edge midpoints
  EXPECT_LT(d.delta, 0.1 * kVoxel);
}

TEST(MeshSdf, PhiWithinHalfVoxelOfTheSphereDistanceInTheBand) {
  // The requirement: in the band, phi is within half a voxel of the sphere distance, once the mesh's own
  // deviation [0, delta] is allowed for. Half a voxel is the contract for the contact stage (abs), plus the float
  // storage (rel). Measured: at most 0.0085 voxel below |x| - r here (0.037 over 2e5 points; deep inside, see the
  // next test), never above |x| - r + delta: a 13x margin at worst.
  const MeshSdf& sdf = sphere_sdf();
  const Deviation dev = deviation(sphere_mesh(), kRadius);
  const Tol tol{0.5 * kVoxel, kFloat.rel};
  int in_band = 0;
  double below = 0.0, above = 0.0;  // worst excursions past the envelope's ends, m (negative: inside it)
  below = above = -std::numeric_limits<double>::infinity();
  for (const ShellPoint& p : shell_points(-kBand, kBand, kPoints, kSeed)) {
    if (!sdf.is_in_band(p.x)) continue;
    ++in_band;
    const double phi = sdf.phi(p.x);
    const double bound = tol.abs + tol.rel * std::abs(p.s);
    below = std::max(below, p.s - phi);
    above = std::max(above, phi - (p.s + dev.delta));
    ASSERT_GE(phi, p.s - bound) << "x " << p.x.transpose() << ", |x| - r " << p.s;
    ASSERT_LE(phi, p.s + dev.delta + bound) << "x " << p.x.transpose() << ", |x| - r " << p.s;
  }
  // Most of the sampled shell is in the band (measured 75%): the loop above checked something.
  EXPECT_GT(in_band, kPoints / 2);
  std::cout << "[ measured ] " << in_band << " in-band points; phi at most " << below / kVoxel
            << " voxel below |x| - r, at most " << above / kVoxel << " voxel above |x| - r + delta ("
            << dev.delta / kVoxel << " voxel)\n";
}

TEST(MeshSdf, PhiNearTheSurfaceIsInTheMeshDistanceEnvelope) {
  // Tighter, where OpenVDB computes exact point-triangle distances: outside the body and up to 1.5 voxels inside.
  // (Deeper inside, its band expansion takes the distance to the primitive nearest to a neighbouring voxel, which
  // on the concave interior side can overestimate |phi|: measured up to 0.037 voxel.)
  // With exact voxel values the interpolant obeys: (1) >= |x| - r, by Jensen: the field is convex (distance to a
  // convex body) and trilinear weights are a convex combination that reproduces x; (2) <= |x| - r + delta plus the
  // interpolation overestimate of |x|, at most h^2/8 * trace(Hessian of |x|) = h^2 / (4 |x|) (Hessian
  // (I - n n^T) / |x|), i.e. 2.2e-5 m here. Float storage on top (kFloat).
  const MeshSdf& sdf = sphere_sdf();
  const Deviation dev = deviation(sphere_mesh(), kRadius);
  const double lo = -1.5 * kVoxel;
  const double interpolation = kVoxel * kVoxel / (4.0 * (kRadius + lo));
  int in_band = 0;
  double below = -std::numeric_limits<double>::infinity(), above = below;
  for (const ShellPoint& p : shell_points(lo, kBand, kPoints, kSeed + 1)) {
    if (!sdf.is_in_band(p.x)) continue;
    ++in_band;
    const double phi = sdf.phi(p.x);
    const double fp = kFloat.abs + kFloat.rel * std::abs(p.s);
    below = std::max(below, p.s - phi);
    above = std::max(above, phi - (p.s + dev.delta + interpolation));
    ASSERT_GE(phi, p.s - fp) << "x " << p.x.transpose() << ", |x| - r " << p.s;
    ASSERT_LE(phi, p.s + dev.delta + interpolation + fp) << "x " << p.x.transpose() << ", |x| - r " << p.s;
  }
  EXPECT_GT(in_band, kPoints / 2);
  std::cout << "[ measured ] " << in_band << " points; phi - (|x| - r) >= " << -below << " m (bound -" << kFloat.abs
            << "), phi - upper bound <= " << above << " m\n";
}

TEST(MeshSdf, GradientIsAUnitVectorNearTheRadialDirection) {
  // Unit: one normalisation, a few roundings of eps = 2.2e-16; 1e-12 leaves a 1000x margin (rel 0: unit vectors).
  // Direction near the surface (|x| - r >= -1.5 voxels): the mesh distance's gradient points from the nearest mesh
  // point, within the largest facet angle alpha (2.7 degrees) of radial; differencing the interpolant adds
  // O(h |Hessian|) = h / |x| (1.0 degree). Deeper inside, OpenVDB's expanded values (previous test) tilt normals by
  // up to 8.2 degrees (measured over 2e5 points; 4.2 over this test's 2e4): the whole band gets 10 degrees.
  const MeshSdf& sdf = sphere_sdf();
  const Deviation dev = deviation(sphere_mesh(), kRadius);
  const double near_bound = dev.facet_angle + kVoxel / (kRadius - 1.5 * kVoxel);
  const double band_bound = 10.0 * kPi / 180.0;
  double worst_near = 0.0, worst_band = 0.0;
  int in_band = 0;
  for (const ShellPoint& p : shell_points(-kBand, kBand, kPoints, kSeed + 2)) {
    const SdfSample s = sdf.sample(p.x);
    if (!s.is_in_band) continue;
    ++in_band;
    ASSERT_TRUE(is_near(s.gradient.norm(), 1.0, Tol{1e-12, 0.0}));
    const double a = angle(s.gradient, p.x);
    worst_band = std::max(worst_band, a);
    ASSERT_LE(a, band_bound) << "x " << p.x.transpose() << ", |x| - r " << p.s;
    if (p.s >= -1.5 * kVoxel) {
      worst_near = std::max(worst_near, a);
      ASSERT_LE(a, near_bound) << "x " << p.x.transpose() << ", |x| - r " << p.s;
    }
    // gradient() alone is the same computation.
    ASSERT_TRUE(is_near(sdf.gradient(p.x), s.gradient, Tol{1e-15, 0.0}));
  }
  EXPECT_GT(in_band, kPoints / 2);
  std::cout << "[ measured ] max angle to radial " << worst_near * 180 / kPi << " deg near the surface (bound "
            << near_bound * 180 / kPi << "), " << worst_band * 180 / kPi << " deg in the whole band (bound 10)\n";
}

TEST(MeshSdf, BandCoversTheSurfaceToHalfWidthLessADiagonal) {
  // One-sided: OpenVDB keeps voxels with |d| < half_width voxels active, and a stencil corner is at most sqrt(3)
  // voxels from x, so |d_mesh(x)| < (half_width - sqrt(3)) h puts x in the band. With d_mesh in [s, s + delta]
  // that holds for s in (-(hw - sqrt 3) h, (hw - sqrt 3) h - delta).
  const MeshSdf& sdf = sphere_sdf();
  const Deviation dev = deviation(sphere_mesh(), kRadius);
  const double reach = (kHalfWidth - std::sqrt(3.0)) * kVoxel;
  for (const ShellPoint& p : shell_points(-reach, reach - dev.delta, kPoints, kSeed + 3))
    ASSERT_TRUE(sdf.is_in_band(p.x)) << "x " << p.x.transpose() << ", |x| - r " << p.s;
  // And the band is that shell: 4/3 pi ((r + w)^3 - (r - w)^3) / h^3 voxels for w = half_width h (271,657).
  // Rel 1%: the mesh sits up to delta (0.07 voxel) inside the sphere, moving the shell by < 0.2% of its volume,
  // and the voxel centres' sampling of its two faces averages out over ~45,000 columns. Measured -0.2%.
  const double shell = 4.0 / 3.0 * kPi * (std::pow(kRadius + kBand, 3) - std::pow(kRadius - kBand, 3));
  EXPECT_TRUE(is_near(static_cast<double>(sdf.active_voxels()), shell / std::pow(kVoxel, 3), Tol{0.0, 0.01}));
  EXPECT_GT(sdf.build_seconds(), 0.0);
  EXPECT_GT(sdf.memory_bytes(), 4 * sdf.active_voxels());  // at least a float per active voxel
}

TEST(MeshSdf, SignsInsideAndOutsideAndTheBackgroundBeyondTheBand) {
  const MeshSdf& sdf = sphere_sdf();
  const Deviation dev = deviation(sphere_mesh(), kRadius);
  EXPECT_TRUE(is_near(sdf.background(), kBand, kFloat));
  // In the band: outside the sphere is outside the mesh (phi >= s - float); inside the shell r - delta, inside it
  // (phi <= s + delta + half a voxel by the first test, so s below -delta - h/2 is safely negative).
  for (const ShellPoint& p : shell_points(-kBand, kBand, kPoints, kSeed + 4)) {
    const double phi = sdf.phi(p.x);
    if (p.s > kFloat.abs) {
      ASSERT_GT(phi, 0.0) << "x " << p.x.transpose() << ", |x| - r " << p.s;
    }
    if (p.s < -dev.delta - 0.5 * kVoxel) {
      ASSERT_LT(phi, 0.0) << "x " << p.x.transpose() << ", |x| - r " << p.s;
    }
  }
  // Beyond the band (two voxels of stencil clear of it): exactly the background, with the sign of the side.
  for (const ShellPoint& p : shell_points(-kRadius + 0.01, -kBand - 2 * kVoxel, 2000, kSeed + 5)) {
    EXPECT_TRUE(is_near(sdf.phi(p.x), -sdf.background(), kFloat)) << "x " << p.x.transpose();
    EXPECT_FALSE(sdf.is_in_band(p.x));
  }
  for (const ShellPoint& p : shell_points(kBand + 2 * kVoxel, 5.0, 2000, kSeed + 6)) {
    EXPECT_TRUE(is_near(sdf.phi(p.x), sdf.background(), kFloat)) << "x " << p.x.transpose();
    EXPECT_FALSE(sdf.is_in_band(p.x));
  }
  // Far beyond the grid, where index coordinates would overflow int32 (1e12 m / 5 mm = 2e14): the far path.
  for (const Vec3& x : {Vec3(1e12, 0, 0), Vec3(0, -1e12, 3), Vec3(-1e300, 1e300, 0)}) {
    EXPECT_TRUE(is_near(sdf.phi(x), sdf.background(), kFloat)) << "x " << x.transpose();
    // The flat field's deterministic fallback, returned as is.
    EXPECT_EQ(sdf.gradient(x), Vec3::UnitY());
  }
  // The centre: deep inside, flat field, fallback normal.
  EXPECT_TRUE(is_near(sdf.phi(Vec3::Zero()), -sdf.background(), kFloat));
  EXPECT_EQ(sdf.gradient(Vec3::Zero()), Vec3::UnitY());
}

TEST(MeshSdf, NonFiniteQueryGivesNan) {
  const MeshSdf& sdf = sphere_sdf();
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  for (const Vec3& x : {Vec3(nan, 0, 0), Vec3(0.3, inf, 0), Vec3(0, 0, -inf)}) {
    const SdfSample s = sdf.sample(x);
    EXPECT_TRUE(std::isnan(s.phi));
    EXPECT_TRUE(std::isnan(sdf.phi(x)));
    EXPECT_FALSE(s.is_in_band);
    EXPECT_EQ(s.gradient, Vec3::UnitY());
  }
}

TEST(MeshSdf, ClosedMeshesAreClosed) {
  const MeshSdf& ico = sphere_sdf();
  EXPECT_TRUE(ico.is_closed());
  EXPECT_EQ(ico.boundary_edges(), 0);
  EXPECT_EQ(ico.non_manifold_edges(), 0);
  const Mesh ll = test::lat_long_sphere(kRadius, 16, 24);
  const MeshSdf sdf(ll.vertices, ll.triangles, 0.02, 2.0);
  EXPECT_TRUE(sdf.is_closed());
  EXPECT_EQ(sdf.boundary_edges(), 0);
}

TEST(MeshSdf, OpenSquareGivesTheUnsignedDistance) {
  // The square at z0 = 0.37 voxel, off the voxel planes so the kink of |z - z0| falls inside cells.
  Mesh m = test::square(0.1);
  const double z0 = 0.37 * kVoxel;
  for (Vec3& v : m.vertices) v.z() = z0;
  const MeshSdf sdf(m.vertices, m.triangles, kVoxel, kHalfWidth);
  EXPECT_FALSE(sdf.is_closed());
  EXPECT_EQ(sdf.boundary_edges(), 4);
  EXPECT_EQ(sdf.non_manifold_edges(), 0);
  // Over the interior and at least a voxel from the sheet, the stencil sits on one side where the distance is the
  // linear |z - z0|, which trilinear interpolation reproduces: only float round-off remains. In band up to
  // (hw - sqrt 3) voxels (previous test's argument).
  std::mt19937_64 rng(kSeed + 7);
  std::uniform_real_distribution<double> xy(-0.08, 0.08), side(kVoxel, (kHalfWidth - std::sqrt(3.0)) * kVoxel);
  for (int i = 0; i < 2000; ++i) {
    const double d = (i % 2 ? 1.0 : -1.0) * side(rng);
    const Vec3 x(xy(rng), xy(rng), z0 + d);
    ASSERT_TRUE(sdf.is_in_band(x));
    ASSERT_TRUE(is_near(sdf.phi(x), std::abs(d), kFloat)) << "x " << x.transpose();
    ASSERT_TRUE(is_near(sdf.gradient(x), Vec3(0, 0, d > 0 ? 1 : -1), Tol{1e-5, 0.0})) << "x " << x.transpose();
  }
  // Unsigned everywhere, including right on the sheet.
  std::uniform_real_distribution<double> box(-0.12, 0.12);
  for (int i = 0; i < 2000; ++i) ASSERT_GE(sdf.phi(Vec3(box(rng), box(rng), z0 + 0.1 * box(rng))), 0.0);
}

TEST(MeshSdf, HemisphereWithoutCapIsOpenAndUnsigned) {
  const int slices = 48;
  const Mesh m = test::lat_long_sphere(kRadius, 32, slices, /*upper_half_only=*/true);
  const MeshSdf sdf(m.vertices, m.triangles, kVoxel, kHalfWidth);
  EXPECT_FALSE(sdf.is_closed());
  EXPECT_EQ(sdf.boundary_edges(), slices);  // the equator
  EXPECT_EQ(sdf.non_manifold_edges(), 0);
  // No inside: points under the dome, a band's width in, are at the unsigned distance > 0.
  int checked = 0;
  for (const ShellPoint& p : shell_points(-kBand, -kVoxel, 4000, kSeed + 8)) {
    if (p.x.y() < 0.1) continue;  // keep to the dome, 0.1 m (> the band) clear of the rim at y = 0
    ++checked;
    ASSERT_GT(sdf.phi(p.x), 0.0) << "x " << p.x.transpose();
  }
  EXPECT_GT(checked, 1000);  // a third of the directions have y > 0.1 / (r - band) ~ 0.35 (measured ~1300)
}

TEST(MeshSdf, NonManifoldFinIsOpen) {
  const Mesh m = test::fin();
  const MeshSdf sdf(m.vertices, m.triangles, kVoxel, kHalfWidth);
  EXPECT_FALSE(sdf.is_closed());
  EXPECT_EQ(sdf.non_manifold_edges(), 1);
  EXPECT_EQ(sdf.boundary_edges(), 6);
}

void expect_input_error(const std::function<void()>& f, const std::string& fragment) {
  try {
    f();
    ADD_FAILURE() << "no InputError; expected one mentioning '" << fragment << "'";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

TEST(MeshSdf, BadInputThrowsInputError) {
  const Mesh good = test::icosphere(kRadius, 1);
  const auto build = [](const Mesh& m, double voxel, double half_width) {
    return [=] { MeshSdf(m.vertices, m.triangles, voxel, half_width); };
  };
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  expect_input_error(build(Mesh{good.vertices, {}}, kVoxel, kHalfWidth), "no triangles");
  Mesh bad = good;
  bad.vertices[7].y() = nan;
  expect_input_error(build(bad, kVoxel, kHalfWidth), "vertex 7 has a non-finite coordinate");
  bad = good;
  bad.vertices[3].z() = -inf;
  expect_input_error(build(bad, kVoxel, kHalfWidth), "vertex 3 has a non-finite coordinate");
  for (double voxel : {0.0, -0.01, nan, inf}) expect_input_error(build(good, voxel, kHalfWidth), "voxel_size");
  for (double half_width : {0.99, 0.0, -3.0, nan, inf})
    expect_input_error(build(good, kVoxel, half_width), "half_width");
  bad = good;
  bad.triangles[5][1] = static_cast<int>(good.vertices.size());
  expect_input_error(build(bad, kVoxel, kHalfWidth), "triangle 5 has vertex index");
  bad = good;
  bad.triangles[2][0] = -1;
  expect_input_error(build(bad, kVoxel, kHalfWidth), "triangle 2 has vertex index -1");
  bad = good;
  bad.triangles[4][2] = bad.triangles[4][0];
  expect_input_error(build(bad, kVoxel, kHalfWidth), "triangle 4 repeats a vertex");
  // The guards against impossible grids: 1 um voxels on this sphere would need ~7e12 band voxels.
  expect_input_error(build(good, 1e-6, kHalfWidth), "band voxels");
  bad = good;
  for (Vec3& v : bad.vertices) v += Vec3(1e7, 0, 0);  // 2e9 voxels from the origin
  expect_input_error(build(bad, kVoxel, kHalfWidth), "index range");
  // The smallest accepted half width builds.
  EXPECT_NO_THROW(build(good, kVoxel, 1.0)());
}

struct Result {
  double phi;
  Vec3 gradient;
  bool is_in_band;
};

bool same_bits(const Result& a, const Result& b) {
  // Bitwise: the same computation on the same input must give the same bits whatever the thread.
  return std::memcmp(&a.phi, &b.phi, sizeof(double)) == 0 &&
         std::memcmp(a.gradient.data(), b.gradient.data(), 3 * sizeof(double)) == 0 && a.is_in_band == b.is_in_band;
}

TEST(MeshSdf, ConcurrentQueriesMatchSerialOnes) {
  const MeshSdf& sdf = sphere_sdf();
  std::vector<ShellPoint> points = shell_points(-2 * kBand, 2 * kBand, kPoints, kSeed + 9);
  const auto query = [&](const Vec3& x) {
    const SdfSample s = sdf.sample(x);
    return Result{s.phi, s.gradient, s.is_in_band};
  };
  std::vector<Result> serial;
  serial.reserve(points.size());
  for (const ShellPoint& p : points) serial.push_back(query(p.x));

  // tbb::parallel_for, small grains so the workers interleave.
  std::vector<Result> tbb_out(points.size());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, points.size(), 16),
                    [&](const tbb::blocked_range<std::size_t>& r) {
                      for (std::size_t i = r.begin(); i != r.end(); ++i) tbb_out[i] = query(points[i].x);
                    });
  // Plain threads, all reading the same points at once: concurrency regardless of TBB's scheduling.
  const int threads = 4;
  std::vector<std::vector<Result>> thread_out(threads, std::vector<Result>(points.size()));
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t)
    pool.emplace_back([&, t] {
      for (std::size_t i = 0; i < points.size(); ++i) thread_out[t][i] = query(points[i].x);
    });
  for (std::thread& th : pool) th.join();

  for (std::size_t i = 0; i < points.size(); ++i) {
    ASSERT_TRUE(same_bits(tbb_out[i], serial[i])) << "point " << i;
    for (int t = 0; t < threads; ++t) ASSERT_TRUE(same_bits(thread_out[t][i], serial[i])) << "thread " << t;
  }
}

}  // namespace
}  // namespace weft::obstacle
