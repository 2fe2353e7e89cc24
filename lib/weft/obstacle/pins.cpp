#include "weft/obstacle/pins.hpp"

namespace weft::obstacle {

Pins::Pins(const std::vector<scene::Cloth>& cloths, const model::ClothSystem& system) {
  for (size_t ci = 0; ci < cloths.size(); ++ci) {
    const int first = system.cloths[ci].first_vertex;
    for (const scene::Pin& pin : cloths[ci].pins) {
      PinTrack track;
      Vec3 centroid = Vec3::Zero();
      for (int v : pin.vertices) {
        track.vertices.push_back(first + v);
        centroid += system.rest[first + v];
      }
      centroid /= double(pin.vertices.size());
      track.motion = RigidMotion(pin.motion, Pose{}, centroid);
      track.obstacle = pin.target.obstacle_index;
      tracks_.push_back(std::move(track));
    }
  }
}

void Pins::start(const Vec3s& x, Vec3s& v) const {
  for (const PinTrack& p : tracks_)
    for (int i : p.vertices) v[i] = p.motion.velocity(x[i], 0.0);
}

void Pins::bind(const Obstacles& obstacles, const Vec3s& x) {
  // Pins on obstacles ride on the surface points they start at.
  for (PinTrack& p : tracks_) {
    if (p.obstacle < 0) continue;
    Vec3s at;
    for (int v : p.vertices) at.push_back(x[v]);
    p.bindings = obstacles[p.obstacle]->bind(at, 0.0);
  }
}

PinVelocities Pins::velocities(const Obstacles& obstacles, const Vec3s& rest, const Vec3s& x, double t0,
                               double t1) const {
  const double dt = t1 - t0;
  PinVelocities out{Vec3s(x.size(), Vec3::Zero()), Vec3s(x.size(), Vec3::Zero())};
  for (const PinTrack& p : tracks_) {
    if (p.obstacle >= 0) {
      const Vec3s a = obstacles[p.obstacle]->bound_points(p.bindings, t0);
      const Vec3s b = obstacles[p.obstacle]->bound_points(p.bindings, t1);
      for (size_t i = 0; i < p.vertices.size(); ++i) {
        out.half[p.vertices[i]] = (b[i] - x[p.vertices[i]]) / dt;  // lands on the surface point at t1
        out.end[p.vertices[i]] = (b[i] - a[i]) / dt;
      }
      continue;
    }
    for (int v : p.vertices) {
      const Vec3 target = p.motion.point(rest[v], t1);
      out.half[v] = (target - x[v]) / dt;  // lands exactly on the pin's pose at t1
      out.end[v] = p.motion.velocity(target, t1);
    }
  }
  return out;
}

void Pins::hold(const Vec3s& pinned, Vec3s& v) const {
  for (const PinTrack& p : tracks_)
    for (int i : p.vertices) v[i] = pinned[i];
}

}  // namespace weft::obstacle
