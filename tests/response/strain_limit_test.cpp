// Strain limiting (Bridson et al. 2002): every edge ends the step within the limit, momentum is kept.
#include "weft/response/strain_limit.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "weft/model/cloth_system.hpp"
#include "weft/scene/grid.hpp"

namespace weft::response {
namespace {

model::ClothSystem patch(int n) {
  scene::Cloth c;
  c.name = "patch";
  const scene::TriangleMesh mesh = scene::make_grid(0.3, 0.3, n, n);
  c.positions = mesh.positions;
  c.triangles = mesh.triangles;
  c.material = {"", 0.15, 261.0, 100.0, 1e-5, 1e-3, 0.3, 3e-4};
  return model::build_cloth_system({c});
}

// Random velocities large enough to stretch and compress many edges by 30% in one step.
Vec3s wild_velocities(int n, double dt, double edge, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Vec3s v(n);
  for (Vec3& x : v) x = Vec3(u(rng), u(rng), u(rng)) * (0.3 * edge / dt);
  return v;
}

TEST(StrainLimit, EveryEdgeEndsWithinTheLimitAndMomentumIsKept) {
  const model::ClothSystem s = patch(9);
  const double dt = 1e-3, limit = 0.1;
  Vec3s v = wild_velocities(s.vertex_count, dt, s.shortest_edge, 3);
  Vec3 momentum_before = Vec3::Zero();
  for (int i = 0; i < s.vertex_count; ++i) momentum_before += s.mass[i] * v[i];
  std::vector<char> touched;
  Vec3s no_push;
  const StrainReport report = limit_strain(s, s.rest, dt, limit, 500, {}, touched, v, no_push);
  ASSERT_GT(report.corrected_edges, 0);
  Vec3s end(s.vertex_count);
  for (int i = 0; i < s.vertex_count; ++i) end[i] = s.rest[i] + dt * v[i];
  EXPECT_LE(max_edge_strain(s, end), limit);  // the sweeps aim inside the limit by 1e-6 of it
  Vec3 momentum_after = Vec3::Zero();
  double scale = 0.0;
  for (int i = 0; i < s.vertex_count; ++i) {
    momentum_after += s.mass[i] * v[i];
    scale += s.mass[i] * v[i].norm();
  }
  // Equal and opposite, mass-weighted corrections: momentum kept to round-off of the sums.
  EXPECT_LT((momentum_after - momentum_before).norm(), 1e-12 * scale);
}

TEST(StrainLimit, LeavesEdgesWithinTheLimitAlone) {
  const model::ClothSystem s = patch(5);
  Vec3s v(s.vertex_count, Vec3(0.1, -0.2, 0.3));  // rigid translation: no edge changes length
  const Vec3s before = v;
  std::vector<char> touched;
  Vec3s no_push;
  const StrainReport report = limit_strain(s, s.rest, 1e-3, 0.1, 10, {}, touched, v, no_push);
  EXPECT_EQ(report.corrected_edges, 0);
  EXPECT_EQ(report.sweeps, 0);
  for (int i = 0; i < s.vertex_count; ++i) EXPECT_EQ(v[i], before[i]);
}

TEST(StrainLimit, ContactVerticesKeepNoCorrectionIntoTheirObstacle) {
  const model::ClothSystem s = patch(5);
  const double dt = 1e-3;
  const Vec3s start = wild_velocities(s.vertex_count, dt, s.shortest_edge, 7);
  std::vector<char> touched;
  Vec3s no_push;
  // Without contact, some corrections point down (-y): the test has something to forbid.
  Vec3s free = start;
  limit_strain(s, s.rest, dt, 0.1, 200, {}, touched, free, no_push);
  int pushed_down = 0;
  for (int i = 0; i < s.vertex_count; ++i) pushed_down += free[i].y() < start[i].y();
  ASSERT_GT(pushed_down, 0);
  // With every vertex on a floor below it, no correction takes any vertex further down.
  Vec3s v = start;
  limit_strain(s, s.rest, dt, 0.1, 200, Vec3s(s.vertex_count, Vec3::UnitY()), touched, v, no_push);
  for (int i = 0; i < s.vertex_count; ++i) EXPECT_GE(v[i].y(), start[i].y()) << "vertex " << i;
}

TEST(StrainLimit, AViolationAlreadyThereIsCorrectedInPositionOnly) {
  // Every edge starts 20% long and nothing moves: the whole correction undoes a violation x already has, so it is
  // all push, and the velocity left after removing the push is zero. Were it kept, it would be 0.1 L / dt: here
  // 0.1 * 2.5 cm / 1e-6 s = 2500 m/s, and more at every halving of dt.
  const model::ClothSystem s = patch(5);
  const double dt = 1e-6;
  Vec3s x = s.rest;
  for (Vec3& p : x) p *= 1.2;
  Vec3s v(s.vertex_count, Vec3::Zero()), push(s.vertex_count, Vec3::Zero());
  std::vector<char> touched;
  limit_strain(s, x, dt, 0.1, 500, {}, touched, v, push);
  Vec3s end(s.vertex_count);
  for (int i = 0; i < s.vertex_count; ++i) end[i] = x[i] + dt * v[i];
  EXPECT_LE(max_edge_strain(s, end), 0.1 * (1.0 + 1e-9));
  double moved = 0.0;
  for (int i = 0; i < s.vertex_count; ++i) {
    moved = std::max(moved, v[i].norm());
    // v and push agree to round-off of the sums over sweeps, relative to |v| (up to ~1e3 m/s here).
    EXPECT_LT((v[i] - push[i]).norm(), 1e-9 * (1.0 + v[i].norm())) << "vertex " << i;
  }
  EXPECT_GT(moved, 1.0);  // the correction did happen
}

TEST(StrainLimit, VisitingOnlyEdgesAtChangedVerticesEqualsVisitingEveryEdge) {
  // After its first sweep, limit_strain looks only at edges with an end changed since their colour's last turn. A
  // call with one sweep visits every edge, so calling it sweep after sweep is the plain Gauss-Seidel over all edges:
  // the two agree bit for bit, with contact normals and the push too, on a patch that needs many sweeps.
  const model::ClothSystem s = patch(13);
  const double dt = 1e-3;
  Vec3s normal(s.vertex_count, Vec3::Zero());
  for (int i = 0; i < s.vertex_count; i += 3) normal[i] = Vec3::UnitY();
  const Vec3s start = wild_velocities(s.vertex_count, dt, s.shortest_edge, 11);
  Vec3s v = start, push(s.vertex_count, Vec3::Zero());
  std::vector<char> touched;
  const StrainReport report = limit_strain(s, s.rest, dt, 0.1, 300, normal, touched, v, push);
  Vec3s v_all = start, push_all(s.vertex_count, Vec3::Zero());
  std::vector<char> touched_all;
  int sweeps = 0, corrected = 0;
  for (; sweeps < 300; ++sweeps) {
    const int c = limit_strain(s, s.rest, dt, 0.1, 1, normal, touched_all, v_all, push_all).corrected_edges;
    corrected += c;
    if (c == 0) break;
  }
  ASSERT_GT(report.sweeps, 10);
  EXPECT_EQ(report.sweeps, sweeps);
  EXPECT_EQ(report.corrected_edges, corrected);
  EXPECT_EQ(touched, touched_all);
  for (int i = 0; i < s.vertex_count; ++i) {
    EXPECT_EQ(v[i], v_all[i]) << "vertex " << i;
    EXPECT_EQ(push[i], push_all[i]) << "vertex " << i;
  }
}

TEST(StrainLimit, LookingOnlyAtMovedVerticesEqualsLookingAtEveryEdge) {
  // Velocities within the limit everywhere, then a few vertices changed (as cloth-cloth contact does): told which,
  // the first sweep looks only at their edges and at those its own corrections reach, and agrees bit for bit with
  // the call that looks at every edge.
  const model::ClothSystem s = patch(13);
  const double dt = 1e-3;
  Vec3s normal(s.vertex_count, Vec3::Zero());
  for (int i = 0; i < s.vertex_count; i += 3) normal[i] = Vec3::UnitY();
  Vec3s within = wild_velocities(s.vertex_count, dt, s.shortest_edge, 5), no_push;
  std::vector<char> ignored;
  ASSERT_TRUE(limit_strain(s, s.rest, dt, 0.1, 500, {}, ignored, within, no_push).is_within);
  const Vec3s kick = wild_velocities(s.vertex_count, dt, s.shortest_edge, 6);
  std::vector<char> moved(s.vertex_count, 0);
  Vec3s start = within;
  for (int i = 0; i < s.vertex_count; i += 17) {
    start[i] += kick[i];
    moved[i] = 1;
  }
  Vec3s v_all = start, push_all(s.vertex_count, Vec3::Zero()), v = start, push(s.vertex_count, Vec3::Zero());
  std::vector<char> touched_all, touched;
  const StrainReport all = limit_strain(s, s.rest, dt, 0.1, 300, normal, touched_all, v_all, push_all);
  const StrainReport some = limit_strain(s, s.rest, dt, 0.1, 300, normal, touched, v, push, &moved);
  // The corrections spread beyond the moved vertices, over several sweeps.
  ASSERT_GT(all.sweeps, 2);
  ASSERT_GT(std::count(touched_all.begin(), touched_all.end(), 1), 2 * std::count(moved.begin(), moved.end(), 1));
  EXPECT_TRUE(all.is_within);
  EXPECT_EQ(some.is_within, all.is_within);
  EXPECT_EQ(some.sweeps, all.sweeps);
  EXPECT_EQ(some.corrected_edges, all.corrected_edges);
  EXPECT_EQ(touched, touched_all);
  for (int i = 0; i < s.vertex_count; ++i) {
    EXPECT_EQ(v[i], v_all[i]) << "vertex " << i;
    EXPECT_EQ(push[i], push_all[i]) << "vertex " << i;
  }
}

}  // namespace
}  // namespace weft::response
