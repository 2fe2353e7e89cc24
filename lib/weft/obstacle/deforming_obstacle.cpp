#include "weft/obstacle/deforming_obstacle.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>
#include <utility>

#include "weft/core/check.hpp"
#include "weft/core/closest_point.hpp"
#include "weft/obstacle/surface_binding.hpp"
#include "weft/scene/mesh_topology.hpp"

namespace weft::obstacle {

struct DeformingObstacle::Slot {
  long k = -1;                                 ///< sample index; -1: empty
  Box3 region;                                 ///< where the fields are valid
  Vec3s x;                                     ///< world positions at t_k
  std::vector<std::unique_ptr<MeshSdf>> sdfs;  ///< per part; null: culled
  std::vector<Box3> bounds;                    ///< per part: vertex box grown by the band
};

/// The nearest part at one sample: its phi and gradient, and the part and triangle for the velocity.
struct DeformingObstacle::Nearest {
  double phi = 0.0;
  Vec3 gradient = Vec3::UnitY();
  int part = -1;
  int triangle = -1;  ///< global triangle index, -1 beyond the band
};

namespace {

std::vector<int> find_components(const Tris& triangles, int vertex_count) {
  std::vector<int> root(vertex_count);
  std::iota(root.begin(), root.end(), 0);
  const auto find = [&](int v) {
    while (root[v] != v) v = root[v] = root[root[v]];
    return v;
  };
  for (const Tri& t : triangles)
    for (int k = 1; k < 3; ++k) root[find(t[k])] = find(t[0]);
  for (int v = 0; v < vertex_count; ++v) root[v] = find(v);
  return root;
}

}  // namespace

DeformingObstacle::DeformingObstacle(std::string name, Tris triangles, MeshPositions positions, FieldSettings settings)
    : name_(std::move(name)), triangles_(std::move(triangles)), positions_(std::move(positions)), settings_(settings) {
  WEFT_CHECK(settings_.sample_interval > 0.0);
  int vertex_count = 0;
  for (const Tri& t : triangles_) vertex_count = std::max({vertex_count, t[0] + 1, t[1] + 1, t[2] + 1});
  const std::vector<int> root = find_components(triangles_, vertex_count);
  std::vector<int> part_of_root(vertex_count, -1), local(vertex_count, -1);
  for (int f = 0; f < static_cast<int>(triangles_.size()); ++f) {
    const int r = root[triangles_[f][0]];
    if (part_of_root[r] < 0) {
      part_of_root[r] = static_cast<int>(parts_.size());
      parts_.emplace_back();
    }
    Part& p = parts_[part_of_root[r]];
    Tri t;
    for (int k = 0; k < 3; ++k) {
      const int v = triangles_[f][k];
      if (local[v] < 0) {
        local[v] = static_cast<int>(p.vertices.size());
        p.vertices.push_back(v);
      }
      t[k] = local[v];
    }
    p.triangles.push_back(t);
    p.global_triangles.push_back(f);
  }
  for (Part& p : parts_) p.is_closed = scene::count_edge_uses(p.triangles).is_closed();
  for (int i = 0; i < 2; ++i) slots_.push_back(std::make_unique<Slot>());
}

DeformingObstacle::~DeformingObstacle() = default;

long DeformingObstacle::sample_index(double t) const {
  // Frame times are (f - start) / fps: allow their round-off so a step starting on a sample belongs to it.
  return static_cast<long>(std::floor(t / settings_.sample_interval + 1e-6));
}

void DeformingObstacle::ensure(int slot_index, long k, const Box3& reach) {
  Slot& slot = *slots_[slot_index];
  if (slot.k == k && slot.region.contains(reach)) return;
  Slot& other = *slots_[1 - slot_index];
  if (other.k == k && other.region.contains(reach)) {  // the next interval reuses the later sample
    std::swap(slot, other);
    return;
  }
  const double band = (settings_.half_width + 1.0) * settings_.voxel_size;
  slot.k = k;
  slot.region = reach;
  slot.region.min().array() -= kRegionMargin;
  slot.region.max().array() += kRegionMargin;
  positions_(k * settings_.sample_interval, slot.x);
  slot.sdfs.clear();
  slot.sdfs.resize(parts_.size());
  slot.bounds.assign(parts_.size(), Box3());
  const auto start = std::chrono::steady_clock::now();
  for (size_t p = 0; p < parts_.size(); ++p) {
    Box3 box;
    Vec3s local;
    local.reserve(parts_[p].vertices.size());
    for (int v : parts_[p].vertices) {
      box.extend(slot.x[v]);
      local.push_back(slot.x[v]);
    }
    box.min().array() -= band;
    box.max().array() += band;
    slot.bounds[p] = box;
    if (!box.intersects(slot.region)) continue;  // culled: nothing of the cloth can come near it this interval
    slot.sdfs[p] = std::make_unique<MeshSdf>(local, parts_[p].triangles, settings_.voxel_size, settings_.half_width);
    ++pending_.builds;
  }
  pending_.build_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

void DeformingObstacle::prepare(double t0, double t1, const Box3& reach) {
  const long k = sample_index(t0);
  WEFT_CHECK(t1 <= (k + 1 + 1e-6) * settings_.sample_interval);  // the stepper lands on every frame
  // The later sample first: when moving to the next interval, slot 1's old sample k moves to slot 0.
  if (slots_[0]->k != k && slots_[1]->k == k) std::swap(slots_[0], slots_[1]);
  ensure(0, k, reach);
  ensure(1, k + 1, reach);
  // Each part's fastest vertex over the interval, once per interval rather than in every max_speed call (a rebuild
  // for a larger region keeps the sample positions).
  if (speed_interval_ == k) return;
  speed_interval_ = k;
  part_speed_.assign(parts_.size(), 0.0);
  for (size_t p = 0; p < parts_.size(); ++p)
    for (int v : parts_[p].vertices)
      part_speed_[p] = std::max(part_speed_[p], (slots_[1]->x[v] - slots_[0]->x[v]).norm() / settings_.sample_interval);
}

DeformingObstacle::Nearest DeformingObstacle::nearest(const Slot& slot, const Vec3& x) const {
  Nearest n;
  n.phi = settings_.half_width * settings_.voxel_size;  // beyond every band
  for (size_t p = 0; p < parts_.size(); ++p) {
    if (!slot.sdfs[p] || !slot.bounds[p].contains(x)) continue;
    const SdfSample s = slot.sdfs[p]->sample(x);
    if (n.part >= 0 && !(s.phi < n.phi)) continue;
    n.phi = s.phi;
    n.gradient = s.gradient;
    n.part = static_cast<int>(p);
    const int local = slot.sdfs[p]->closest_triangle(x);
    n.triangle = local >= 0 ? parts_[p].global_triangles[local] : -1;
  }
  return n;
}

double DeformingObstacle::blend_weight(double t) const {
  WEFT_CHECK(slots_[0]->k >= 0 && slots_[1]->k == slots_[0]->k + 1);
  return std::clamp(t / settings_.sample_interval - slots_[0]->k, 0.0, 1.0);
}

Vec3 DeformingObstacle::vertex_at(int v, double a) const { return (1.0 - a) * slots_[0]->x[v] + a * slots_[1]->x[v]; }

Sample DeformingObstacle::sample(const Vec3& x, double t) const {
  const Slot& s0 = *slots_[0];
  const Slot& s1 = *slots_[1];
  const double a = blend_weight(t);
  const Nearest n0 = nearest(s0, x), n1 = nearest(s1, x);
  Sample out;
  out.phi = (1.0 - a) * n0.phi + a * n1.phi;
  const Vec3 g = (1.0 - a) * n0.gradient + a * n1.gradient;
  out.normal = g.norm() > MeshSdf::kMinGradient ? Vec3(g.normalized()) : (a < 0.5 ? n0.gradient : n1.gradient);
  const int f =
      a < 0.5 ? (n0.triangle >= 0 ? n0.triangle : n1.triangle) : (n1.triangle >= 0 ? n1.triangle : n0.triangle);
  if (f < 0) return out;  // beyond the band: no contact uses the velocity
  Vec3 corner[3], velocity[3];
  for (int k = 0; k < 3; ++k) {
    const int v = triangles_[f][k];
    corner[k] = vertex_at(v, a);
    velocity[k] = (s1.x[v] - s0.x[v]) / settings_.sample_interval;
  }
  const weft::TrianglePoint c = weft::closest_point_on_triangle(x, corner[0], corner[1], corner[2]);
  out.velocity = c.barycentric[0] * velocity[0] + c.barycentric[1] * velocity[1] + c.barycentric[2] * velocity[2];
  return out;
}

std::vector<Binding> DeformingObstacle::bind(const Vec3s& x, double t) const {
  const double a = blend_weight(t);
  Vec3s surface(slots_[0]->x.size());
  for (size_t v = 0; v < surface.size(); ++v) surface[v] = vertex_at(int(v), a);
  return bind_to_mesh(triangles_, surface, x);
}

Vec3s DeformingObstacle::bound_points(const std::vector<Binding>& bindings, double t) const {
  // Only the bound triangles' corners are blended: a step asks for a few points of a large mesh.
  const double a = blend_weight(t);
  Vec3s out(bindings.size());
  for (size_t i = 0; i < bindings.size(); ++i) {
    const Tri& f = triangles_[bindings[i].triangle];
    out[i] = mesh_bound_point(bindings[i], vertex_at(f[0], a), vertex_at(f[1], a), vertex_at(f[2], a));
  }
  return out;
}

double DeformingObstacle::max_speed(const Box3& reach, double t0, double /*t1*/) const {
  const Slot& s0 = *slots_[0];
  const Slot& s1 = *slots_[1];
  WEFT_CHECK(s0.k == sample_index(t0) && s1.k == s0.k + 1);
  double speed = 0.0;
  for (size_t p = 0; p < parts_.size(); ++p)
    if (s0.bounds[p].intersects(reach) || s1.bounds[p].intersects(reach)) speed = std::max(speed, part_speed_[p]);
  return speed;
}

FieldStats DeformingObstacle::take_field_stats() {
  FieldStats s = pending_;
  pending_ = FieldStats{};
  s.has_field = true;
  for (const auto& slot : slots_)
    for (const auto& sdf : slot->sdfs)
      if (sdf) s.voxels += sdf->active_voxels();
  return s;
}

int DeformingObstacle::built_parts() const {
  return static_cast<int>(
      std::count_if(slots_[0]->sdfs.begin(), slots_[0]->sdfs.end(), [](const auto& p) { return p != nullptr; }));
}

int DeformingObstacle::open_parts() const {
  return static_cast<int>(std::count_if(parts_.begin(), parts_.end(), [](const Part& p) { return !p.is_closed; }));
}

}  // namespace weft::obstacle
