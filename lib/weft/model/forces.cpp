#include "weft/model/forces.hpp"

#include <tbb/parallel_for.h>

#include <cmath>

#include "weft/model/membrane.hpp"

namespace weft::model {
namespace {

template <class F>
void parallel_over(size_t n, F&& body) {
  tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 512), [&](const tbb::blocked_range<size_t>& r) {
    for (size_t i = r.begin(); i != r.end(); ++i) body(i);
  });
}

}  // namespace

InternalForces::InternalForces(const ClothSystem& system, bool is_bending_implicit)
    : system_(system),
      is_bending_implicit_(is_bending_implicit),
      deformation_(system.triangles.size()),
      modes_(system.hinges.size()),
      tri_force_(3 * system.triangles.size()),
      hinge_force_(4 * system.hinges.size()),
      damping_matrix_(system, is_bending_implicit) {}

void InternalForces::elastic(const Vec3s& x, Vec3s& f) {
  const ClothSystem& s = system_;
  is_assembled_ = false;
  parallel_over(s.triangles.size(), [&](size_t i) {
    const Tri& t = s.triangles[i];
    deformation_[i] = membrane_forces(s.tri_rest[i], x[t[0]], x[t[1]], x[t[2]], &tri_force_[3 * i]);
  });
  parallel_over(s.hinges.size(), [&](size_t i) {
    const Hinge& h = s.hinges[i];
    modes_[i] = hinge_modes(x[h.v[0]], x[h.v[1]], x[h.v[2]], x[h.v[3]]);
    // Seed equation 3.19 with rest coefficients: F_i = -c (sin(theta/2) - sin(theta0/2)) u_i.
    const double scale = -h.stiffness * (modes_[i].sin_half - h.sin_half_rest);
    for (int k = 0; k < 4; ++k) hinge_force_[4 * i + k] = scale * modes_[i].u[k];
  });
  gather(f);
}

void InternalForces::set_stiffness_time(double seconds) {
  if (seconds != stiffness_time_) is_assembled_ = false;
  stiffness_time_ = seconds;
}

void InternalForces::damping(const Vec3s& v, Vec3s& f) {
  if (!is_assembled_ || !is_plain_) damping_matrix_.assemble(deformation_);
  is_assembled_ = stiffness_time_ == 0.0;  // reassembled with the stiffness on the solve's next use
  is_plain_ = true;
  damping_matrix_.multiply(v, f);
  for (Vec3& x : f) x = -x;
}

void InternalForces::bending_damping(const Vec3s& v, Vec3s& f) {
  const ClothSystem& s = system_;
  parallel_over(s.hinges.size(), [&](size_t i) {
    const Hinge& h = s.hinges[i];
    const HingeModes& m = modes_[i];
    // Seed equation 3.20: F_i = -k_d |E| (d theta / dt) u_i, with d theta / dt = sum u_i . v_i.
    double theta_dot = 0.0;
    for (int k = 0; k < 4; ++k) theta_dot += m.u[k].dot(v[h.v[k]]);
    for (int k = 0; k < 4; ++k) hinge_force_[4 * i + k] = (-h.damping * theta_dot) * m.u[k];
  });
  gather_hinges(f);
}

void InternalForces::gather_hinges(Vec3s& f) const { gather_into(f, false, true); }

void InternalForces::gather(Vec3s& f) const { gather_into(f, true, true); }

void InternalForces::gather_into(Vec3s& f, bool has_triangles, bool has_hinges) const {
  const ClothSystem& s = system_;
  f.resize(s.vertex_count);
  parallel_over(size_t(s.vertex_count), [&](size_t v) {
    Vec3 sum = Vec3::Zero();
    if (has_triangles)
      for (int k = s.tri_incidence.start[v]; k < s.tri_incidence.start[v + 1]; ++k)
        sum += tri_force_[s.tri_incidence.slot[k]];
    if (has_hinges)
      for (int k = s.hinge_incidence.start[v]; k < s.hinge_incidence.start[v + 1]; ++k)
        sum += hinge_force_[s.hinge_incidence.slot[k]];
    f[v] = sum;
  });
}

const DampingMatrix& InternalForces::damping_matrix() {
  if (!is_assembled_)
    damping_matrix_.assemble(deformation_, stiffness_time_,
                             is_bending_implicit_ && stiffness_time_ > 0.0 ? &modes_ : nullptr);
  is_assembled_ = true;
  is_plain_ = stiffness_time_ == 0.0;
  return damping_matrix_;
}

double InternalForces::energy(const Vec3s& x) const {
  const ClothSystem& s = system_;
  double e = 0.0;
  for (size_t i = 0; i < s.triangles.size(); ++i) {
    const Tri& t = s.triangles[i];
    e += membrane_energy(s.tri_rest[i], x[t[0]], x[t[1]], x[t[2]]);
  }
  for (const Hinge& h : s.hinges) {
    const double theta = hinge_angle(x[h.v[0]], x[h.v[1]], x[h.v[2]], x[h.v[3]]);
    // W(theta) with dW/dtheta = c (sin(theta/2) - sin(theta0/2)), W(theta0) = 0.
    const double theta0 = 2.0 * std::asin(h.sin_half_rest);
    e += h.stiffness * (2.0 * (std::cos(0.5 * theta0) - std::cos(0.5 * theta)) - h.sin_half_rest * (theta - theta0));
  }
  return e;
}

}  // namespace weft::model
