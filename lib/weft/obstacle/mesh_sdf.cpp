#include "weft/obstacle/mesh_sdf.hpp"

// The only weft translation unit that includes OpenVDB (STYLE.md, "Build habits").
#include <openvdb/openvdb.h>
#include <openvdb/tools/MeshToVolume.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <limits>
#include <mutex>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "weft/core/check.hpp"
#include "weft/core/error.hpp"
#include "weft/scene/mesh_topology.hpp"

namespace weft::obstacle {

namespace {

// Index coordinates must stay far from the int32 range of openvdb::Coord, with room for the band.
constexpr double kMaxIndex = 1 << 30;
// A band larger than this would need several GB (a float leaf of 8^3 voxels is ~2.1 kB, and a thin band fills
// its leaves about half): refuse it with a message instead of running out of memory.
constexpr double kMaxBandVoxels = 5e8;

void initialize_openvdb() {
  static std::once_flag once;
  std::call_once(once, [] { openvdb::initialize(); });
}

std::string format_vec(const Vec3& v) {
  std::ostringstream s;
  s << "(" << v.x() << ", " << v.y() << ", " << v.z() << ")";
  return s.str();
}

void validate(const Vec3s& vertices, const Tris& triangles, double voxel_size, double half_width) {
  const std::string where = "mesh SDF: ";
  if (triangles.empty()) throw InputError(where + "the mesh has no triangles");
  if (!(voxel_size > 0.0) || !std::isfinite(voxel_size)) {
    std::ostringstream s;
    s << where << "voxel_size must be a finite number > 0 m, got " << voxel_size;
    throw InputError(s.str());
  }
  if (!(half_width >= 1.0) || !std::isfinite(half_width)) {
    std::ostringstream s;
    s << where << "half_width must be a finite number >= 1 voxel, got " << half_width;
    throw InputError(s.str());
  }
  const int n = static_cast<int>(vertices.size());
  if (vertices.size() > static_cast<std::size_t>(std::numeric_limits<int>::max()))
    throw InputError(where + "more vertices than an int can index");
  for (std::size_t f = 0; f < triangles.size(); ++f) {
    const Tri& t = triangles[f];
    for (int k = 0; k < 3; ++k) {
      if (t[k] < 0 || t[k] >= n) {
        std::ostringstream s;
        s << where << "triangle " << f << " has vertex index " << t[k] << ", expected 0.." << n - 1 << " (" << n
          << " vertices)";
        throw InputError(s.str());
      }
    }
    if (t[0] == t[1] || t[1] == t[2] || t[2] == t[0]) {
      std::ostringstream s;
      s << where << "triangle " << f << " repeats a vertex: (" << t[0] << ", " << t[1] << ", " << t[2] << ")";
      throw InputError(s.str());
    }
  }
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity());
  Vec3 hi = -lo;
  for (std::size_t i = 0; i < vertices.size(); ++i) {
    if (!vertices[i].allFinite()) {
      std::ostringstream s;
      s << where << "vertex " << i << " has a non-finite coordinate " << format_vec(vertices[i]);
      throw InputError(s.str());
    }
    lo = lo.cwiseMin(vertices[i]);
    hi = hi.cwiseMax(vertices[i]);
  }
  const double extent = std::max(lo.cwiseAbs().maxCoeff(), hi.cwiseAbs().maxCoeff());
  if (extent / voxel_size + half_width + 2.0 > kMaxIndex) {
    std::ostringstream s;
    s << where << "a vertex " << extent << " m from the origin is " << extent / voxel_size << " voxels of "
      << voxel_size << " m away, beyond the grid's index range (" << kMaxIndex
      << "); use a larger voxel_size or move the mesh near the origin";
    throw InputError(s.str());
  }
  // The band holds ~ area / voxel_size^2 voxels per voxel of width, on both sides of the surface.
  double area = 0.0;
  for (const Tri& t : triangles)
    area += 0.5 * (vertices[t[1]] - vertices[t[0]]).cross(vertices[t[2]] - vertices[t[0]]).norm();
  const double estimate = area / (voxel_size * voxel_size) * 2.0 * half_width;
  if (estimate > kMaxBandVoxels) {
    std::ostringstream s;
    s << where << "voxel_size " << voxel_size << " m with half_width " << half_width << " would need about " << estimate
      << " band voxels for " << area << " m^2 of surface (limit " << kMaxBandVoxels << "); use a larger voxel_size";
    throw InputError(s.str());
  }
}

/// The MeshDataAdapter that openvdb::tools::meshToVolume reads: triangles over points already in index space
/// (kept in double, unlike meshToLevelSet's float copies of the world positions).
struct IndexSpaceMesh {
  const std::vector<openvdb::Vec3d>* points;
  const Tris* triangles;
  std::size_t polygonCount() const { return triangles->size(); }
  std::size_t pointCount() const { return points->size(); }
  std::size_t vertexCount(std::size_t) const { return 3; }
  void getIndexSpacePoint(std::size_t n, std::size_t v, openvdb::Vec3d& pos) const {
    pos = (*points)[static_cast<std::size_t>((*triangles)[n][v])];
  }
};

}  // namespace

