#pragma once
// A body whose mesh deforms (a skinned character, a mesh sequence): its distance field is rebuilt at animation
// samples and interpolated in time between two samples; only the parts the cloth can reach get a field.
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "weft/core/types.hpp"
#include "weft/obstacle/mesh_sdf.hpp"
#include "weft/obstacle/obstacle.hpp"

namespace weft::obstacle {

/// World vertex positions (#V x 3, m) of a deforming mesh at time t (s), written to `out`.
using MeshPositions = std::function<void(double t, Vec3s& out)>;

struct FieldSettings {
  double voxel_size = 0.0;       ///< m
  double half_width = 3.0;       ///< voxels
  double sample_interval = 0.0;  ///< s between field samples (one frame); steps never cross a sample time
};

/// A deforming triangle mesh seen through distance fields at sample times t_k = k * h.
///
/// Semantics:
/// - Parts: the mesh's connected components (triangles sharing vertices), each with its own MeshSdf: signed when
///   the part is closed, unsigned (>= 0, no inside) when open. The body's phi at a sample is the minimum over its
///   parts (their union), its normal and velocity those of the nearest part.
/// - In time: between samples k and k+1, phi(x, t) = (1 - a) phi_k(x) + a phi_k+1(x) with a = (t - t_k) / h, and
///   the normal is the normalised blend of the two gradients (Bridson, Marino, Fedkiw 2003 interpolate the field
///   between frames the same way).
/// - Surface velocity: on the triangle nearest x (OpenVDB's closest-polygon grid), at the closest point of the
///   triangle blended between the two samples, the barycentric blend of vertex velocities (x_k+1 - x_k) / h, so
///   it is the velocity the interpolated surface actually has.
/// - Culling: prepare() builds, for both samples around [t0, t1], the parts whose band touches a region around
///   the reach (the reach grown by kRegionMargin and two band widths). A field is rebuilt only when a new sample
///   is needed or the reach leaves the region it was built for. Parts left out read as beyond the band.
class DeformingObstacle final : public Obstacle {
 public:
  /// `triangles` over the vertices `positions` fills; throws InputError (from MeshSdf) for a bad mesh.
  DeformingObstacle(std::string name, Tris triangles, MeshPositions positions, FieldSettings settings);
  ~DeformingObstacle() override;

  Sample sample(const Vec3& x, double t) const override;
  const std::string& name() const override { return name_; }
  void prepare(double t0, double t1, const Box3& reach) override;
  /// The largest vertex speed, (x_k+1 - x_k) / h, of the parts near `reach`; needs prepare() for [t0, t1].
  double max_speed(const Box3& reach, double t0, double t1) const override;
  FieldStats take_field_stats() override;
  /// To the surface the fields see at t (the two samples blended, as sample() does); t in the prepared interval.
  std::vector<Binding> bind(const Vec3s& x, double t) const override;
  Vec3s bound_points(const std::vector<Binding>& bindings, double t) const override;

  /// Connected components of the mesh.
  int part_count() const { return static_cast<int>(parts_.size()); }
  /// Parts with a field at the earlier sample of the prepared interval.
  int built_parts() const;
  /// Parts that are not closed (their fields are unsigned).
  int open_parts() const;

  /// Margin, m, added around the reach when a field is built, so that a cloth moving within a frame does not force
  /// a rebuild at every step.
  static constexpr double kRegionMargin = 0.25;

 private:
  struct Part {
    std::vector<int> vertices;  ///< global indices
    Tris triangles;             ///< indices into `vertices`
    std::vector<int> global_triangles;
    bool is_closed = true;
  };
  struct Slot;
  struct Nearest;

  long sample_index(double t) const;
  void ensure(int slot, long k, const Box3& reach);
  Nearest nearest(const Slot& slot, const Vec3& x) const;
  double blend_weight(double t) const;    ///< t's place between the prepared samples, in [0, 1]
  Vec3 vertex_at(int v, double a) const;  ///< vertex v blended between the samples at weight a

  std::string name_;
  Tris triangles_;
  MeshPositions positions_;
  FieldSettings settings_;
  std::vector<Part> parts_;
  std::vector<std::unique_ptr<Slot>> slots_;  ///< two: samples k and k+1
  std::vector<double> part_speed_;            ///< per part, its fastest vertex over the prepared interval, m/s
  long speed_interval_ = -1;                  ///< the interval part_speed_ is for
  FieldStats pending_;
};

}  // namespace weft::obstacle
