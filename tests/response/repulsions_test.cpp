// Proximity repulsions: approaching layers stop, forecast ones slow, resting ones separate gently, momentum is
// kept, friction holds.
#include "weft/response/repulsions.hpp"

#include <gtest/gtest.h>

#include <optional>
#include <utility>

#include "weft/core/closest_point.hpp"

namespace weft::response {
using namespace weft::proximity;
namespace {

// Two 4 x 4 vertex patches (5 cm spacing), the upper `gap` m above the lower and shifted half a cell.
struct TwoLayers {
  Vec3s x, v;
  Tris t;
  std::vector<double> m;
  std::optional<PairCache> cache;
  TwoLayers(double gap, const Vec3& upper_velocity) {
    for (int layer = 0; layer < 2; ++layer) {
      const int base = static_cast<int>(x.size());
      for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) {
          x.push_back(Vec3(0.05 * i + 0.025 * layer, gap * layer, 0.05 * j + 0.025 * layer));
          v.push_back(layer == 1 ? upper_velocity : Vec3::Zero());
        }
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
          const int a = base + 4 * i + j;
          t.push_back({a, a + 4, a + 1});
          t.push_back({a + 1, a + 4, a + 5});
        }
    }
    m.assign(x.size(), 1e-4);
    cache.emplace(t, x, 0.01);
  }
  RepulsionReport repel(const RepulsionSettings& settings, double dt) {
    Vec3s x1(x.size());
    for (size_t i = 0; i < x.size(); ++i) x1[i] = x[i] + dt * v[i];
    cache->cover(x, x1, 0.5 * settings.thickness);
    std::vector<char> changed(x.size(), 0);
    return apply_repulsions(*cache, x, m, {}, settings, dt, v, changed);
  }
  // Mean vertical velocity of the upper layer less that of the lower (m/s).
  double closing_speed() const {
    double upper = 0.0, lower = 0.0;
    for (int i = 0; i < 16; ++i) lower += v[i].y() / 16;
    for (int i = 16; i < 32; ++i) upper += v[i].y() / 16;
    return upper - lower;
  }
  Vec3 momentum() const {
    Vec3 p = Vec3::Zero();
    for (size_t i = 0; i < v.size(); ++i) p += m[i] * v[i];
    return p;
  }
};

TEST(Repulsions, ApproachingLayersStopAndMomentumIsKept) {
  TwoLayers s(5e-4, Vec3(0, -0.2, 0));  // 0.5 mm apart, closing at 0.2 m/s; thickness 1 mm
  const Vec3 before = s.momentum();
  const RepulsionReport r = s.repel(RepulsionSettings{1e-3, 100.0, 0.0}, 1e-3);
  EXPECT_GT(r.vertex_face, 0);
  // Equal and opposite impulses: linear momentum to round-off of ~1e-5 kg m/s sums.
  EXPECT_LT((s.momentum() - before).norm(), 1e-18);
  // The upper layer's approach has ended: mean vertical velocity of the upper layer >= that of the lower.
  EXPECT_GE(s.closing_speed(), -1e-12);
}

TEST(Repulsions, RestingLayersSeparateByAtMostATenthOfTheOverlapPerStep) {
  // At rest 0.5 mm apart (overlap 0.5 mm of the 1 mm thickness) with a stiff spring: the limit 0.1 d / dt holds.
  TwoLayers s(5e-4, Vec3::Zero());
  const double dt = 1e-3;
  s.repel(RepulsionSettings{1e-3, 1e6, 0.0}, dt);
  double fastest = 0.0;
  for (int i = 0; i < 32; ++i) fastest = std::max(fastest, std::abs(s.v[i].y()));
  EXPECT_GT(fastest, 0.0);
  // A vertex collects impulses from up to ~6 pairs; each pair is limited to 0.1 * 0.5 mm / 1 ms = 0.05 m/s of
  // relative velocity, so 6 x 0.05 bounds any vertex.
  EXPECT_LE(fastest, 6 * 0.1 * 5e-4 / dt);
}

TEST(Repulsions, FrictionStopsSlidingBetweenPressedLayers) {
  // Pressed together at 1 m/s and sliding at 0.1 m/s with mu = 0.5: mu * 1 m/s exceeds the slide, so it sticks.
  TwoLayers s(5e-4, Vec3(0.1, -1.0, 0));
  s.repel(RepulsionSettings{1e-3, 0.0, 0.5}, 1e-3);
  double upper = 0.0, lower = 0.0;
  for (int i = 0; i < 16; ++i) lower += s.v[i].x() / 16;
  for (int i = 16; i < 32; ++i) upper += s.v[i].x() / 16;
  EXPECT_LT(std::abs(upper - lower), 0.1 * 0.1);  // most of the slide is gone
}

TEST(Repulsions, LayersForecastToComeWithinTheThicknessAreSlowedToEndAtIt) {
  // 3 mm apart, closing at 4 m/s for 1 ms: they would cross. Allowed: (3 - 1) mm / 1 ms = 2 m/s of approach.
  TwoLayers s(3e-3, Vec3(0, -4.0, 0));
  const Vec3 before = s.momentum();
  const RepulsionReport r = s.repel(RepulsionSettings{1e-3, 100.0, 0.0}, 1e-3);
  EXPECT_GT(r.vertex_face, 0);
  // Equal and opposite: linear momentum to round-off of the 3.2e-3 kg m/s in play.
  EXPECT_LT((s.momentum() - before).norm(), 1e-16);
  // Each upper vertex above the lower patch (the 3 x 3 not overhanging its edge) ends the step at the thickness
  // or beyond. The forecast is along the normal at the start; the lower layer tilts a little over the step (its
  // vertices take different impulses), which shortens the true distance: 0.1 % of it allowed ...
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      const int p = 16 + 4 * i + j;
      const Vec3 end = s.x[p] + 1e-3 * s.v[p];
      Vec3 nearest = Vec3::Constant(1.0);  // from the closest point of the lower layer to the vertex
      for (int f = 0; f < 18; ++f) {
        const Tri& t = s.t[f];
        const auto at_end = [&](int k) { return Vec3(s.x[k] + 1e-3 * s.v[k]); };
        const Vec3 gap = end - closest_point_on_triangle(end, at_end(t[0]), at_end(t[1]), at_end(t[2])).point;
        if (gap.norm() < nearest.norm()) nearest = gap;
      }
      EXPECT_GT(nearest.y(), 0.0) << "upper vertex " << p << " crossed the lower layer";
      EXPECT_GE(nearest.norm(), 0.999e-3) << "upper vertex " << p;
    }
  // ... and the layers still approach (a forecast pair is slowed, not stopped as one in contact is).
  EXPECT_LT(s.closing_speed(), -1.5);
}

TEST(Repulsions, LayersThatEndTheStepOutsideTheThicknessAreLeftAlone) {
  // 3 mm apart closing at 1.5 m/s for 1 ms end 1.5 mm apart (forecast outside the 1 mm thickness); 5 mm apart at
  // 0.2 m/s are far.
  for (const auto& [gap, speed] : {std::pair{3e-3, 1.5}, std::pair{5e-3, 0.2}}) {
    TwoLayers s(gap, Vec3(0, -speed, 0));
    const Vec3s before = s.v;
    const RepulsionReport r = s.repel(RepulsionSettings{1e-3, 100.0, 0.3}, 1e-3);
    EXPECT_EQ(r.vertex_face + r.edge_edge, 0) << "gap " << gap;
    EXPECT_EQ(s.v, before) << "gap " << gap;
  }
}

}  // namespace
}  // namespace weft::response