struct MeshSdf::Impl {
  openvdb::FloatGrid::ConstPtr grid;
  openvdb::Int32Grid::ConstPtr closest;  ///< closest-triangle index per band voxel (meshToVolume computes it anyway)
  double inv_voxel = 0.0;                ///< 1 / voxel_size, 1/m: world -> index space
  double background = 0.0;               ///< m, the value stored beyond the band outside
  Vec3 far_lo = Vec3::Zero();  ///< index space: points below (or at and above far_hi) are beyond every active voxel
  Vec3 far_hi = Vec3::Zero();

  using Accessor = openvdb::FloatGrid::ConstUnsafeAccessor;

  /// An accessor of our own per call: registered accessors insert themselves into a concurrent hash map of the
  /// tree, which costs more than a whole query; unregistered ones are safe because the tree never changes.
  Accessor accessor() const { return grid->getConstUnsafeAccessor(); }

  /// The 8 voxel values around a point and its position in their cell.
  struct Stencil {
    double v[8] = {};        ///< m; index (i << 2) | (j << 1) | k for the corner offset (i, j, k)
    Vec3 w = Vec3::Zero();   ///< position in the cell, each in [0, 1)
    bool is_active = false;  ///< all 8 voxels active: no background value mixed in
    bool is_far = false;     ///< beyond every active voxel: all 8 hold the exterior background
    bool is_finite = true;   ///< false for a non-finite point
  };

  Stencil stencil(Accessor& acc, const Vec3& x) const {
    Stencil s;
    const Vec3 u = x * inv_voxel;
    if (!u.allFinite()) {
      s.is_finite = false;
      return s;
    }
    // Beyond the padded active bounding box every stencil voxel holds the exterior background (the interior of
    // a closed mesh is enclosed by the band). This keeps far points fast and their indices inside int32.
    if ((u.array() < far_lo.array()).any() || (u.array() >= far_hi.array()).any()) {
      s.is_far = true;
      return s;
    }
    const Vec3 f(std::floor(u.x()), std::floor(u.y()), std::floor(u.z()));
    s.w = u - f;
    const openvdb::Coord c0(static_cast<int>(f.x()), static_cast<int>(f.y()), static_cast<int>(f.z()));
    bool active = true;
    for (int i = 0; i < 8; ++i) {
      float value = 0.0f;
      active &= acc.probeValue(c0.offsetBy(i >> 2, (i >> 1) & 1, i & 1), value);
      s.v[i] = value;
    }
    s.is_active = active;
    return s;
  }

