#pragma once
// A narrow-band signed distance field of a triangle mesh, sampled on an OpenVDB grid (Bridson, Marino, Fedkiw
// 2003 sample phi near the body on an octree; weft uses an OpenVDB narrow-band level set). Only Eigen types cross
// this header: OpenVDB is included by mesh_sdf.cpp alone, because it costs tens of seconds per translation unit.
#include <cstdint>
#include <memory>

#include "weft/core/types.hpp"

namespace weft::obstacle {

/// phi, its normalised gradient and whether the value came from the band alone, at one local point.
struct SdfSample {
  double phi = 0.0;               ///< m; negative inside for a closed mesh, >= 0 everywhere for an open one
  Vec3 gradient = Vec3::UnitY();  ///< unit; +y where the field is flat (see MeshSdf::gradient)
  bool is_in_band = false;        ///< all 8 voxels of the trilinear stencil of phi are active (MeshSdf::is_in_band)
};

/// The distance field of a triangle mesh on a grid of cubic voxels, accurate within a band around the surface.
///
/// Semantics:
/// - The grid has voxel centres at integer multiples of `voxel_size` (an OpenVDB linear transform, no offset).
///   Voxels closer than `half_width` voxels to the mesh are active and hold the distance to the mesh, computed by
///   openvdb::tools::meshToVolume (what meshToLevelSet and meshToUnsignedDistanceField call).
/// - Closed mesh (every edge used by exactly two triangles): the signed distance, negative inside. Inside/outside
///   comes from OpenVDB's flood fill, not from the triangles' winding, so orientation does not matter.
/// - Open mesh (some edge used by one triangle, or by more than two): the *unsigned* distance, >= 0 everywhere,
///   zero on the sheet; there is no inside. Callers subtract a thickness to get a shell. is_closed() says which.
/// - phi(x) is the trilinear interpolation of the 8 voxel values around x (as openvdb::tools::BoxSampler does).
///   Outside the band the voxels hold the background: +half_width * voxel_size outside the body, and for a closed
///   mesh -half_width * voxel_size deep inside it. So |phi| saturates at the band's half width; a point reported
///   at +background is "at least that far", not at that distance.
/// - Non-finite query points give phi = NaN (NaN in, NaN out, so a blown-up state is noticed downstream).
/// - Queries are const and safe from any number of threads at once (each call uses its own unregistered
///   accessor into the immutable tree).
class MeshSdf {
 public:
  /// Builds the field of `triangles` (#F, indices into `vertices`) over `vertices` (#V x 3, m) with cubic voxels of
  /// `voxel_size` (m) and a band of `half_width` voxels on each side of the surface. Throws InputError for no
  /// triangles, an index out of range or repeated in a triangle, a non-finite coordinate, voxel_size <= 0,
  /// half_width < 1, or a grid too large for the mesh (index range or estimated band size).
  MeshSdf(const Vec3s& vertices, const Tris& triangles, double voxel_size, double half_width);
  ~MeshSdf();
  MeshSdf(MeshSdf&&) noexcept;
  MeshSdf& operator=(MeshSdf&&) noexcept;
  MeshSdf(const MeshSdf&) = delete;
  MeshSdf& operator=(const MeshSdf&) = delete;

  /// Interpolated distance at local point x (m), in m; saturates at +-background() outside the band.
  double phi(const Vec3& x) const;
  /// Unit gradient of the interpolated field at x (m): central differences of phi at +-voxel_size/2 along each
  /// axis (continuous in x). Where those samples reach beyond the band but is_in_band(x), the gradient of the
  /// trilinear interpolant in x's own cell instead (so in-band normals use band values only). Where the length is
  /// below kMinGradient (flat field beyond the band, a medial point) or x is not finite, the fallback +y.
  Vec3 gradient(const Vec3& x) const;
  /// phi, gradient and band membership at x (m) in one call, sharing one accessor: what SdfObstacle uses.
  SdfSample sample(const Vec3& x) const;
  /// True when all 8 voxels of the trilinear stencil at x (m) are active, so phi(x) interpolates computed
  /// distances only (no background value mixed in).
  bool is_in_band(const Vec3& x) const;
  /// Index (into the constructor's `triangles`) of the triangle closest to the voxel nearest x (OpenVDB's
  /// polygon index grid), or -1 beyond the band. Within half a voxel of the true closest triangle of x.
  int closest_triangle(const Vec3& x) const;

  /// True when every edge is used by exactly two triangles: the field is signed. Otherwise it is unsigned.
  bool is_closed() const { return boundary_edges_ == 0 && non_manifold_edges_ == 0; }
  /// Edges used by exactly one triangle.
  std::int64_t boundary_edges() const { return boundary_edges_; }
  /// Edges used by more than two triangles.
  std::int64_t non_manifold_edges() const { return non_manifold_edges_; }

  /// Voxel edge length, m.
  double voxel_size() const { return voxel_size_; }
  /// Band half width, voxels.
  double half_width() const { return half_width_; }
  /// The value beyond the band, m: half_width * voxel_size (as stored, in float precision).
  double background() const;
  /// Number of active voxels (the band).
  std::int64_t active_voxels() const;
  /// Memory held by the grids (distance and closest triangle), bytes.
  std::int64_t memory_bytes() const;
  /// Wall time of the OpenVDB conversion (meshToVolume), s; excludes input checks and edge counting.
  double build_seconds() const { return build_seconds_; }

  /// Gradient length (m/m) below which gradient() falls back to +y. The field is stored in float, so differences
  /// over a voxel carry noise ~1e-7 m / 5e-3 m ~ 2e-5; 1e-3 keeps that noise under ~1 degree of direction.
  static constexpr double kMinGradient = 1e-3;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  double voxel_size_ = 0.0;
  double half_width_ = 0.0;
  std::int64_t triangle_count_ = 0;
  std::int64_t boundary_edges_ = 0;
  std::int64_t non_manifold_edges_ = 0;
  double build_seconds_ = 0.0;
};

}  // namespace weft::obstacle
