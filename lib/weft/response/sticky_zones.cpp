#include "weft/response/sticky_zones.hpp"

#include <algorithm>

#include "weft/core/error.hpp"

namespace weft::response {
namespace {

// Step ends land on frame times up to round-off.
constexpr double kTimeSlack = 1e-9;

}  // namespace

StickyZones::StickyZones(const scene::Scene& scene, const model::ClothSystem& system) : mass_(system.mass) {
  for (const scene::StickyZone& z : scene.sticky_zones) {
    Zone zone;
    const int first = system.cloths[z.cloth].first_vertex;
    double zone_mass = 0.0;
    for (int v : z.vertices) {
      zone.vertices.push_back(first + v);
      zone_mass += system.mass[first + v];
    }
    for (int v : zone.vertices) {
      zone.k.push_back(z.stiffness * system.mass[v] / zone_mass);
      zone.c.push_back(z.damping * system.mass[v] / zone_mass);
    }
    zone.obstacle = z.target.obstacle_index;
    zone.t_begin = scene.frames.time_of(z.first_frame);
    zone.t_end = scene.frames.time_of(z.last_frame);
    zone.fade = z.fade_frames / scene.frames.fps;
    zone.break_distance = z.break_distance;
    zone.is_broken.assign(zone.vertices.size(), 0);
    zones_.push_back(std::move(zone));
  }
}

double StickyZones::weight(int z, double t) const {
  const Zone& zone = zones_[z];
  if (t < zone.t_begin || t > zone.t_end) return 0.0;
  if (zone.fade <= 0.0) return 1.0;
  return std::clamp(std::min(t - zone.t_begin, zone.t_end - t) / zone.fade, 0.0, 1.0);
}

bool StickyZones::is_active(const Zone& zone, double t0, double t1) const {
  return t0 >= zone.t_begin - kTimeSlack && t1 <= zone.t_end + kTimeSlack;
}

bool StickyZones::is_in_window(const Zone& zone, double t) const { return is_active(zone, t, t); }

Vec3s StickyZones::targets_of(const obstacle::Obstacles& obstacles, const Zone& zone, double t) const {
  if (zone.obstacle < 0) {
    Vec3s out(zone.bindings.size());
    for (size_t i = 0; i < out.size(); ++i) out[i] = zone.bindings[i].local;
    return out;
  }
  return obstacles[zone.obstacle]->bound_points(zone.bindings, t);
}

Vec3s StickyZones::targets(const obstacle::Obstacles& obstacles, int z, double t) const {
  return targets_of(obstacles, zones_[z], t);
}

void StickyZones::pull(const obstacle::Obstacles& obstacles, const Vec3s& x, double t0, double t1, Vec3s& v) {
  const double dt = t1 - t0;
  for (size_t z = 0; z < zones_.size(); ++z) {
    Zone& zone = zones_[z];
    if (!is_active(zone, t0, t1)) continue;
    if (!zone.is_bound) {  // bound where the points are when the window opens
      Vec3s at(zone.vertices.size());
      for (size_t i = 0; i < at.size(); ++i) at[i] = x[zone.vertices[i]];
      if (zone.obstacle < 0) {
        zone.bindings.assign(at.size(), obstacle::Binding{});
        for (size_t i = 0; i < at.size(); ++i) zone.bindings[i].local = at[i];
      } else {
        zone.bindings = obstacles[zone.obstacle]->bind(at, t0);
      }
      zone.is_bound = true;
    }
    const double w = weight(static_cast<int>(z), 0.5 * (t0 + t1));
    if (w <= 0.0) continue;
    const Vec3s p0 = targets_of(obstacles, zone, t0), p1 = targets_of(obstacles, zone, t1);
    for (size_t i = 0; i < zone.vertices.size(); ++i) {
      const int vi = zone.vertices[i];
      if (zone.is_broken[i] || !(mass_[vi] > 0.0)) continue;
      const double k = w * zone.k[i] / mass_[vi], c = w * zone.c[i] / mass_[vi];  // per unit mass
      const Vec3 u = (p1[i] - p0[i]) / dt;
      v[vi] = (v[vi] + dt * (k * (p1[i] - x[vi]) + c * u)) / (1.0 + dt * c + dt * dt * k);
    }
  }
}

int StickyZones::let_go(const obstacle::Obstacles& obstacles, const Vec3s& x, double t0, double t1) {
  int count = 0;
  for (size_t z = 0; z < zones_.size(); ++z) {
    Zone& zone = zones_[z];
    if (!zone.is_bound || zone.break_distance <= 0.0 || !is_active(zone, t0, t1)) continue;
    if (weight(static_cast<int>(z), 0.5 * (t0 + t1)) <= 0.0) continue;
    const Vec3s p = targets_of(obstacles, zone, t1);
    for (size_t i = 0; i < zone.vertices.size(); ++i) {
      if (zone.is_broken[i] || (x[zone.vertices[i]] - p[i]).norm() <= zone.break_distance) continue;
      zone.is_broken[i] = 1;
      ++count;
    }
  }
  return count;
}

int StickyZones::broken() const {
  int n = 0;
  for (const Zone& z : zones_) n += static_cast<int>(std::count(z.is_broken.begin(), z.is_broken.end(), 1));
  return n;
}

int StickyZones::held(double t) const {
  int n = 0;
  for (const Zone& z : zones_)
    if (z.is_bound && is_in_window(z, t)) n += static_cast<int>(std::count(z.is_broken.begin(), z.is_broken.end(), 0));
  return n;
}

void write_attachments(const std::vector<Attachments>& zones, ByteWriter& out) {
  out.put<std::uint64_t>(zones.size());
  for (const Attachments& z : zones) {
    out.put<std::uint8_t>(z.is_bound);
    out.put<std::uint64_t>(z.is_broken.size());
    for (char broken : z.is_broken) out.put<std::uint8_t>(broken);
    out.put<std::uint64_t>(z.bindings.size());
    for (const obstacle::Binding& b : z.bindings) {
      out.put<std::int32_t>(b.triangle);
      for (int k = 0; k < 3; ++k) out.put(b.barycentric[k]);
      for (int k = 0; k < 3; ++k) out.put(b.local[k]);
    }
  }
}

std::vector<Attachments> read_attachments(ByteReader& in) {
  std::vector<Attachments> zones(in.count(1));
  for (Attachments& z : zones) {
    z.is_bound = in.get<std::uint8_t>() != 0;
    z.is_broken.resize(in.count(1));
    for (char& broken : z.is_broken) broken = static_cast<char>(in.get<std::uint8_t>());
    z.bindings.resize(in.count(4 + 6 * sizeof(double)));
    for (obstacle::Binding& b : z.bindings) {
      b.triangle = in.get<std::int32_t>();
      for (int k = 0; k < 3; ++k) b.barycentric[k] = in.get<double>();
      for (int k = 0; k < 3; ++k) b.local[k] = in.get<double>();
    }
  }
  return zones;
}

std::vector<Attachments> StickyZones::state() const {
  std::vector<Attachments> out;
  for (const Zone& z : zones_) out.push_back({z.is_bound, z.bindings, z.is_broken});
  return out;
}

void StickyZones::restore(const std::vector<Attachments>& zones) {
  if (zones.size() != zones_.size())
    throw InputError("the checkpoint has " + std::to_string(zones.size()) + " sticky zones, the scene " +
                     std::to_string(zones_.size()));
  for (size_t k = 0; k < zones.size(); ++k) {
    Zone& z = zones_[k];
    const Attachments& c = zones[k];
    if (c.is_broken.size() != z.vertices.size() || (c.is_bound && c.bindings.size() != z.vertices.size()))
      throw InputError("the checkpoint's sticky zone " + std::to_string(k) + " has other points than the scene's");
    z.is_bound = c.is_bound;
    z.bindings = c.bindings;
    z.is_broken = c.is_broken;
  }
}

}  // namespace weft::response