  /// Trilinear interpolation of the stencil, with the weights of openvdb::tools::BoxSampler (in double).
  double value(const Stencil& s) const {
    if (!s.is_finite) return std::numeric_limits<double>::quiet_NaN();
    if (s.is_far) return background;
    const auto lerp = [](double a, double b, double t) { return a + t * (b - a); };
    const double* v = s.v;
    const double x00 = lerp(v[0], v[4], s.w.x()), x01 = lerp(v[1], v[5], s.w.x());
    const double x10 = lerp(v[2], v[6], s.w.x()), x11 = lerp(v[3], v[7], s.w.x());
    return lerp(lerp(x00, x01, s.w.z()), lerp(x10, x11, s.w.z()), s.w.y());
  }

  /// Gradient of the trilinear interpolant inside the stencil's cell, 1 (m/m), not normalised.
  Vec3 cell_gradient(const Stencil& s) const {
    const auto lerp = [](double a, double b, double t) { return a + t * (b - a); };
    const auto bilerp = [&](double a00, double a01, double a10, double a11, double t0, double t1) {
      return lerp(lerp(a00, a01, t1), lerp(a10, a11, t1), t0);
    };
    const double* v = s.v;
    const Vec3& w = s.w;
    // d/dw_x: differences along i, bilinear in (w_y, w_z); likewise for y and z.
    const double gx = bilerp(v[4] - v[0], v[5] - v[1], v[6] - v[2], v[7] - v[3], w.y(), w.z());
    const double gy = bilerp(v[2] - v[0], v[3] - v[1], v[6] - v[4], v[7] - v[5], w.x(), w.z());
    const double gz = bilerp(v[1] - v[0], v[3] - v[2], v[5] - v[4], v[7] - v[6], w.x(), w.y());
    return Vec3(gx, gy, gz) * inv_voxel;
  }

  /// Central differences of the interpolant over one voxel, phi(x + h/2 e_i) - phi(x - h/2 e_i): continuous in
  /// x. Where one of those 6 samples reaches beyond the band but x's own stencil is active (the last voxel or so
  /// of the band), the gradient of the interpolant in x's cell instead, so that in-band samples never mix in the
  /// background (measured: that mix tilts normals by up to 11 degrees on a sphere at 5 mm voxels).
  Vec3 gradient(Accessor& acc, const Vec3& x, const Stencil& at_x) const {
    if (!at_x.is_finite || at_x.is_far) return Vec3::UnitY();
    const double h = 1.0 / inv_voxel;
    Vec3 g;
    bool is_active = true;
    for (int i = 0; i < 3; ++i) {
      Vec3 e = Vec3::Zero();
      e[i] = 0.5 * h;
      const Stencil plus = stencil(acc, x + e), minus = stencil(acc, x - e);
      is_active = is_active && plus.is_active && minus.is_active;
      g[i] = (value(plus) - value(minus)) * inv_voxel;
    }
    if (!is_active && at_x.is_active) g = cell_gradient(at_x);
    const double n = g.norm();
    if (!(n >= kMinGradient)) return Vec3::UnitY();
    return g / n;
  }
};

