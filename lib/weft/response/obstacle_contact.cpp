#include "weft/response/obstacle_contact.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>

namespace weft::response {

void ContactMemory::reset(int vertices, size_t obstacles) {
  target.assign(size_t(vertices) * obstacles, std::numeric_limits<double>::quiet_NaN());
  push.assign(vertices, Vec3::Zero());
  normal.assign(vertices, Vec3::Zero());
  is_inside.assign(vertices, 0);
}

double forecast_distance(double phi, double offset, double tau) {
  if (phi >= tau) return phi;
  const double band = tau - offset;
  return offset + band * std::exp((phi - tau) / band);
}

namespace {

// Passes over the obstacles per vertex: a push out of one part of a body can land in another (a concave crease,
// such as where the head meets the shoulders), so the vertex is re-sampled until it stays put.
constexpr int kVertexPasses = 4;

// Sphere-tracing steps along a vertex's path, to the band and from there to the surface, before the path is taken
// as grazing (never reaching it).
constexpr int kTraceSteps = 32;
// Within this fraction of the band of the surface (or of the band's edge) a traced point has reached it.
constexpr double kReached = 0.01;

// What contact sees of obstacle `o` for a vertex moving from x by d (m) in the step: the sample at the predicted point
// x + d at t1, unless the straight path there comes into the band (phi < band) from outside it and goes through
// something thinner than the step (a 1 mm plate; the displacement bound is half an edge, centimetres): the path
// crosses the surface and ends outside again, or ends inside but nearer a face that looks the other way. Then the
// sample is the one where the path enters the band, with phi carried on to the end of the path along that point's
// normal (as if the surface were its tangent plane there), so the vertex is stopped on the side it came from instead
// of being left, or pushed out, beyond. Paths that stay on one side of the surface get the end sample, as before.
obstacle::Sample sample_path(const obstacle::Obstacle& o, const Vec3& x, const Vec3& d, double t1, double band) {
  const obstacle::Sample end = o.sample(x + d, t1);
  const double length = d.norm();
  // phi is 1-Lipschitz: every point of the path is within `length` of the end, so none is in the band. An end on
  // the surface (within kReached) is an ordinary contact.
  if (end.phi >= band + length || (end.phi >= 0.0 && end.phi <= kReached * band)) return end;
  obstacle::Sample at = o.sample(x, t1);
  if (at.phi < band) return end;  // starts in the band: a resting or sliding contact, taken at the end point
  // Sphere tracing: phi is a lower bound of the distance to the surface (exact for analytic shapes; a narrow-band
  // field is clamped to its band width farther out), so a step of phi - band never crosses into the band, nor a step
  // of phi through the surface.
  double s = 0.0;  // m along the path
  auto trace = [&](double level) {
    for (int i = 0; i < kTraceSteps; ++i) {
      if (at.phi - level <= kReached * band) return true;
      s += at.phi - level;
      if (s >= length) return false;
      at = o.sample(x + (s / length) * d, t1);
    }
    return false;  // grazing for the whole path
  };
  if (!trace(band)) return end;
  const obstacle::Sample entry = at;
  const double phi_end = entry.phi + (1.0 - s / length) * d.dot(entry.normal);
  const bool is_through =
      end.phi < 0.0 ? end.normal.dot(entry.normal) < 0.0 : phi_end < 0.0 && trace(0.0);  // out again beyond it
  return is_through ? obstacle::Sample{phi_end, entry.normal, entry.velocity} : end;
}

// The point is inside some obstacle at time t1.
bool is_inside_any(const obstacle::Obstacles& obstacles, const Vec3& point, double t1) {
  for (const auto& o : obstacles)
    if (o->sample(point, t1).phi < 0.0) return true;
  return false;
}

struct VertexContact {
  const model::ClothSystem& s;
  const obstacle::Obstacles& obstacles;
  const std::vector<ContactSettings>& settings;
  double t1, dt;
  ContactMemory& memory;

