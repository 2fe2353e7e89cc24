// Bending is resolution-independent: a grid rolled onto a cylinder stores B/2 kappa^2 per unit area whatever
// its resolution, and so the same material droops the same at any resolution.
#include <gtest/gtest.h>

#include <cmath>

#include "weft/model/cloth_system.hpp"
#include "weft/model/forces.hpp"
#include "weft/scene/grid.hpp"

namespace weft::model {
namespace {

// Bending energy of a 0.4 m x 0.4 m grid of n x n vertices rolled to curvature kappa about an axis along z
// (across the x edges) or along x (across the z edges).
double rolled_energy(int n, double kappa, bool is_about_z) {
  scene::Cloth c;
  c.name = "g";
  const scene::TriangleMesh mesh = scene::make_grid(0.4, 0.4, n, n);
  c.positions = mesh.positions;
  c.triangles = mesh.triangles;
  c.material = {"", 0.15, 1e-9, 1e-9, 1.2e-5, 0.0, 0.3, 3e-4};  // membrane ~0: bending alone
  const ClothSystem s = build_cloth_system({c});
  Vec3s x = s.rest;
  const double r = 1.0 / kappa;
  for (Vec3& p : x) {
    const double arc = is_about_z ? p.x() : p.z();
    const double a = arc / r;
    const Vec3 rolled(r * std::sin(a), r * (1.0 - std::cos(a)), 0.0);
    p = is_about_z ? Vec3(rolled.x(), rolled.y(), p.z()) : Vec3(p.x(), rolled.y(), rolled.x());
  }
  InternalForces forces(s);
  return forces.energy(x);
}

TEST(BendingResolution, RolledGridStoresTheContinuumEnergyAtAnyResolution) {
  const double rigidity = 1.2e-5, kappa = 2.0, area = 0.4 * 0.4;
  // Continuum: B/2 kappa^2 per unit area. A strip of hinges next to the boundary carries no hinge on its
  // outer side, so the discrete energy is low by O(h / L): 1 cell of n - 1, i.e. within 2 / (n - 1) here.
  const double continuum = 0.5 * rigidity * kappa * kappa * area;
  for (bool about_z : {true, false}) {
    const double coarse = rolled_energy(17, kappa, about_z);
    const double fine = rolled_energy(33, kappa, about_z);
    EXPECT_NEAR(coarse, continuum, 2.0 / 16 * continuum) << "about z: " << about_z;
    EXPECT_NEAR(fine, continuum, 2.0 / 32 * continuum) << "about z: " << about_z;
    // The two resolutions agree to the boundary term, 1/16 - 1/32 of the energy.
    EXPECT_NEAR(coarse / fine, 1.0, 1.0 / 16);
  }
}

}  // namespace
}  // namespace weft::model