MeshSdf::MeshSdf(const Vec3s& vertices, const Tris& triangles, double voxel_size, double half_width)
    : voxel_size_(voxel_size), half_width_(half_width), triangle_count_(static_cast<std::int64_t>(triangles.size())) {
  validate(vertices, triangles, voxel_size, half_width);
  const scene::EdgeUse edges = scene::count_edge_uses(triangles);
  boundary_edges_ = edges.boundary;
  non_manifold_edges_ = edges.non_manifold;
  initialize_openvdb();

  const openvdb::math::Transform::Ptr xform = openvdb::math::Transform::createLinearTransform(voxel_size);
  std::vector<openvdb::Vec3d> points(vertices.size());
  for (std::size_t i = 0; i < vertices.size(); ++i)
    points[i] = xform->worldToIndex(openvdb::Vec3d(vertices[i].x(), vertices[i].y(), vertices[i].z()));
  const IndexSpaceMesh mesh{&points, &triangles};
  // Open meshes have no inside for the flood fill to find: ask for the unsigned distance instead.
  const int flags = is_closed() ? 0 : openvdb::tools::UNSIGNED_DISTANCE_FIELD;
  const float width = static_cast<float>(half_width);

  const auto start = std::chrono::steady_clock::now();
  auto closest = openvdb::Int32Grid::create(openvdb::Int32(openvdb::util::INVALID_IDX));
  openvdb::FloatGrid::Ptr grid =
      openvdb::tools::meshToVolume<openvdb::FloatGrid>(mesh, *xform, width, width, flags, closest.get());
  build_seconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  impl_ = std::make_unique<Impl>();
  impl_->inv_voxel = 1.0 / voxel_size;
  impl_->background = static_cast<double>(grid->background());
  const openvdb::CoordBBox box = grid->evalActiveVoxelBoundingBox();
  if (box.empty()) {
    // Nothing active (cannot happen for a mesh with area, but keep the far test correct): everything is far.
    impl_->far_lo = Vec3::Constant(std::numeric_limits<double>::infinity());
    impl_->far_hi = -impl_->far_lo;
  } else {
    // floor(u) in [min - 1, max] keeps every stencil voxel within one voxel of the active box.
    impl_->far_lo = Vec3(box.min().x(), box.min().y(), box.min().z()) - Vec3::Ones();
    impl_->far_hi = Vec3(box.max().x(), box.max().y(), box.max().z()) + Vec3::Ones();
  }
  impl_->grid = std::move(grid);
  impl_->closest = std::move(closest);
}

MeshSdf::~MeshSdf() = default;
MeshSdf::MeshSdf(MeshSdf&&) noexcept = default;
MeshSdf& MeshSdf::operator=(MeshSdf&&) noexcept = default;

double MeshSdf::phi(const Vec3& x) const {
  Impl::Accessor acc = impl_->accessor();
  return impl_->value(impl_->stencil(acc, x));
}

Vec3 MeshSdf::gradient(const Vec3& x) const {
  Impl::Accessor acc = impl_->accessor();
  return impl_->gradient(acc, x, impl_->stencil(acc, x));
}

SdfSample MeshSdf::sample(const Vec3& x) const {
  Impl::Accessor acc = impl_->accessor();
  const Impl::Stencil at_x = impl_->stencil(acc, x);
  SdfSample s;
  s.phi = impl_->value(at_x);
  s.gradient = impl_->gradient(acc, x, at_x);
  s.is_in_band = at_x.is_active;
  return s;
}

bool MeshSdf::is_in_band(const Vec3& x) const {
  Impl::Accessor acc = impl_->accessor();
  return impl_->stencil(acc, x).is_active;
}

int MeshSdf::closest_triangle(const Vec3& x) const {
  const Vec3 u = x * impl_->inv_voxel;
  if (!u.allFinite() || (u.array() < impl_->far_lo.array()).any() || (u.array() >= impl_->far_hi.array()).any())
    return -1;
  const openvdb::Coord c(static_cast<int>(std::lround(u.x())), static_cast<int>(std::lround(u.y())),
                         static_cast<int>(std::lround(u.z())));
  openvdb::Int32 index = 0;
  if (!impl_->closest->getConstUnsafeAccessor().probeValue(c, index)) return -1;
  return index >= 0 && index < static_cast<openvdb::Int32>(triangle_count_) ? index : -1;
}

double MeshSdf::background() const { return impl_->background; }

std::int64_t MeshSdf::active_voxels() const { return static_cast<std::int64_t>(impl_->grid->activeVoxelCount()); }

std::int64_t MeshSdf::memory_bytes() const {
  return static_cast<std::int64_t>(impl_->grid->memUsage() + impl_->closest->memUsage());
}

}  // namespace weft::obstacle
