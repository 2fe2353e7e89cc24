#pragma once
// In-plane elasticity of one triangle: Green strain G = (F^T F - I) / 2 with F = Ds Dm^-1 (3x2), and an
// orthotropic St Venant-Kirchhoff energy per unit rest area
//   W = k_stretch / 2 (G11^2 + G22^2) + 2 k_shear G12^2,
// so that a strip pulled along warp or weft carries k_stretch * strain newtons per metre of width
// (uniaxial, no Poisson coupling: the hanging-strip check rho g L^2 / (2 k) holds to first order).
// Damping is Kelvin-Voigt: the same stiffness applied to the strain rate, times the time constant.
#include "weft/core/types.hpp"
#include "weft/model/cloth_system.hpp"

namespace weft::model {

/// Deformation gradient F (3x2, dimensionless) of a triangle at positions x0, x1, x2 (m).
Mat32 deformation_gradient(const TriangleRest& t, const Vec3& x0, const Vec3& x1, const Vec3& x2);

/// Membrane energy of one triangle, J.
double membrane_energy(const TriangleRest& t, const Vec3& x0, const Vec3& x1, const Vec3& x2);

/// Elastic forces on the corners, N: the negative gradient of membrane_energy. Returns F.
Mat32 membrane_forces(const TriangleRest& t, const Vec3& x0, const Vec3& x1, const Vec3& x2, Vec3* f);

/// Damping forces on the corners, N, for corner velocities v (m/s) at deformation gradient F.
/// Linear in v and the negative gradient of the Rayleigh dissipation, so the damping matrix is
/// symmetric positive semi-definite (what the implicit solve needs).
void membrane_damping_forces(const TriangleRest& t, const Mat32& F, const Vec3& v0, const Vec3& v1, const Vec3& v2,
                             Vec3* f);

}  // namespace weft::model