  // One vertex against obstacle k; true when its velocity changed.
  bool respond(int i, size_t k, const Vec3& x, Vec3& v) const {
    const double offset = s.thickness[i];
    const double tau = settings[k].tau > 0.0 ? settings[k].tau : 2.0 * offset;
    const obstacle::Sample hit = sample_path(*obstacles[k], x, dt * v, t1, settings[k].is_forecasting ? tau : offset);
    double& target = memory.target[i * obstacles.size() + k];
    if (std::isnan(target)) {
      if (!settings[k].is_forecasting) {
        if (hit.phi >= offset) return false;
        target = offset;
      } else {
        if (hit.phi >= tau) return false;
        // Interface forecasting: the predicted point goes along the normal to its mapped distance.
        target = forecast_distance(hit.phi, offset, tau);
      }
    }
    memory.normal[i] = hit.normal;
    if (hit.phi >= target) return false;
    const Vec3 rel = v - hit.velocity;
    const double rel_n = rel.dot(hit.normal);
    const Vec3 rel_t = rel - rel_n * hit.normal;
    const double rel_t_norm = rel_t.norm();
    // Forecasting: the whole approach ends (inelastic), so points of one fold that reach the band at different
    // speeds keep their order; a partial stop lets the faster layer overtake the slower in the next step.
    // Projection: just enough to land on the target, the baseline that flattens folds.
    const double needed = (target - hit.phi) / dt;
    const double stop = settings[k].is_forecasting ? std::max(0.0, -rel_n) : std::min(needed, std::max(0.0, -rel_n));
    // What is still missing to the target once the approach has ended: a position-only push.
    const double push = std::max(0.0, needed - stop);
    // Seed equation 3.12: v_T = max(1 - mu dv_N / |v_T|, 0) v_T (kinetic friction, or sticking).
    const double mu = settings[k].friction >= 0.0 ? settings[k].friction : s.friction[i];
    const double keep = rel_t_norm > 0.0 ? std::max(1.0 - mu * stop / rel_t_norm, 0.0) : 0.0;
    v = hit.velocity + (rel_n + stop + push) * hit.normal + keep * rel_t;
    memory.push[i] += push * hit.normal;
    return true;
  }

  bool is_inside(const Vec3& x, const Vec3& v) const { return is_inside_any(obstacles, x + dt * v, t1); }
};

}  // namespace

ContactReport respond_to_obstacles(const model::ClothSystem& s, const obstacle::Obstacles& obstacles,
                                   const std::vector<ContactSettings>& settings, const Vec3s& x, double t1, double dt,
                                   const std::vector<char>& only, ContactMemory& memory, Vec3s& v) {
  const VertexContact contact{s, obstacles, settings, t1, dt, memory};
  std::atomic<int> contacts{0};
  tbb::parallel_for(tbb::blocked_range<int>(0, s.vertex_count, 256), [&](const tbb::blocked_range<int>& r) {
    int local_contacts = 0;
    for (int i = r.begin(); i != r.end(); ++i) {
      if (s.is_pinned[i] || (!only.empty() && !only[i])) continue;
      bool is_touched = false;
      for (int pass = 0; pass < kVertexPasses; ++pass) {
        bool is_changed = false;
        for (size_t k = 0; k < obstacles.size(); ++k) {
          if (!contact.respond(i, k, x[i], v[i])) continue;
          ++local_contacts;
          is_changed = true;
        }
        is_touched = is_touched || is_changed;
        if (!is_changed) break;
      }
      // Refresh the flag whenever it may change: strain limiting may have moved an inside point out.
      if (is_touched || memory.is_inside[i]) memory.is_inside[i] = contact.is_inside(x[i], v[i]);
    }
    contacts += local_contacts;
  });
  return {contacts.load()};
}

void mark_inside(const model::ClothSystem& s, const obstacle::Obstacles& obstacles, const Vec3s& x, double t1,
                 double dt, const Vec3s& v, ContactMemory& memory) {
  tbb::parallel_for(tbb::blocked_range<size_t>(0, x.size(), 256), [&](const tbb::blocked_range<size_t>& r) {
    for (size_t i = r.begin(); i != r.end(); ++i) {
      memory.is_inside[i] = !s.is_pinned[i] && is_inside_any(obstacles, x[i] + dt * v[i], t1);
    }
  });
}

int unresolved_contacts(const ContactMemory& memory) {
  return int(std::count(memory.is_inside.begin(), memory.is_inside.end(), 1));
}

}  // namespace weft::response
