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

ContactReport respond_to_obstacles(const model::ClothSystem& s, const obstacle::Obstacles& obstacles,
                                   const std::vector<ContactSettings>& settings, const Vec3s& x, double t1, double dt,
                                   const std::vector<char>& only, ContactMemory& memory, Vec3s& v) {
  const size_t n_obstacles = obstacles.size();
  std::atomic<int> contacts{0};
  tbb::parallel_for(tbb::blocked_range<int>(0, s.vertex_count, 256), [&](const tbb::blocked_range<int>& r) {
    int local_contacts = 0;
    for (int i = r.begin(); i != r.end(); ++i) {
      if (s.is_pinned[i] || (!only.empty() && !only[i])) continue;
      bool is_touched = false;
      for (size_t k = 0; k < obstacles.size(); ++k) {
        const double offset = s.thickness[i];
        const double tau = settings[k].tau > 0.0 ? settings[k].tau : 2.0 * offset;
        const Vec3 predicted = x[i] + dt * v[i];
        const obstacle::Sample hit = obstacles[k]->sample(predicted, t1);
        double& target = memory.target[i * n_obstacles + k];
        if (std::isnan(target)) {
          if (hit.phi >= tau) continue;
          // Interface forecasting: the predicted point goes along the normal to its mapped distance.
          target = forecast_distance(hit.phi, offset, tau);
        }
        memory.normal[i] = hit.normal;
        if (hit.phi >= target) continue;
        const double dv_n = (target - hit.phi) / dt;
        const Vec3 rel = v[i] - hit.velocity;
        const double rel_n = rel.dot(hit.normal);
        const Vec3 rel_t = rel - rel_n * hit.normal;
        const double rel_t_norm = rel_t.norm();
        const double stop = std::min(dv_n, std::max(0.0, -rel_n));  // inelastic: ends the approach
        // Seed equation 3.12: v_T = max(1 - mu dv_N / |v_T|, 0) v_T (kinetic friction, or sticking).
        const double mu = settings[k].friction >= 0.0 ? settings[k].friction : s.friction[i];
        const double keep = rel_t_norm > 0.0 ? std::max(1.0 - mu * stop / rel_t_norm, 0.0) : 0.0;
        v[i] = hit.velocity + (rel_n + dv_n) * hit.normal + keep * rel_t;
        memory.push[i] += (dv_n - stop) * hit.normal;
        memory.normal[i] = hit.normal;
        ++local_contacts;
        is_touched = true;
      }
      if (!is_touched) continue;
      // A later obstacle may have pushed the point back into an earlier one.
      memory.is_inside[i] = 0;
      for (const auto& o : obstacles) {
        if (o->sample(x[i] + dt * v[i], t1).phi < 0.0) {
          memory.is_inside[i] = 1;
          break;
        }
      }
    }
    contacts += local_contacts;
  });
  return {contacts.load()};
}

int unresolved_contacts(const ContactMemory& memory) {
  return int(std::count(memory.is_inside.begin(), memory.is_inside.end(), 1));
}

}  // namespace weft::response
